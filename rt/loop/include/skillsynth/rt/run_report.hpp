#pragma once
// The report of one skillsynth-rt run: timing (cycles, overruns, wake-up and
// compute latency), the supervisor's final state, and the tracking error per
// actuator. Built after the loop has ended (non-RT), printed for people
// (stderr) and as one JSON object (--report FILE.json, --json).

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"
#include "skillsynth/rt/latency_histogram.hpp"
#include "skillsynth/rt/rt_setup.hpp"
#include "skillsynth/rt/safety_state.hpp"

namespace skillsynth::rt {

struct JointTrackingReport {
  std::string name;
  double rms_rad = 0.0;
  double max_abs_rad = 0.0;
};

struct RunReport {
  // What ran.
  std::string robot;
  std::string robot_file;
  std::string hal;
  std::string reference;
  std::string interpolation;
  bool free_run = false;
  std::int64_t period_ns = 0;
  double duration_s = 0.0;  ///< control time from the first to the last cycle
  bool rt_ok = false;       ///< every RT set-up step succeeded
  std::vector<RtStepResult> rt_steps{};

  // Timing.
  ExecutiveStats stats;
  LatencyStats wakeup;  ///< empty in free run (no sleep, no wake-up)
  LatencyStats compute;

  // Supervisor at the end.
  SafetyState state = SafetyState::kInit;
  FaultCode fault = FaultCode::kNone;
  std::uint32_t fault_joint = 0;
  int stop_signal = 0;              ///< SIGINT/SIGTERM that ended the run, 0 = none
  bool final_outputs_safe = false;  ///< the last outputs the HAL applied were its safe outputs

  // Reference stream (the built-in source).
  std::uint64_t setpoints_sent = 0;
  std::uint64_t setpoints_rejected = 0;

  // Tracking error over the ENABLED cycles (interpolated reference - measured).
  std::uint64_t tracking_samples = 0;
  std::vector<JointTrackingReport> tracking{};
};

/// Fills the timing, tracking and supervisor parts from an ended executive
/// and the controller's last status. Non-RT.
void fillFromExecutive(RunReport& report, const CyclicExecutive& executive,
                       const StatusSnapshot& status, const hal::RobotConfig& config);

/// The report as one JSON object (SI units unless the key says otherwise:
/// *_us, *_deg). Non-RT.
[[nodiscard]] std::string toJson(const RunReport& report);

/// A few lines for people. Non-RT.
void printSummary(std::ostream& out, const RunReport& report);

}  // namespace skillsynth::rt
