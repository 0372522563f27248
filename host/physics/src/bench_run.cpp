#include "skillsynth/host/physics/bench_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <stdexcept>

#include "skillsynth/hal/mujoco/mujoco_hardware.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/physics/hand_mjcf.hpp"
#include "skillsynth/host/physics/hand_workspace.hpp"
#include "skillsynth/host/physics/playback_lead_in.hpp"
#include "skillsynth/host/traj/uniform_rate.hpp"
#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/cyclic_executive.hpp"
#include "skillsynth/rt/safety_state.hpp"

namespace skillsynth::host::physics {
namespace {

// The player's side of the channels, polled from the loop's before_cycle hook
// at simulated time (as rt::ReferenceSource::pollFromLoop does for the
// built-in references): enable once DISABLED, the tape at its rate, the
// state ring drained; plus the ball trace.
struct TapeFeeder {
  rt::ControllerChannels* channels = nullptr;
  const ActuatorTape* tape = nullptr;
  hal::JointVector rest{};
  hal::mujoco::MujocoScene* scene = nullptr;
  bool placed = false;
  std::int64_t hold_until_ns = 0;  // placed: balls damped until then (tape time)
  double hold_time_constant_s = 0.0;
  bool holding = false;
  bool start_sampled = false;
  std::array<double, 2>* start_speed_mps = nullptr;
  std::uint32_t joints = 0;
  std::int64_t period_ns = 0;
  std::int64_t interval_ns = 0;  // tape sample interval
  std::int64_t settle_ns = 0;
  std::uint64_t trace_every_cycles = 5;
  std::int64_t start_ns = -1;
  std::int64_t next_send_ns = 0;
  std::uint64_t sequence = 0;
  bool enable_sent = false;
  rt::StatusSnapshot status{};
  rt::Setpoint setpoint{};
  rt::StateSample drained{};
  std::vector<BallSample>* trace = nullptr;
  HandWorkspace workspace;
  std::int64_t outside_since_ns = -1;
  std::int64_t stop_after_drop_ns = 0;
  rt::CyclicExecutive* executive = nullptr;
  bool stop = false;
  // Inactive (the default): the stream below, as before the lead-in existed.
  PlaybackLeadIn lead_in;
  std::int64_t lead_in_ns = 0;      // the ramp's length, tape time
  std::int64_t lead_in_lag_ns = 0;  // how far the loop lags once it is over
  std::int64_t last_index = -1;     // after the ramp: the last sample sent, unwrapped

  // The lead-in's stream once the tape plays (t_tape_ns > 0). During the ramp
  // at the tape's rate in simulated time, each setpoint the tape interpolated
  // at the slowed phase (a staircase of repeated samples would reach the RT
  // interpolator as steps); after it, each sample once as the phase reaches
  // it, the loop as without a lead-in, only later.
  void sendLeadIn(std::int64_t now_ns, std::int64_t t_tape_ns) noexcept {
    const std::size_t n = tape->samples.size();
    if (t_tape_ns < lead_in_ns) {
      if (now_ns < next_send_ns) {
        return;
      }
      while (next_send_ns <= now_ns) {
        next_send_ns += interval_ns;
      }
      const TapeBlend b = tapeBlendAt(leadInPhaseS(lead_in, static_cast<double>(t_tape_ns) * 1e-9),
                                      static_cast<double>(interval_ns) * 1e-9, n);
      const hal::JointVector& q0 = tape->samples[b.first];
      const hal::JointVector& q1 = tape->samples[b.second];
      for (std::size_t j = 0; j < q0.size(); ++j) {
        setpoint.position_rad[j] = (1.0 - b.weight) * q0[j] + b.weight * q1[j];
      }
    } else {
      const std::int64_t index = (t_tape_ns - lead_in_lag_ns) / interval_ns;
      if (index == last_index) {
        return;
      }
      last_index = index;
      setpoint.position_rad = tape->samples[static_cast<std::size_t>(index) % n];
    }
    setpoint.mode = rt::SetpointMode::kPosition;
    setpoint.joint_count = joints;
    setpoint.sequence = ++sequence;
    setpoint.stamp_ns = now_ns;
    channels->setpoints.write(setpoint);
  }

