// DDS sample handling on the RT side (rt/comms wire conversion, the setpoint
// validator, the controller's command and setpoint paths): the input is a
// sequence of events - a JointSetpoint or ControllerCommand with arbitrary
// field values as the comms thread would take them from DDS, or a control
// cycle at an arbitrary later time with plausible or arbitrary sensor data.
//
// Promises checked after every event: a setpoint the validator accepts is
// finite, within the limits and fresh; outputs are always finite and within
// the output range, and exactly zero in every state but ENABLED and HOLD.

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "fuzz_check.hpp"
#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/rt/controller.hpp"
#include "skillsynth/rt/setpoint_validator.hpp"
#include "wire.hpp"

namespace {

using namespace skillsynth;

struct Fixture {
  hal::RobotConfig config =
      hal::loadRobotConfig(SKILLSYNTH_FUZZ_SOURCE_DIR "/config/gifu_hand.yaml");
  rt::SetpointLimits limits = rt::setpointLimitsFrom(config);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// A double that is, by the fuzzer's choice, raw bits (NaN, inf, huge,
// denormal), inside [lo, hi], or exactly a bound.
double consumeValue(FuzzedDataProvider& in, double lo, double hi, bool hostile) {
  if (hostile) {
    const auto bits = in.ConsumeIntegral<std::uint64_t>();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:  // 2 bytes, so that an input holds many samples
      return lo + (hi - lo) * static_cast<double>(in.ConsumeIntegral<std::uint16_t>()) / 65535.0;
    case 1:
      return in.ConsumeBool() ? lo : hi;
    default:
      return 0.0;
  }
}

template <std::size_t N>
void consumeRobotId(FuzzedDataProvider& in, char (&id)[N]) {
  std::memset(id, 0, N);
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      rt::wire::copyText(id, fixture().config.name);
      break;
    case 1:
      break;  // "" addresses every robot
    default: {
      // Arbitrary bytes, possibly without a terminating NUL.
      const std::vector<std::uint8_t> bytes = in.ConsumeBytes<std::uint8_t>(N);
      if (!bytes.empty()) {
        std::memcpy(id, bytes.data(), bytes.size());
      }
    }
  }
}

class Session {
 public:
  explicit Session(rt::InterpolationMode mode)
      : controller_(fixture().config, rt::ControllerOptions{mode}) {
    const hal::RobotConfig& c = fixture().config;
    for (std::size_t i = 0; i < c.actuators.size(); ++i) {
      q_rad_[i] =
          0.5 * (c.actuators[i].limits.position_min_rad + c.actuators[i].limits.position_max_rad);
    }
  }

  void setpoint(FuzzedDataProvider& in) {
    const rt::SetpointLimits& lim = fixture().limits;
    skillsynth_proto_JointSetpoint sample{};
    consumeRobotId(in, sample.robot_id);
    sample.sequence_number =
        in.ConsumeBool() ? last_sequence_ + 1 : in.ConsumeIntegral<std::uint64_t>();
    sample.stamp_ns = in.ConsumeBool() ? now_ns_ : in.ConsumeIntegral<std::int64_t>();
    sample.mode = in.ConsumeBool() ? 0 : in.ConsumeIntegral<std::uint8_t>();
    sample.joint_count = in.ConsumeBool() ? lim.joint_count : in.ConsumeIntegral<std::uint32_t>();
    // Mostly plausible samples (so that some pass and drive the controller),
    // with one hostile field, or hostile throughout.
    const int shape = in.ConsumeIntegralInRange<int>(0, 2);
    const std::size_t hostile_field =
        in.ConsumeIntegralInRange<std::size_t>(0, 3 * std::size_t{lim.joint_count} - 1);
    // Entries past the robot's joint count stay zero: nothing reads them.
    for (std::size_t i = 0; i < lim.joint_count; ++i) {
      const auto hostile = [&](std::size_t field) {
        return shape == 2 || (shape == 1 && hostile_field == 3 * i + field);
      };
      sample.position_rad[i] =
          consumeValue(in, lim.position_min_rad[i], lim.position_max_rad[i], hostile(0));
      sample.velocity_rad_s[i] =
          consumeValue(in, -lim.velocity_max_rad_s[i], lim.velocity_max_rad_s[i], hostile(1));
      sample.feedforward_a[i] = consumeValue(in, -1.0, 1.0, hostile(2));
    }
    if (!rt::wire::addressesRobot(sample.robot_id, fixture().config.name)) {
      return;
    }
    rt::Setpoint sp;
    rt::wire::fromWire(sample, sp);
    std::uint32_t bad_joint = hal::kMaxJoints;
    const rt::SetpointVerdict verdict = rt::validateSetpoint(sp, lim, last_sequence_, &bad_joint);
    if (verdict != rt::SetpointVerdict::kOk) {
      const bool names_joint = verdict == rt::SetpointVerdict::kNotFinite ||
                               verdict == rt::SetpointVerdict::kPositionLimit ||
                               verdict == rt::SetpointVerdict::kVelocityLimit;
      SKILLSYNTH_FUZZ_CHECK(!names_joint || bad_joint < lim.joint_count);
      return;
    }
    checkAccepted(sp);
    last_sequence_ = sp.sequence;
    controller_.offerSetpoint(sp, now_ns_);
  }

