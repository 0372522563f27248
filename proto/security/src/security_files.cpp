#include "skillsynth/proto/security_files.hpp"

#include <fnmatch.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <vector>

#include "skillsynth/proto/topics.h"

namespace skillsynth::proto {
namespace {

namespace fs = std::filesystem;

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { Free(p); }
};
void bioFree(BIO* b) {
  BIO_free_all(b);
}
using BioPtr = std::unique_ptr<BIO, Deleter<BIO, bioFree>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& file, const std::string& problem) {
  throw SecurityConfigError(file + ": " + problem);
}

/// OpenSSL's queued errors as one line (the reason strings only).
std::string opensslErrors() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    const char* reason = ERR_reason_error_string(e);
    if (!out.empty()) {
      out += "; ";
    }
    out += reason != nullptr ? reason : "error " + std::to_string(e);
  }
  return out.empty() ? "unknown OpenSSL error" : out;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    fail(path, std::string("cannot read (") + std::strerror(errno) + ")");
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

BioPtr memBio(const std::string& text) {
  BioPtr bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!bio) {
    throw std::bad_alloc();
  }
  return bio;
}

X509Ptr readCertificate(const std::string& path) {
  const std::string pem = readFile(path);
  const BioPtr bio = memBio(pem);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) {
    ERR_clear_error();
    fail(path, "not a PEM X.509 certificate");
  }
  return cert;
}

std::string subjectText(X509* cert) {
  const BioPtr bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string timeText(const ASN1_TIME* t) {
  const BioPtr bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

StorePtr storeOf(X509* ca) {
  StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca) != 1) {
    throw std::runtime_error("X509_STORE: " + opensslErrors());
  }
  return store;
}

/// The signed content of an S/MIME document, verified against `ca` as the
/// access control plugin does (PKCS7_verify, PKCS7_TEXT).
std::string verifySmime(const std::string& path, X509* ca, const std::string& ca_path) {
  const std::string text = readFile(path);
  const BioPtr in = memBio(text);
  BIO* content_raw = nullptr;
  const Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content_raw));
  const BioPtr content(content_raw);
  if (!p7) {
    ERR_clear_error();
    fail(path, "not an S/MIME signed document (openssl smime -sign ... -text)");
  }
  const StorePtr store = storeOf(ca);
  const BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(path, "signature does not verify against the permissions CA " + ca_path + " (" +
                   opensslErrors() + "): altered after signing, or signed by another CA");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

