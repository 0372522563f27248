#pragma once
// Private to hal/src: the schema of a robot description. One table per
// section lists each key, whether it must be given, and how it is read and
// range-checked into the struct (robot_config.hpp). Cross-field rules live in
// robot_config_loader.cpp.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "skillsynth/hal/robot_config.hpp"
#include "yaml_fields.hpp"

namespace skillsynth::hal::detail {

inline constexpr std::int64_t kAnyInt = std::numeric_limits<std::int64_t>::max();
inline constexpr std::int64_t kMaxPeriodNs = 100'000'000;  // 100 ms: slower is not a control loop
inline constexpr std::int64_t kMaxCpu = 1023;              // CPU_SETSIZE - 1

// One key of a section: whether it must be given, and how it is read and
// range-checked into the struct.
template <typename S>
struct FieldSpec {
  std::string_view key;
  bool required = false;
  void (*read)(const YamlContext&, const Field&, S&) = nullptr;
};

template <typename S, std::size_t N>
std::vector<std::string_view> keysOf(const std::array<FieldSpec<S>, N>& specs) {
  std::vector<std::string_view> keys;
  keys.reserve(N);
  for (const auto& spec : specs) {
    keys.push_back(spec.key);
  }
  return keys;
}

// --- actuator sections -------------------------------------------------------

inline const std::array<FieldSpec<EncoderConfig>, 5> kEncoderFields{{
    {"counts_per_rev", true,
     [](const YamlContext& c, const Field& f, EncoderConfig& s) {
       s.counts_per_rev = c.positive(f);
     }},
    // > 0: the direction of a joint is the encoder's `sign`, never the ratio's.
    {"gear_ratio", true,
     [](const YamlContext& c, const Field& f, EncoderConfig& s) { s.gear_ratio = c.positive(f); }},
    {"sign", true,
     [](const YamlContext& c, const Field& f, EncoderConfig& s) {
       const std::int64_t v = c.integer(f, -kAnyInt, kAnyInt);
       if (v != 1 && v != -1) {
         c.fail(f, "must be -1 or +1, got " + std::to_string(v));
       }
       s.sign = static_cast<int>(v);
     }},
    {"offset_rad", false,
     [](const YamlContext& c, const Field& f, EncoderConfig& s) { s.offset_rad = c.number(f); }},
    {"counter_bits", true,
     [](const YamlContext& c, const Field& f, EncoderConfig& s) {
       const std::int64_t v = c.integer(f, -kAnyInt, kAnyInt);
       if (v != 16 && v != 24 && v != 32) {
         c.fail(f, "must be 16, 24 or 32, got " + std::to_string(v));
       }
       s.counter_bits = static_cast<unsigned>(v);
     }},
}};

inline const std::array<FieldSpec<AdcConfig>, 5> kAdcFields{{
    {"bits", true,
     [](const YamlContext& c, const Field& f, AdcConfig& s) {
       s.bits = static_cast<unsigned>(c.integer(f, 8, 24));
     }},
    {"volts_min", true,
     [](const YamlContext& c, const Field& f, AdcConfig& s) { s.volts_min = c.number(f); }},
    {"volts_max", true,
     [](const YamlContext& c, const Field& f, AdcConfig& s) { s.volts_max = c.number(f); }},
    {"amps_per_volt", true,
     [](const YamlContext& c, const Field& f, AdcConfig& s) { s.amps_per_volt = c.positive(f); }},
    {"offset_a", false,
     [](const YamlContext& c, const Field& f, AdcConfig& s) { s.offset_a = c.number(f); }},
}};

inline const std::array<FieldSpec<OutputConfig>, 3> kOutputFields{{
    // > 0: the direction of a joint is the encoder's `sign`, never the output's.
    {"units_per_amp", true,
     [](const YamlContext& c, const Field& f, OutputConfig& s) {
       s.units_per_amp = c.positive(f);
     }},
    {"min", true,
     [](const YamlContext& c, const Field& f, OutputConfig& s) { s.min = c.number(f); }},
    {"max", true,
     [](const YamlContext& c, const Field& f, OutputConfig& s) { s.max = c.number(f); }},
}};

// Times become integer nanoseconds (llround(s * 1e9)) and gains multiply
// errors: both are bounded so the conversion and the products stay finite.
inline constexpr double kMaxTimeS = 3600.0;
inline constexpr double kMaxGain = 1e6;

inline const std::array<FieldSpec<LimitsConfig>, 8> kLimitsFields{{
    {"position_min_rad", true,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.position_min_rad = c.number(f);
     }},
    {"position_max_rad", true,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.position_max_rad = c.number(f);
     }},
    {"velocity_max_rad_s", true,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.velocity_max_rad_s = c.positive(f);
     }},
    {"current_max_a", true,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.current_max_a = c.positive(f);
     }},
    {"acceleration_max_rad_s2", false,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.acceleration_max_rad_s2 = c.positive(f);
     }},
    {"current_fault_a", false,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.current_fault_a = c.positive(f);
     }},
    {"i2t_continuous_a", false,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.i2t_continuous_a = c.positive(f);
     }},
    {"i2t_peak_time_s", false,
     [](const YamlContext& c, const Field& f, LimitsConfig& s) {
       s.i2t_peak_time_s = c.positiveAtMost(f, kMaxTimeS);
     }},
}};

