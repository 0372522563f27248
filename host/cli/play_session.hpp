#pragma once
// `skillsynth play FILE.csv`: the stream of a checked recording to the
// controller (play_session.cpp); play_command.cpp registers the options.

#include <cstdint>
#include <string>

#include "play_tape.hpp"

namespace skillsynth::cli {

struct PlayOptions {
  std::string file;
  bool loop = false;
  double rate_hz = 0.0;  // 0: the file's own sample times
  double start_delay_s = 0.0;
  double wait_s = 3.0;
  std::uint32_t domain = 0;
  std::string security;
  std::string robot;
  bool file_order = false;
  bool hold_missing = false;
  bool json = false;
};

/// Meets the controller, streams `tape` and reports; returns the exit
/// status. Throws host::InputError when the file's columns do not fit the
/// controller's joints (nothing sent).
int runPlaySession(const PlayOptions& o, const PlayTape& tape);

}  // namespace skillsynth::cli