/// "CN=a, O=b,C=c" -> sorted trimmed parts, so the permissions' subject and
/// the certificate's compare whatever their order and spacing.
std::vector<std::string> dnParts(const std::string& dn) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream s(dn);
  while (std::getline(s, cur, ',')) {
    const auto b = cur.find_first_not_of(" \t\n");
    const auto e = cur.find_last_not_of(" \t\n");
    if (b != std::string::npos) {
      parts.push_back(cur.substr(b, e - b + 1));
    }
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::string utcNowIso() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string element(const std::string& xml, const std::string& name) {
  const std::regex re("<" + name + R"(>\s*([^<]*?)\s*</)" + name + ">");
  std::smatch m;
  return std::regex_search(xml, m, re) ? m[1].str() : std::string();
}

/// The file a profile element names: `file:` URI, the folder variable expanded.
std::string profileFile(const std::string& profile_xml, const std::string& profile_path,
                        const std::string& name, const std::string& dir) {
  std::string uri = element(profile_xml, name);
  if (uri.empty()) {
    fail(profile_path, "no <" + name + "> (a security profile names all six files)");
  }
  if (uri.rfind("file:", 0) != 0) {
    fail(profile_path, "<" + name + "> " + uri + ": only file: URIs are supported");
  }
  uri.erase(0, 5);
  const std::string var = std::string("${") + kSecurityDirVariable + "}";
  for (std::size_t at; (at = uri.find(var)) != std::string::npos;) {
    uri.replace(at, var.size(), dir);
  }
  if (uri.find("${") != std::string::npos) {
    fail(profile_path,
         "<" + name + "> " + uri + ": only ${" + kSecurityDirVariable + "} may be used in a path");
  }
  const fs::path p(uri);
  return (p.is_absolute() ? p : fs::path(dir) / p).lexically_normal().string();
}

/// Checks the permissions document for a grant of `subject`, valid now.
std::string checkGrant(const std::string& permissions_xml, const std::string& path,
                       const std::string& subject) {
  const std::regex grant_re(R"re(<grant\s+name="([^"]*)"\s*>([\s\S]*?)</grant>)re");
  const auto want = dnParts(subject);
  for (auto it = std::sregex_iterator(permissions_xml.begin(), permissions_xml.end(), grant_re);
       it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2].str();
    if (dnParts(element(body, "subject_name")) != want) {
      continue;
    }
    std::string name = (*it)[1].str();  // not const: returned by move
    const std::string now = utcNowIso();
    const std::string not_before = element(body, "not_before");
    const std::string not_after = element(body, "not_after");
    if (!not_before.empty() && now < not_before) {
      fail(path, ("grant " + name)
                     .append(" is not valid before ")
                     .append(not_before)
                     .append(" (now ")
                     .append(now)
                     .append(" UTC)"));
    }
    if (!not_after.empty() && now > not_after) {
      fail(path, ("grant " + name)
                     .append(" expired at ")
                     .append(not_after)
                     .append(" (now ")
                     .append(now)
                     .append(" UTC)"));
    }
    return name;
  }
  fail(path, "no grant for the certificate's subject " + subject);
}

}  // namespace

SecurityFiles checkSecurityDir(const std::string& dir_arg) {
  SecurityFiles f;
  std::error_code ec;
  if (!fs::is_directory(dir_arg, ec)) {
    fail(dir_arg, "not a directory (--security takes a participant's folder from make-pki)");
  }
  f.dir = fs::absolute(dir_arg).lexically_normal().string();
  if (f.dir.size() > 1 && f.dir.back() == '/') {
    f.dir.pop_back();
  }
  f.profile = f.dir + "/" + kSecurityProfileName;
  const std::string profile = readFile(f.profile);
  f.identity_ca = profileFile(profile, f.profile, "IdentityCA", f.dir);
  f.certificate = profileFile(profile, f.profile, "IdentityCertificate", f.dir);
  f.private_key = profileFile(profile, f.profile, "PrivateKey", f.dir);
  f.permissions_ca = profileFile(profile, f.profile, "PermissionsCA", f.dir);
  f.governance = profileFile(profile, f.profile, "Governance", f.dir);
  f.permissions = profileFile(profile, f.profile, "Permissions", f.dir);

  const X509Ptr identity_ca = readCertificate(f.identity_ca);
  const X509Ptr cert = readCertificate(f.certificate);
  f.subject = subjectText(cert.get());
  f.not_after = timeText(X509_get0_notAfter(cert.get()));
  {
    const StorePtr store = storeOf(identity_ca.get());
    const StoreCtxPtr ctx(X509_STORE_CTX_new());
    if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1) {
      throw std::runtime_error("X509_STORE_CTX: " + opensslErrors());
    }
    if (X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      std::string why = X509_verify_cert_error_string(err);
      if (err == X509_V_ERR_CERT_HAS_EXPIRED) {
        why += " (not after " + f.not_after + ")";
      } else if (err == X509_V_ERR_CERT_NOT_YET_VALID) {
        why += " (not before " + timeText(X509_get0_notBefore(cert.get())) + ")";
      } else if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY ||
                 err == X509_V_ERR_CERT_SIGNATURE_FAILURE) {
        why += ": not issued by the identity CA " + f.identity_ca;
      }
      ERR_clear_error();
      fail(f.certificate, why);
    }
  }
  {
    const std::string pem = readFile(f.private_key);
    const BioPtr bio = memBio(pem);
    const KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
    if (!key) {
      ERR_clear_error();
      fail(f.private_key, "not an unencrypted PEM private key");
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      fail(f.private_key, "does not match the certificate " + f.certificate);
    }
  }
  const X509Ptr permissions_ca = readCertificate(f.permissions_ca);
  f.setpoint_payload_protected = governanceProtectsPayload(
      verifySmime(f.governance, permissions_ca.get(), f.permissions_ca), SKILLSYNTH_TOPIC_SETPOINT);
  const std::string permissions =
      verifySmime(f.permissions, permissions_ca.get(), f.permissions_ca);
  f.grant = checkGrant(permissions, f.permissions, f.subject);
  return f;
}

bool governanceProtectsPayload(const std::string& governance_xml, const std::string& topic) {
  const std::regex domain_rule(R"(<domain_rule>([\s\S]*?)</domain_rule>)");
  const std::regex topic_rule(R"(<topic_rule>([\s\S]*?)</topic_rule>)");
  for (auto d = std::sregex_iterator(governance_xml.begin(), governance_xml.end(), domain_rule);
       d != std::sregex_iterator(); ++d) {
    const std::string rules = (*d)[1].str();
    for (auto t = std::sregex_iterator(rules.begin(), rules.end(), topic_rule);
         t != std::sregex_iterator(); ++t) {
      const std::string rule = (*t)[1].str();
      if (fnmatch(element(rule, "topic_expression").c_str(), topic.c_str(), 0) != 0) {
        continue;
      }
      const std::string kind = element(rule, "data_protection_kind");
      if (!kind.empty() && kind != "NONE") {
        return true;
      }
      break;  // the first matching rule applies
    }
  }
  return false;
}

}  // namespace skillsynth::proto