inline const std::array<FieldSpec<PdGainsConfig>, 2> kGainsFields{{
    {"kp_a_per_rad", true,
     [](const YamlContext& c, const Field& f, PdGainsConfig& s) {
       s.kp_a_per_rad = c.nonNegativeAtMost(f, kMaxGain);
     }},
    {"kd_a_s_per_rad", true,
     [](const YamlContext& c, const Field& f, PdGainsConfig& s) {
       s.kd_a_s_per_rad = c.nonNegativeAtMost(f, kMaxGain);
     }},
}};

inline const std::array<FieldSpec<PlantConfig>, 9> kPlantFields{{
    {"torque_constant_nm_per_a", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.torque_constant_nm_per_a = c.positive(f);
     }},
    {"back_emf_v_s_per_rad", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.back_emf_v_s_per_rad = c.positive(f);
     }},
    {"winding_resistance_ohm", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.winding_resistance_ohm = c.positive(f);
     }},
    {"rotor_inertia_kg_m2", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.rotor_inertia_kg_m2 = c.positive(f);
     }},
    {"link_inertia_kg_m2", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.link_inertia_kg_m2 = c.positive(f);
     }},
    {"viscous_nm_s_per_rad", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.viscous_nm_s_per_rad = c.nonNegative(f);
     }},
    {"coulomb_nm", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) { s.coulomb_nm = c.nonNegative(f); }},
    {"amplifier_gain_v_per_v", true,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.amplifier_gain_v_per_v = c.positive(f);
     }},
    {"adc_noise_a", false,
     [](const YamlContext& c, const Field& f, PlantConfig& s) {
       s.adc_noise_a = c.nonNegative(f);
     }},
}};

// Homing (docs/safety.md, Homing). Speeds and travels are joint side; the
// cross-field rules (back-off lands inside the limits, the push stays below
// the stuck-encoder current) are in robot_config_loader.cpp.
inline const std::array<FieldSpec<HomingConfig>, 15> kHomingFields{{
    {"method", true,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       const std::string m = c.identifier(f);
       if (m == "none") {
         s.method = HomingMethod::kNone;
       } else if (m == "hard_stop") {
         s.method = HomingMethod::kHardStop;
       } else if (m == "absolute") {
         s.method = HomingMethod::kAbsolute;
       } else if (m == "drive") {
         s.method = HomingMethod::kDrive;
       } else {
         c.fail(f, "must be none, hard_stop, absolute or drive, got '" + m + "'");
       }
     }},
    {"direction", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       const std::int64_t v = c.integer(f, -kAnyInt, kAnyInt);
       if (v != 1 && v != -1) {
         c.fail(f, "must be -1 (lower stop) or +1 (upper stop), got " + std::to_string(v));
       }
       s.direction = static_cast<int>(v);
     }},
    {"speed_rad_s", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) { s.speed_rad_s = c.positive(f); }},
    {"current_limit_a", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.current_limit_a = c.positive(f);
     }},
    {"stop_current_a", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.stop_current_a = c.positive(f);
     }},
    {"stop_velocity_rad_s", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.stop_velocity_rad_s = c.positive(f);
     }},
    {"stop_time_s", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.stop_time_s = c.positiveAtMost(f, 10.0);
     }},
    {"stop_angle_rad", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) { s.stop_angle_rad = c.number(f); }},
    {"backoff_rad", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) { s.backoff_rad = c.positive(f); }},
    {"clearance_rad", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.clearance_rad = c.nonNegative(f);
     }},
    {"max_travel_rad", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.max_travel_rad = c.positive(f);
     }},
    {"min_travel_rad", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.min_travel_rad = c.nonNegative(f);
     }},
    {"plausibility_rad", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.plausibility_rad = c.nonNegative(f);
     }},
    // CiA 402 object 0x6098: -128..127 (35/37: current position, 1..34: switches and index).
    {"drive_method", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.drive_method = static_cast<int>(c.integer(f, -128, 127));
     }},
    {"drive_offset_rad", false,
     [](const YamlContext& c, const Field& f, HomingConfig& s) {
       s.drive_offset_rad = c.number(f);
     }},
}};

