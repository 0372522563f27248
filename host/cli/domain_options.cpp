#include "domain_options.hpp"

namespace skillsynth::cli {

void addDomainOptions(CLI::App& sub, std::uint32_t& domain, std::string& security) {
  sub.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  sub.add_option("--security", security,
                 "DDS Security: this host's folder from toolchain/security/make-pki");
}

void addRobotOption(CLI::App& sub, std::string& robot, const char* help) {
  sub.add_option("--robot", robot, help);
}

}  // namespace skillsynth::cli
