#pragma once
// How the physics commands refuse what they read before running: one message
// on standard error naming the command, and exit status 2, whichever of the
// readers (description, tape, option) refused it.

#include <iostream>
#include <stdexcept>
#include <utility>

#include "command_registry.hpp"
#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/host/input_error.hpp"

namespace skillsynth::cli {

/// Calls read(); a hal::ConfigError, host::InputError or std::invalid_argument
/// from it is printed as "COMMAND: what" and gives kExitBadInput, else kExitOk.
template <typename Read>
[[nodiscard]] int readOrRefuse(const char* command, Read&& read) {
  try {
    std::forward<Read>(read)();
  } catch (const hal::ConfigError& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const host::InputError& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << command << ": " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace skillsynth::cli