  void poll(std::uint64_t cycle, std::int64_t now_ns) noexcept {
    if (start_ns < 0) {
      start_ns = now_ns;
      next_send_ns = now_ns;
    }
    if (!enable_sent && channels->status.read(status) &&
        status.state == rt::SafetyState::kDisabled) {
      enable_sent = channels->commands.tryPush(rt::Command{rt::CommandKind::kEnable, 1});
    }
    const std::int64_t t_tape_ns = now_ns - start_ns - settle_ns;
    if (placed) {
      const bool hold = t_tape_ns < hold_until_ns;
      if (hold != holding) {
        scene->holdBalls(hold ? hold_time_constant_s : 0.0);
        holding = hold;
      }
    }
    if (!start_sampled && t_tape_ns >= 0) {
      start_sampled = true;
      (*start_speed_mps)[0] = scene->ballSpeedMps(0);
      (*start_speed_mps)[1] = scene->ballSpeedMps(1);
    }
    if (lead_in.active() && t_tape_ns > 0) {
      sendLeadIn(now_ns, t_tape_ns);
    } else if (now_ns >= next_send_ns) {
      const std::size_t n = tape->samples.size();
      const std::size_t k =
          t_tape_ns <= 0 ? 0 : static_cast<std::size_t>(t_tape_ns / interval_ns) % n;
      setpoint.mode = rt::SetpointMode::kPosition;
      setpoint.joint_count = joints;
      setpoint.position_rad = tape->samples[k];
      // Settling (rest): the rest posture for the first half, then a straight
      // blend to the tape's first sample. Placed: the first sample throughout.
      const std::int64_t blend_ns = settle_ns / 2;
      if (t_tape_ns < 0 && !placed) {
        const double w =
            std::clamp(1.0 + static_cast<double>(t_tape_ns) /
                                 static_cast<double>(std::max<std::int64_t>(1, blend_ns)),
                       0.0, 1.0);
        for (std::uint32_t j = 0; j < joints; ++j) {
          setpoint.position_rad[j] = (1.0 - w) * rest[j] + w * tape->samples[0][j];
        }
      }
      setpoint.sequence = ++sequence;
      setpoint.stamp_ns = now_ns;
      channels->setpoints.write(setpoint);
      while (next_send_ns <= now_ns) {
        next_send_ns += interval_ns;
      }
    }
    while (channels->states.tryPop(drained)) {
    }
    if (cycle % trace_every_cycles == 0) {
      BallSample s;
      s.t_s = static_cast<double>(t_tape_ns) * 1e-9;
      s.a = scene->ballInPalm(0);
      s.b = scene->ballInPalm(1);
      trace->push_back(s);
      const bool inside = workspace.contains(s.a) && workspace.contains(s.b);
      if (inside) {
        outside_since_ns = -1;
      } else if (outside_since_ns < 0) {
        outside_since_ns = now_ns;
      } else if (stop_after_drop_ns > 0 && t_tape_ns >= 0 &&
                 now_ns - outside_since_ns >= stop_after_drop_ns) {
        // Only once the tape plays: a ball lost while settling is then still
        // out at t = 0, where the detector counts from, and is a drop there
        // (stopped during settling, the run would have no sample the
        // detector sees, and read as "no drop, no swap").
        stop = true;
      }
    }
  }

