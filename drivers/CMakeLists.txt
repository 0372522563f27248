# Drivers: can/ (SocketCAN, CiA 402) and daq/ (Comedi). Filled by later issues.
