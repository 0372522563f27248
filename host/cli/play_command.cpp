// `skillsynth play FILE.csv`: streams a recording to the controller as
// timestamped JointSetpoint samples (play_session.cpp). Issue 9: the whole
// file (play_tape.hpp) and its joint names (play_column_plan.hpp) are checked
// before the first sample is sent (exit 2, nothing sent); a FAULT, ESTOP,
// HOLD or rejected setpoint while streaming ends play with exit 1.

#include <memory>

#include "command_registry.hpp"
#include "domain_options.hpp"
#include "play_session.hpp"
#include "play_tape.hpp"

namespace skillsynth::cli {
namespace {

int runPlay(const PlayOptions& o) {
  const PlayTape tape = PlayTape::load(o.file);  // InputError -> exit 2, before DDS
  return runPlaySession(o, tape);
}

const CommandRegistration kRegistration{
    "play",
    "stream a recording CSV to the controller as timestamped setpoints over DDS; stop with exit 1 "
    "on FAULT, ESTOP, HOLD or a rejected setpoint",
    [](CLI::App& sub) {
      auto o = std::make_shared<PlayOptions>();
      sub.add_option("file", o->file, "recording CSV (t, then <joint>_deg or <joint>_rad)")
          ->required();
      sub.add_flag("--loop", o->loop, "play again from the start until Ctrl-C");
      sub.add_option("--rate", o->rate_hz,
                     "publish at this rate, interpolating the file (default: the file's own rate)")
          ->check(CLI::Range(0.1, 10000.0));
      sub.add_option("--start-delay", o->start_delay_s, "seconds to wait before the first setpoint")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--wait", o->wait_s, "seconds to wait for the controller to appear")
          ->capture_default_str()
          ->check(CLI::NonNegativeNumber);
      addDomainOptions(sub, o->domain, o->security);
      addRobotOption(sub, o->robot);
      sub.add_flag("--file-order", o->file_order,
                   "send the columns in file order, without matching their names to the "
                   "controller's (also when no controller status arrives)");
      sub.add_flag("--hold-missing", o->hold_missing,
                   "hold the controller's joints the file has no column for at their position "
                   "when play starts (a four-finger tape on the Gifu Hand)");
      sub.add_flag("--json", o->json, "print a JSON summary on stdout");
      return [o] { return runPlay(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