  static void hook(void* context, std::uint64_t cycle, std::int64_t now_ns) noexcept {
    static_cast<TapeFeeder*>(context)->poll(cycle, now_ns);
  }
};

// CPU time of the calling thread, s: the real-time factor on a machine
// shared with other work is simulated time over this, not over wall time.
double threadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

hal::JointVector restPosture(const hal::RobotConfig& robot, const PhysicsConfig& physics) {
  hal::JointVector q{};
  for (std::size_t i = 0; i < robot.actuators.size(); ++i) {
    const std::string& name = robot.actuators[i].name;
    const bool flexion = name.ends_with("_prox") || name.ends_with("_mid");
    q[i] = flexion && !name.starts_with("thumb") ? physics.rest_flexion_rad : 0.0;
  }
  return q;
}

}  // namespace

const std::string& BenchModel::mjcfOf(const std::string& kind) const {
  const std::string& wanted = kind.empty() ? physics.ball_pair : kind;
  for (std::size_t i = 0; i < ball_kinds.size(); ++i) {
    if (ball_kinds[i] == wanted) {
      return mjcf[i];
    }
  }
  throw std::out_of_range("no ball kind '" + wanted + "' in " + physics.source_file);
}

BenchModel loadBenchModel(const std::string& robot_path, double timestep_s) {
  BenchModel m;
  m.robot = hal::loadRobotConfig(robot_path);
  m.physics = loadPhysicsConfig(robot_path);
  if (timestep_s > 0.0) {
    const double steps = static_cast<double>(m.robot.period_ns) * 1e-9 / timestep_s;
    if (std::abs(steps - std::round(steps)) > 1e-6) {
      throw std::invalid_argument("timestep " + std::to_string(timestep_s) +
                                  " s does not divide the control period of " + robot_path);
    }
    m.physics.timestep_s = timestep_s;
  }
  const kinematics::RobotKinematics kin = kinematics::loadRobotKinematics(robot_path);
  for (const BallKind& b : m.physics.balls) {
    m.ball_kinds.push_back(b.name);
    m.mjcf.push_back(generateHandMjcf(m.robot, kin, m.physics, b.name));
  }
  return m;
}

ActuatorTape actuatorTape(const Recording& tape, const hal::RobotConfig& robot,
                          const std::string& name) {
  if (tape.sampleCount() < 2) {
    throw InputError(locate(name, 0, "a tape needs at least two samples"));
  }
  const traj::RateCheck rate = traj::checkUniformRate(tape.t_s);
  if (rate.first_irregular) {
    const auto i = static_cast<std::size_t>(*rate.first_irregular);
    throw InputError(locate(name, i < tape.sample_lines.size() ? tape.sample_lines[i] : 0,
                            "the sample rate is not uniform (prepare --resample fixes it)"));
  }
  std::vector<std::ptrdiff_t> column_of(robot.actuators.size(), -1);
  for (std::size_t c = 0; c < tape.columns.size(); ++c) {
    const std::string joint = jointName(tape.columns[c]);
    const auto it = std::find_if(robot.actuators.begin(), robot.actuators.end(),
                                 [&](const hal::ActuatorConfig& a) { return a.name == joint; });
    if (it == robot.actuators.end()) {
      throw InputError(
          locate(name, 0, "column '" + tape.columns[c] + "' is no actuator of " + robot.name));
    }
    column_of[static_cast<std::size_t>(it - robot.actuators.begin())] =
        static_cast<std::ptrdiff_t>(c);
  }
  const Eigen::MatrixXd rad = valuesRad(tape);
  ActuatorTape out;
  out.rate_hz = 1.0 / rate.period_s;
  out.samples.resize(tape.sampleCount());
  for (std::size_t k = 0; k < tape.sampleCount(); ++k) {
    hal::JointVector& q = out.samples[k];
    q.fill(0.0);
    for (std::size_t a = 0; a < robot.actuators.size(); ++a) {
      if (column_of[a] >= 0) {
        q[a] = rad(static_cast<Eigen::Index>(k), column_of[a]);
      }
    }
  }
  return out;
}

void separateBallStarts(std::array<hal::mujoco::Vec3, 2>& starts_m, double radius_a_m,
                        double radius_b_m) {
  const double need = radius_a_m + radius_b_m + kBallStartGapM;
  double dx = starts_m[1][0] - starts_m[0][0];
  double dy = starts_m[1][1] - starts_m[0][1];
  double d = std::hypot(dx, dy);
  if (d >= need) {
    return;
  }
  const double push = 0.5 * (need - d);
  if (d < 1e-9) {
    dx = 1.0;
    dy = 0.0;
    d = 1.0;
  } else {
    dx /= d;
    dy /= d;
  }
  starts_m[0][0] -= push * dx;
  starts_m[0][1] -= push * dy;
  starts_m[1][0] += push * dx;
  starts_m[1][1] += push * dy;
}

namespace {

// One run; placed: the balls' starts moved by shift_x_m across the palm.
RunResult runOnce(const BenchModel& model, const ActuatorTape& tape,
                  const RunConditions& conditions, const RunOptions& options, double shift_x_m) {
  hal::RobotConfig robot = model.robot;
  for (hal::ActuatorConfig& a : robot.actuators) {
    a.gains.kp_a_per_rad *= conditions.kp_scale;
    a.gains.kd_a_s_per_rad *= conditions.kd_scale;
  }
  hal::mujoco::MujocoScene scene =
      hal::mujoco::MujocoScene::fromXml(model.mjcfOf(conditions.ball_kind), model.robot.name);
  scene.perturb(conditions.scene);
  hal::mujoco::MujocoOptions hw_options;
  hw_options.seed = conditions.seed;
  // rest: the hand starts in the rest posture, where no finger reaches over
  // the palm (so none can start inside a ball); the feeder then blends it to
  // the tape's first sample while the balls settle. placed: it starts in the
  // tape's first posture and the balls are set down clear of it.
  const bool placed = options.start == StartProtocol::kPlaced;
  if (placed && !(options.place_hold_s >= 0.0 && options.place_hold_s <= options.settle_s &&
                  options.place_time_constant_s > 0.0)) {
    throw std::invalid_argument(
        "runBench: placed start needs 0 <= place_hold_s <= settle_s and a time constant > 0");
  }
  const hal::JointVector rest = restPosture(robot, model.physics);
  hw_options.initial_position_rad = placed ? tape.samples.front() : rest;
  for (std::size_t k = 0; k < 2; ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      hw_options.ball_start_palm_m[k][c] =
          model.physics.ball_start_m[k][c] + conditions.ball_start_offset_m[k][c];
    }
  }
  separateBallStarts(hw_options.ball_start_palm_m, scene.ballRadiusM(0), scene.ballRadiusM(1));
  hw_options.ball_start_palm_m[0][0] += shift_x_m;
  hw_options.ball_start_palm_m[1][0] += shift_x_m;
  hal::mujoco::MujocoHardware hardware(robot, scene, hw_options);
  RunResult result;
  result.start = options.start;
  if (placed) {
    result.placement = placeBallsClear(scene, hw_options.ball_start_palm_m);
    result.placement.shift_x_m = shift_x_m;
    if (options.place_hold_s > 0.0) {
      scene.holdBalls(options.place_time_constant_s);  // from the first step on
    }
  }
  rt::Controller controller(robot, rt::ControllerOptions{rt::InterpolationMode::kLinear});
  auto channels = std::make_unique<rt::ControllerChannels>();
  rt::ExecutiveOptions exec;
  exec.mode = rt::ClockMode::kFreeRun;
  exec.period_ns = robot.period_ns;
  exec.free_run_start_ns = 0;
  exec.rt_thread_setup = false;
  exec.free_run_overruns = false;  // the outcome must not depend on the host's load
  rt::CyclicExecutive executive(controller, hardware, *channels, exec);