  void command(FuzzedDataProvider& in) {
    skillsynth_proto_ControllerCommand sample{};
    consumeRobotId(in, sample.robot_id);
    sample.sequence_number = in.ConsumeIntegral<std::uint64_t>();
    sample.stamp_ns = in.ConsumeIntegral<std::int64_t>();
    constexpr auto kLast = static_cast<std::uint8_t>(rt::kLastCommandKind);
    sample.kind = in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint8_t>(0, kLast)
                                   : in.ConsumeIntegral<std::uint8_t>();
    rt::Command command;
    if (!rt::wire::addressesRobot(sample.robot_id, fixture().config.name) ||
        !rt::wire::fromWire(sample, command) || command.sequence == 0) {
      return;  // the comms thread drops these
    }
    SKILLSYNTH_FUZZ_CHECK(command.kind <= rt::kLastCommandKind);
    controller_.applyCommand(command);
    SKILLSYNTH_FUZZ_CHECK(controller_.status().last_command_sequence == command.sequence);
  }

  void cycle(FuzzedDataProvider& in) {
    const hal::RobotConfig& c = fixture().config;
    const std::int64_t period = c.period_ns;
    now_ns_ +=
        in.ConsumeBool() ? period : in.ConsumeIntegralInRange<std::int64_t>(0, 1000 * period);
    hal::SensorFrame sensors;
    sensors.stamp_ns = in.ConsumeBool() ? 0 : static_cast<std::uint64_t>(now_ns_);
    sensors.actuator_count = c.actuators.size();
    for (std::size_t i = 0; i < c.actuators.size(); ++i) {
      const hal::ActuatorConfig& a = c.actuators[i];
      // A crude plant: the joint moves a little in the commanded direction.
      q_rad_[i] += 1e-3 * output_[i];
      sensors.encoder_counts[i] = in.ConsumeBool() ? hal::countsFromJointRad(a.encoder, q_rad_[i])
                                                   : in.ConsumeIntegral<std::uint32_t>();
      sensors.adc_codes[i] = in.ConsumeBool() ? hal::adcCodeFromCurrent(a.adc, 0.0)
                                              : in.ConsumeIntegral<std::int32_t>();
    }
    const auto status = static_cast<hal::HalStatus>(in.ConsumeIntegralInRange<int>(0, 3));
    const bool overrun = in.ConsumeProbability<double>() < 0.1;
    hal::OutputFrame outputs;
    rt::StateSample state;
    controller_.cycle(sensors, in.ConsumeProbability<double>() < 0.9 ? hal::HalStatus::kOk : status,
                      overrun, now_ns_, outputs, state);
    checkOutputs(outputs, state);
  }

 private:
  void checkAccepted(const rt::Setpoint& sp) const {
    const rt::SetpointLimits& lim = fixture().limits;
    SKILLSYNTH_FUZZ_CHECK(sp.sequence > last_sequence_);
    SKILLSYNTH_FUZZ_CHECK(sp.joint_count == lim.joint_count);
    SKILLSYNTH_FUZZ_CHECK(sp.mode == rt::SetpointMode::kPosition ||
                          sp.mode == rt::SetpointMode::kHold);
    for (std::uint32_t i = 0; i < sp.joint_count; ++i) {
      SKILLSYNTH_FUZZ_CHECK(std::isfinite(sp.position_rad[i]) &&
                            std::isfinite(sp.velocity_rad_s[i]) &&
                            std::isfinite(sp.feedforward_a[i]));
      if (sp.mode == rt::SetpointMode::kPosition) {
        SKILLSYNTH_FUZZ_CHECK(sp.position_rad[i] >= lim.position_min_rad[i] &&
                              sp.position_rad[i] <= lim.position_max_rad[i]);
        SKILLSYNTH_FUZZ_CHECK(std::abs(sp.velocity_rad_s[i]) <= lim.velocity_max_rad_s[i]);
      }
    }
  }

  void checkOutputs(const hal::OutputFrame& outputs, const rt::StateSample& state) {
    const hal::RobotConfig& c = fixture().config;
    SKILLSYNTH_FUZZ_CHECK(outputs.actuator_count == c.actuators.size());
    // Outputs are driven only in the states that move or hold the joints
    // (homing moves them through the same PD); everywhere else they are 0.
    const bool active = state.state == rt::SafetyState::kEnabled ||
                        state.state == rt::SafetyState::kHold ||
                        state.state == rt::SafetyState::kHoming;
    for (std::size_t i = 0; i < c.actuators.size(); ++i) {
      const double u = outputs.output[i];
      SKILLSYNTH_FUZZ_CHECK(std::isfinite(u));
      SKILLSYNTH_FUZZ_CHECK(u >= c.actuators[i].output.min && u <= c.actuators[i].output.max);
      SKILLSYNTH_FUZZ_CHECK(active || u == 0.0);
      SKILLSYNTH_FUZZ_CHECK(std::isfinite(state.command_a[i]));
      output_[i] = u;
    }
  }

  rt::Controller controller_;
  std::int64_t now_ns_ = 1'000'000'000;
  std::uint64_t last_sequence_ = 0;
  hal::JointVector q_rad_{};
  hal::JointVector output_{};
};

}  // namespace

using skillsynth::rt::InterpolationMode;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  Session session(in.ConsumeBool() ? InterpolationMode::kLinear : InterpolationMode::kHold);
  while (in.remaining_bytes() > 0) {
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
      case 0:
        session.setpoint(in);
        break;
      case 1:
        session.command(in);
        break;
      default:  // cycles are the common event
        session.cycle(in);
        break;
    }
  }
  return 0;
}
