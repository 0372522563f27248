# DDS types (IDL -> C by idlc). Filled by the DDS issue.