  const double total_s = options.settle_s + options.seconds;
  result.trace.reserve(static_cast<std::size_t>(total_s * options.trace_rate_hz) + 2);
  TapeFeeder feeder;
  feeder.channels = channels.get();
  feeder.tape = &tape;
  feeder.rest = rest;
  feeder.scene = &scene;
  feeder.placed = placed;
  feeder.hold_until_ns =
      static_cast<std::int64_t>(std::llround((options.place_hold_s - options.settle_s) * 1e9));
  feeder.hold_time_constant_s = options.place_time_constant_s;
  feeder.holding = placed && options.place_hold_s > 0.0;
  feeder.start_speed_mps = &result.start_speed_mps;
  feeder.joints = static_cast<std::uint32_t>(robot.actuators.size());
  feeder.period_ns = robot.period_ns;
  feeder.interval_ns = static_cast<std::int64_t>(std::llround(1e9 / tape.rate_hz));
  feeder.settle_ns = static_cast<std::int64_t>(std::llround(options.settle_s * 1e9));
  feeder.trace_every_cycles = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(
             1.0 / (options.trace_rate_hz * static_cast<double>(robot.period_ns) * 1e-9))));
  feeder.trace = &result.trace;
  feeder.stop_after_drop_ns = static_cast<std::int64_t>(options.stop_after_drop_s * 1e9);
  feeder.lead_in = options.lead_in;
  feeder.lead_in_ns = static_cast<std::int64_t>(std::llround(options.lead_in.seconds * 1e9));
  feeder.lead_in_lag_ns =
      static_cast<std::int64_t>(std::llround(leadInLagS(options.lead_in) * 1e9));
  executive.setHooks(rt::LoopHooks{&feeder, &TapeFeeder::hook, nullptr, nullptr});

  hardware.start();
  const auto cycles =
      static_cast<std::uint64_t>(std::ceil(total_s * 1e9 / static_cast<double>(robot.period_ns)));
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = threadCpuS();
  // In slices, so a drop can end the run early and penetration is sampled.
  constexpr std::uint64_t kSlice = 50;
  std::uint64_t done = 0;
  while (done < cycles && !feeder.stop) {
    const std::uint64_t n = std::min(kSlice, cycles - done);
    executive.runOnCallingThread(n);
    done += n;
    result.max_penetration_m = std::max(result.max_penetration_m, scene.maxPenetrationM());
    if (hardware.diverged() || controller.status().state == rt::SafetyState::kFault) {
      break;
    }
  }
  executive.finishOnCallingThread();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  result.cpu_s = threadCpuS() - cpu0;
  hardware.stop();
  result.cycles = done;
  result.simulated_s = static_cast<double>(done) * static_cast<double>(robot.period_ns) * 1e-9;
  result.stopped_early = done < cycles;
  result.diverged = hardware.diverged();
  const rt::StatusSnapshot& status = controller.status();
  result.final_state = std::string(rt::toString(status.state));
  result.fault = std::string(rt::toString(status.fault));
  if (status.fault != rt::FaultCode::kNone && status.fault_joint < robot.actuators.size()) {
    result.fault_actuator = robot.actuators[status.fault_joint].name;
  }
  const rt::TrackingError& tracking = executive.trackingError();
  double sum_sq = 0.0;
  std::uint32_t counted = 0;
  for (std::uint32_t j = 0; j < tracking.jointCount(); ++j) {
    const rt::JointTrackingError e = tracking.joint(j);
    sum_sq += e.rms_rad * e.rms_rad;
    result.tracking_max_rad = std::max(result.tracking_max_rad, e.max_abs_rad);
    ++counted;
  }
  result.tracking_rms_rad = counted > 0 ? std::sqrt(sum_sq / counted) : 0.0;
  return result;
}

}  // namespace

