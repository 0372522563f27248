#pragma once
// The options of every command that joins the controller's DDS domain,
// spelled once so that --domain and --security read the same in every
// command's --help and a change to them reaches all of them.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace skillsynth::cli {

/// Adds --domain (DDS domain id, default shown) and --security (one
/// participant's folder from toolchain/security/make-pki).
void addDomainOptions(CLI::App& sub, std::uint32_t& domain, std::string& security);

/// Adds --robot; `help` says what an empty id means for this command.
void addRobotOption(CLI::App& sub, std::string& robot,
                    const char* help = "robot id (default: any controller)");

}  // namespace skillsynth::cli