// --- robot-wide sections ---------------------------------------------------------

inline const std::array<FieldSpec<SafetyConfig>, 11> kSafetyFields{{
    {"setpoint_timeout_s", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.setpoint_timeout_s = c.positiveAtMost(f, kMaxTimeS);
     }},
    {"overrun_fault_limit", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.overrun_fault_limit = static_cast<unsigned>(c.integer(f, 1, 1'000'000));
     }},
    {"encoder_jump_rad", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.encoder_jump_rad = c.positive(f);
     }},
    {"stuck_encoder_time_s", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.stuck_encoder_time_s = c.positiveAtMost(f, kMaxTimeS);
     }},
    {"stuck_encoder_current_a", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.stuck_encoder_current_a = c.nonNegative(f);
     }},
    {"position_margin_rad", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.position_margin_rad = c.nonNegative(f);
     }},
    // > 0: a zero would silently switch the ramp off (the velocity and
    // acceleration limits still bound the reference, but not its jerk).
    {"enable_ramp_s", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.enable_ramp_s = c.positiveAtMost(f, kMaxTimeS);
     }},
    {"hold_damping_a_s_per_rad", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.hold_damping_a_s_per_rad = c.nonNegativeAtMost(f, kMaxGain);
     }},
    {"stall_fault_s", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.stall_fault_s = c.positiveAtMost(f, 10.0);
       if (s.stall_fault_s < 1e-3) {
         c.fail(f, "must be at least 0.001 s");
       }
     }},
    {"lost_frame_tolerance", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.lost_frame_tolerance = static_cast<unsigned>(c.integer(f, 0, 1000));
     }},
    {"current_filter_s", false,
     [](const YamlContext& c, const Field& f, SafetyConfig& s) {
       s.current_filter_s = c.positiveAtMost(f, 1.0);
     }},
}};

// Scalar top-level keys; the structured ones are read by hand below.
inline const std::array<FieldSpec<RobotConfig>, 6> kRobotScalarFields{{
    {"name", true,
     [](const YamlContext& c, const Field& f, RobotConfig& s) { s.name = c.identifier(f); }},
    {"period_ns", true,
     [](const YamlContext& c, const Field& f, RobotConfig& s) {
       s.period_ns = c.integer(f, 1, kMaxPeriodNs);
     }},
    {"rt_priority", true,
     [](const YamlContext& c, const Field& f, RobotConfig& s) {
       s.rt_priority = static_cast<int>(c.integer(f, 1, 99));
     }},
    {"cpu", false,
     [](const YamlContext& c, const Field& f, RobotConfig& s) {
       s.cpu = static_cast<int>(c.integer(f, -1, kMaxCpu));
     }},
    {"velocity_filter_hz", false,
     [](const YamlContext& c, const Field& f, RobotConfig& s) {
       s.velocity_filter_hz = c.positive(f);
     }},
    {"max_overshoot_rad", false,
     [](const YamlContext& c, const Field& f, RobotConfig& s) {
       s.max_overshoot_rad = c.nonNegative(f);
     }},
}};

inline const std::vector<std::string_view> kActuatorSections{"encoder", "adc",   "output", "limits",
                                                             "gains",   "plant", "homing"};

inline std::vector<std::string_view> actuatorKeys() {
  std::vector<std::string_view> keys{"name"};
  keys.insert(keys.end(), kActuatorSections.begin(), kActuatorSections.end());
  return keys;
}

inline const std::vector<std::string_view> kCouplingKeys{"joint", "actuator", "ratio",
                                                         "link_inertia_kg_m2"};

}  // namespace skillsynth::hal::detail