RunResult runBench(const BenchModel& model, const ActuatorTape& tape,
                   const RunConditions& conditions, const RunOptions& options) {
  if (tape.samples.empty() || !(tape.rate_hz > 0.0)) {
    throw std::invalid_argument("runBench: empty tape");
  }
  checkLeadIn(options.lead_in);
  if (options.start != StartProtocol::kPlaced) {
    return runOnce(model, tape, conditions, options, 0.0);
  }
  // The operator's tries: the pair set down at its starts, then moved across
  // the palm in steps, alternately either way, until the first posture holds
  // both (at rest, in the hand, when the tape would start). Each try is the
  // settling alone, played exactly as the run plays it.
  RunOptions probe = options;
  probe.seconds = 0.02;  // a sample at t = 0
  probe.stop_after_drop_s = 0.0;
  const HandWorkspace workspace;
  const int steps = static_cast<int>(std::lround(kMaxPlacementShiftM / kPlacementShiftStepM));
  double chosen = 0.0;
  int tries = 0;
  RunResult probes;  // what the tries cost, counted in the run's totals
  bool resting = false;
  for (int i = 0; i <= 2 * steps && !resting; ++i) {
    const int n = (i + 1) / 2;
    const double shift = (i % 2 == 1 ? 1.0 : -1.0) * n * kPlacementShiftStepM;
    ++tries;
    RunResult r;
    try {
      r = runOnce(model, tape, conditions, probe, i == 0 ? 0.0 : shift);
    } catch (const NoPlacement&) {
      continue;  // no room for a ball there: the next place across the palm
    }
    probes.simulated_s += r.simulated_s;
    probes.wall_s += r.wall_s;
    probes.cpu_s += r.cpu_s;
    const auto at_start = std::find_if(r.trace.begin(), r.trace.end(),
                                       [](const BallSample& b) { return b.t_s >= 0.0; });
    resting = !r.diverged && at_start != r.trace.end() && workspace.contains(at_start->a) &&
              workspace.contains(at_start->b) && r.start_speed_mps[0] < kRestingSpeedMps &&
              r.start_speed_mps[1] < kRestingSpeedMps;
    if (resting) {
      chosen = i == 0 ? 0.0 : shift;
    }
  }
  RunResult result;
  try {
    result = runOnce(model, tape, conditions, options, chosen);
  } catch (const NoPlacement&) {
    // The posture leaves no room for a ball at any try (a searched candidate
    // can curl a finger over the palm): the run cannot start, a failed run
    // (a fault to the scores and the validations), not an error of the bench.
    result.start = options.start;
    result.fault = kNoPlacementFault;
    result.final_state = "not started";
  }
  result.placement.tries = tries;
  result.placement.resting = resting;
  result.simulated_s += probes.simulated_s;
  result.wall_s += probes.wall_s;
  result.cpu_s += probes.cpu_s;
  return result;
}

}  // namespace skillsynth::host::physics
