#pragma once
// The files of one participant's DDS Security folder (`--security DIR`,
// written by toolchain/security/make-pki) and their check before a program
// joins the domain. The builtin plugins of Cyclone DDS check the same things
// when the participant is created, but report a failure only as a DDS error
// code (and a log line); this check names the file and the problem, so the
// programs can refuse to start with exit 2. Non-RT only.

#include <stdexcept>
#include <string>

namespace skillsynth::proto {

/// A security folder that failed its check: what() names the file and why.
class SecurityConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The files a profile names (absolute paths) and what the check learnt.
struct SecurityFiles {
  std::string dir;             ///< the folder, absolute
  std::string profile;         ///< DIR/cyclonedds.xml, the Cyclone configuration fragment
  std::string identity_ca;     ///< <IdentityCA>
  std::string certificate;     ///< <IdentityCertificate>
  std::string private_key;     ///< <PrivateKey>
  std::string permissions_ca;  ///< <PermissionsCA>
  std::string governance;      ///< <Governance>, S/MIME
  std::string permissions;     ///< <Permissions>, S/MIME
  std::string subject;         ///< the certificate's subject, RFC 2253 ("CN=operator,O=...,C=NL")
  std::string grant;           ///< the name of the permissions grant for that subject
  std::string not_after;       ///< the certificate's expiry (openssl's text form)
  /// The governance protects the setpoint payload on its own (a make-pki
  /// governance of before 2026-12-25): Cyclone 0.10.2 may then drop a
  /// setpoint when the controller replaces its setpoint reader
  /// (docs/security.md, Flood).
  bool setpoint_payload_protected = false;
};

/// The profile's file name inside a security folder.
inline constexpr const char* kSecurityProfileName = "cyclonedds.xml";
/// The variable the profile's file: URIs use for the folder (set by the programs).
inline constexpr const char* kSecurityDirVariable = "SKILLSYNTH_SECURITY_DIR";

/// Reads `dir`/cyclonedds.xml, resolves the six files it names (file: URIs,
/// ${SKILLSYNTH_SECURITY_DIR} standing for `dir`) and checks them as the
/// builtin plugins will: each readable; the certificate chains to the
/// identity CA and is valid now; the private key matches it; governance and
/// permissions are S/MIME signed by the permissions CA; the permissions hold
/// a grant for the certificate's subject whose validity covers now. Throws
/// SecurityConfigError naming the file and the problem.
SecurityFiles checkSecurityDir(const std::string& dir);

/// True when, in some domain rule of `governance_xml` (the signed content),
/// the first topic rule whose topic_expression matches `topic` (fnmatch, as
/// the access control plugin matches it) has a data_protection_kind other
/// than NONE.
bool governanceProtectsPayload(const std::string& governance_xml, const std::string& topic);

}  // namespace skillsynth::proto
