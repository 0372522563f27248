// Robot description loader (hal): any text either loads into a config that
// keeps the loader's promises or is refused with a ConfigError. Any other
// exception, a crash, UB or a broken promise is a finding.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "skillsynth/hal/conversions.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace {

using namespace skillsynth::hal;

// What the RT side does with a loaded actuator at start-up: decode the
// counter at both limits and at zero, convert the current range.
void exerciseActuator(const ActuatorConfig& a) {
  SKILLSYNTH_FUZZ_CHECK(a.limits.position_max_rad > a.limits.position_min_rad);
  SKILLSYNTH_FUZZ_CHECK(a.output.max >= 0.0 && a.output.min <= 0.0);
  SKILLSYNTH_FUZZ_CHECK(std::isfinite(a.limits.current_max_a));
  EncoderDecoder decoder(a.encoder);
  SKILLSYNTH_FUZZ_CHECK(std::isfinite(decoder.radPerCount()) && decoder.radPerCount() != 0.0);
  for (const double q : {a.limits.position_min_rad, 0.0, a.limits.position_max_rad}) {
    decoder.reset(countsFromJointRad(a.encoder, q));
    SKILLSYNTH_FUZZ_CHECK(std::isfinite(decoder.positionRad()));
  }
  const double i_max = a.limits.current_max_a;
  SKILLSYNTH_FUZZ_CHECK(!isAdcSaturated(a.adc, adcCodeFromCurrent(a.adc, 0.5 * i_max)));
  SKILLSYNTH_FUZZ_CHECK(std::isfinite(outputFromCurrent(a.output, i_max)));
  // Homing: what the loader promises the RT sequencer (robot_config_loader.cpp).
  const HomingConfig& h = a.homing;
  if (h.method == HomingMethod::kHardStop) {
    const double home_rad = h.stop_angle_rad - h.direction * h.backoff_rad;
    SKILLSYNTH_FUZZ_CHECK(home_rad >= a.limits.position_min_rad &&
                          home_rad <= a.limits.position_max_rad);
    SKILLSYNTH_FUZZ_CHECK(h.current_limit_a <= a.limits.current_max_a);
    SKILLSYNTH_FUZZ_CHECK(h.stop_current_a < h.current_limit_a);
    SKILLSYNTH_FUZZ_CHECK(h.speed_rad_s > 0.0 && h.speed_rad_s <= a.limits.velocity_max_rad_s);
    SKILLSYNTH_FUZZ_CHECK(h.min_travel_rad < h.max_travel_rad);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  RobotConfig config;
  try {
    config = loadRobotConfigFromString(text, "fuzz.yaml");
  } catch (const ConfigError&) {
    return 0;  // refused with file:line: field: problem, as documented
  }
  SKILLSYNTH_FUZZ_CHECK(!config.actuators.empty() && config.actuators.size() <= kMaxJoints);
  SKILLSYNTH_FUZZ_CHECK(config.period_ns > 0);
  SKILLSYNTH_FUZZ_CHECK(config.joints.size() >= config.actuators.size());
  for (const ActuatorConfig& a : config.actuators) {
    exerciseActuator(a);
  }
  for (const auto& group : config.homing_sequence) {
    SKILLSYNTH_FUZZ_CHECK(!group.empty());
    for (const std::size_t i : group) {
      SKILLSYNTH_FUZZ_CHECK(i < config.actuators.size() &&
                            config.actuators[i].homing.method != HomingMethod::kNone);
    }
  }
  return 0;
}
