#pragma once
// One run of the physics bench: the project's own RT controller (rt/core
// Controller in the rt/loop CyclicExecutive, free-running on simulated time,
// on the calling thread: no sleeping) against the MuJoCo hand (hal/mujoco),
// fed a looped tape at its own rate as `skillsynth play` would feed it over
// DDS. It records the balls' centres in the palm frame and the loop's
// tracking error.
//
// The host side otherwise meets the RT side only over DDS (DESIGN.md); this
// runner links the RT libraries directly because an experiment at simulated
// time cannot go through a real-time transport. It uses them exactly as
// skillsynth-rt does (same Controller, same executive, same channels).
// Non-RT host code; one run per thread.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/mujoco/mujoco_scene.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/host/physics/ball_placement.hpp"
#include "skillsynth/host/physics/physics_config.hpp"
#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/recording.hpp"

namespace skillsynth::host::physics {

/// Everything a run needs that does not change between runs: the robot
/// description, its physics section and the generated MJCF per ball kind.
struct BenchModel {
  hal::RobotConfig robot;
  PhysicsConfig physics;
  std::vector<std::string> ball_kinds;  ///< physics.balls names, in order
  std::vector<std::string> mjcf;        ///< one model per ball kind
  /// The MJCF of `kind` (physics.ball_pair when empty); throws std::out_of_range.
  [[nodiscard]] const std::string& mjcfOf(const std::string& kind) const;
};

/// Loads the description (HAL config, kinematics, physics) and generates the
/// models; `timestep_s` > 0 replaces physics.timestep_s (the step check: the
/// 2 ms control period must stay whole steps). Throws hal::ConfigError or
/// InputError naming the file and line, std::invalid_argument for a step
/// that does not divide the period.
[[nodiscard]] BenchModel loadBenchModel(const std::string& robot_path, double timestep_s = 0.0);

/// A tape in actuator order, rad: what the player streams.
struct ActuatorTape {
  double rate_hz = 30.0;
  std::vector<hal::JointVector> samples;
  [[nodiscard]] double periodS() const { return static_cast<double>(samples.size()) / rate_hz; }
};

/// The recording's columns mapped onto the robot's actuators; actuators the
/// tape lacks (the thumb of a four-finger tape) hold `hold_rad` (0 when
/// empty). Throws InputError naming the column that is no actuator, or a
/// non-uniform rate.
[[nodiscard]] ActuatorTape actuatorTape(const Recording& tape, const hal::RobotConfig& robot,
                                        const std::string& name);

/// One condition of a randomisation suite.
struct RunConditions {
  std::string ball_kind;  ///< empty: physics.ball_pair
  hal::mujoco::ScenePerturbation scene;
  double kp_scale = 1.0;  ///< PD gains of every actuator scaled
  double kd_scale = 1.0;
  /// Added to physics.ball_start_m, palm frame, m.
  std::array<hal::mujoco::Vec3, 2> ball_start_offset_m{};
  std::uint64_t seed = 1;  ///< the A/D noise
};

struct RunOptions {
  double seconds = 60.0;  ///< simulated time the tape plays, s
  /// Before the tape starts: the hand goes to (rest) or holds (placed) the
  /// tape's first sample and the balls settle (ball_placement.hpp).
  double settle_s = 1.5;
  /// The study's protocol by default (session 8: 10 of 14 perturbations
  /// clean at alpha 2.5 against the rest start's 9; docs/physics.md).
  StartProtocol start = StartProtocol::kPlaced;
  /// placed: how long the balls are held by damping from the settling's
  /// start (then they lie on their own until the tape starts), s.
  double place_hold_s = 1.0;
  /// placed: the damping's time constant, s (0.03: a ball sinks at about
  /// 0.3 m/s at most, rolls down the tilted palm at under 0.1 m/s).
  double place_time_constant_s = 0.03;
  double trace_rate_hz = 100.0;
  /// Stop early once a ball has left the workspace for this long (0: never).
  double stop_after_drop_s = 0.5;
  /// A soft start: the tape's phase ramps up from a slower rate over its
  /// first seconds (playback_lead_in.hpp). None by default: the tape is sent
  /// as it always was, sample k = floor(t / interval) mod n.
  PlaybackLeadIn lead_in;
};

struct BallSample {
  double t_s = 0.0;  ///< since the tape started (negative while settling)
  hal::mujoco::Vec3 a{};
  hal::mujoco::Vec3 b{};
};

struct RunResult {
  std::vector<BallSample> trace;  ///< palm frame, at RunOptions::trace_rate_hz
  /// Including the settling and (placed) the settlings the placement tried.
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double cpu_s = 0.0;  ///< CPU time of the run's thread
  std::uint64_t cycles = 0;
  double tracking_rms_rad = 0.0;  ///< over the tape's actuators, while ENABLED
  double tracking_max_rad = 0.0;
  double max_penetration_m = 0.0;
  std::string final_state;  ///< supervisor state at the end
  /// "none" unless it faulted; kNoPlacementFault (placed) when no try found
  /// room for the balls in the first posture: the run did not start.
  std::string fault;
  /// The actuator the supervisor's fault names ("" without a fault): a
  /// velocity-limit fault is a joint flung by a ball, and which one says
  /// where.
  std::string fault_actuator;
  bool diverged = false;  ///< MuJoCo flagged the state
  bool stopped_early = false;
  StartProtocol start = StartProtocol::kRest;
  BallPlacement placement;  ///< placed: where the balls were set down
  /// Each ball's speed when the tape started (t = 0), m/s.
  std::array<double, 2> start_speed_mps{};
  [[nodiscard]] double realTimeFactor() const { return wall_s > 0 ? simulated_s / wall_s : 0.0; }
  /// Simulated time over CPU time: the factor on an unloaded core.
  [[nodiscard]] double cpuRealTimeFactor() const { return cpu_s > 0 ? simulated_s / cpu_s : 0.0; }
};

/// The gap the balls start with at least, m, in the palm plane.
inline constexpr double kBallStartGapM = 0.001;

/// Moves two ball starts (palm frame) apart along the line joining their
/// centres in the palm plane, symmetrically, until they are at least
/// radius_a + radius_b + kBallStartGapM apart: the feasibility trial's "no
/// initial ball overlap" (issue 16). The description's starts (+-16 mm) are
/// too close for the study's large Styrofoam balls (35 mm across); MuJoCo
/// then pushes a 1 g ball out of the hand before the tape begins. Starts far
/// enough apart are left as they are; coincident ones are split along x.
void separateBallStarts(std::array<hal::mujoco::Vec3, 2>& starts_m, double radius_a_m,
                        double radius_b_m);

/// Runs one condition. Throws std::invalid_argument for a tape or condition
/// the robot cannot take (the reason named).
[[nodiscard]] RunResult runBench(const BenchModel& model, const ActuatorTape& tape,
                                 const RunConditions& conditions, const RunOptions& options);

}  // namespace skillsynth::host::physics
