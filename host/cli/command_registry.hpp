#pragma once
// Subcommands of `skillsynth` register themselves at static-initialisation
// time, so each lives in its own *_command.cpp and main.cpp never changes.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace skillsynth::cli {

/// Exit statuses (DESIGN.md): 0 success, 1 the job failed, 2 bad usage or input.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

/// Adds the subcommand's options to `sub` and returns the function run when it
/// is chosen; that function returns the exit status.
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandRegistration {
  CommandRegistration(std::string name, std::string description, CommandSetup setup);
};

/// Registers a subcommand: `static CommandRegistration reg{"prepare", "...", setup};`
}  // namespace skillsynth::cli
