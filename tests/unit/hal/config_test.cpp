// Robot description loader: what a valid file becomes, and one test per kind
// of bad input, each asserting the exact `file:line: field: problem`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "skillsynth/hal/config_error.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"

namespace skillsynth::hal {
namespace {

// A small valid description. Line numbers matter: the error tests below
// replace numbered lines and expect the line in the message.
constexpr const char* kBase = R"(name: test_robot
period_ns: 2000000
rt_priority: 80
cpu: -1
velocity_filter_hz: 50
max_overshoot_rad: 0.005
safety:
  setpoint_timeout_s: 0.2
  overrun_fault_limit: 5
actuator_defaults:
  encoder:
    counts_per_rev: 512
    gear_ratio: 100
    sign: 1
    counter_bits: 16
  adc:
    bits: 16
    volts_min: -10
    volts_max: 10
    amps_per_volt: 0.1
  output:
    units_per_amp: 20
    min: -10
    max: 10
  limits:
    position_min_rad: -0.5
    position_max_rad: 1.5
    velocity_max_rad_s: 6
    current_max_a: 0.5
  gains:
    kp_a_per_rad: 1.6
    kd_a_s_per_rad: 0.022
  plant:
    torque_constant_nm_per_a: 0.008
    back_emf_v_s_per_rad: 0.008
    winding_resistance_ohm: 20
    rotor_inertia_kg_m2: 5.0e-8
    link_inertia_kg_m2: 2.0e-5
    viscous_nm_s_per_rad: 0.002
    coulomb_nm: 0.001
    amplifier_gain_v_per_v: 1
actuators:
  - name: a0
    encoder:
      offset_rad: 0.1
  - name: a1
    limits: {position_min_rad: -0.3, position_max_rad: 0.3}
  - name: a2
joints: [a0, a1, a2, a2_tip]
couplings:
  - {joint: a2_tip, actuator: a2, ratio: 1.0, link_inertia_kg_m2: 2.0e-6}
kinematics:
  anything: [goes, {here: 1}]
)";

// kBase with numbered lines (1-based) replaced; a replacement may hold
// several lines (later line numbers then shift) or none.
std::string edit(const std::vector<std::pair<int, std::string>>& replacements) {
  std::istringstream in(kBase);
  std::string out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    for (const auto& [at, text] : replacements) {
      if (at == n) {
        line = text;
      }
    }
    out += line + '\n';
  }
  return out;
}

std::string errorOf(const std::string& text) {
  try {
    (void)loadRobotConfigFromString(text, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(loaded without error)";
}

TEST(RobotConfig, BaseLoadsAndMergesDefaultsKeyByKey) {
  const RobotConfig c = loadRobotConfigFromString(kBase, "test.yaml");
  EXPECT_EQ(c.name, "test_robot");
  EXPECT_EQ(c.source_file, "test.yaml");
  EXPECT_EQ(c.period_ns, 2'000'000);
  EXPECT_EQ(c.rt_priority, 80);
  EXPECT_EQ(c.cpu, -1);
  EXPECT_DOUBLE_EQ(c.velocity_filter_hz, 50.0);
  EXPECT_DOUBLE_EQ(c.max_overshoot_rad, 0.005);
  EXPECT_DOUBLE_EQ(c.safety.setpoint_timeout_s, 0.2);
  EXPECT_EQ(c.safety.overrun_fault_limit, 5U);
  EXPECT_DOUBLE_EQ(c.safety.encoder_jump_rad, SafetyConfig{}.encoder_jump_rad);  // default

  ASSERT_EQ(c.actuators.size(), 3U);
  EXPECT_EQ(c.actuators[0].name, "a0");
  EXPECT_DOUBLE_EQ(c.actuators[0].encoder.offset_rad, 0.1);      // own
  EXPECT_DOUBLE_EQ(c.actuators[0].encoder.counts_per_rev, 512);  // default
  EXPECT_EQ(c.actuators[0].encoder.counter_bits, 16U);
  EXPECT_DOUBLE_EQ(c.actuators[1].limits.position_min_rad, -0.3);
  EXPECT_DOUBLE_EQ(c.actuators[1].limits.position_max_rad, 0.3);
  EXPECT_DOUBLE_EQ(c.actuators[1].limits.velocity_max_rad_s, 6.0);  // kept from defaults
  EXPECT_DOUBLE_EQ(c.actuators[2].encoder.offset_rad, 0.0);         // optional, not given
  EXPECT_DOUBLE_EQ(c.actuators[2].adc.amps_per_volt, 0.1);
  EXPECT_DOUBLE_EQ(c.actuators[2].output.units_per_amp, 20.0);
  EXPECT_DOUBLE_EQ(c.actuators[2].gains.kp_a_per_rad, 1.6);
  EXPECT_DOUBLE_EQ(c.actuators[2].gains.kd_a_s_per_rad, 0.022);
  EXPECT_DOUBLE_EQ(c.actuators[2].plant.rotor_inertia_kg_m2, 5.0e-8);
  EXPECT_DOUBLE_EQ(c.actuators[2].plant.adc_noise_a, 0.0);

  EXPECT_EQ(c.joints, (std::vector<std::string>{"a0", "a1", "a2", "a2_tip"}));
  ASSERT_EQ(c.couplings.size(), 1U);
  EXPECT_EQ(c.couplings[0].joint, "a2_tip");
  EXPECT_EQ(c.couplings[0].actuator, "a2");
  EXPECT_DOUBLE_EQ(c.couplings[0].ratio, 1.0);
  EXPECT_DOUBLE_EQ(c.couplings[0].link_inertia_kg_m2, 2.0e-6);
}

TEST(RobotConfig, JointsDefaultToTheActuatorsAndOptionalSectionsToDefaults) {
  const RobotConfig c = loadRobotConfigFromString(
      edit({{4, ""}, {7, ""}, {8, ""}, {9, ""}, {49, ""}, {50, ""}, {51, ""}}), "test.yaml");
  EXPECT_EQ(c.joints, (std::vector<std::string>{"a0", "a1", "a2"}));
  EXPECT_TRUE(c.couplings.empty());
  EXPECT_EQ(c.cpu, -1);
  EXPECT_DOUBLE_EQ(c.safety.setpoint_timeout_s, SafetyConfig{}.setpoint_timeout_s);
}

TEST(RobotConfig, ActuatorsMayStateEverythingWithoutDefaults) {
  // No actuator_defaults section at all: a single fully specified actuator.
  const std::string text = R"(name: one
period_ns: 1000000
rt_priority: 90
actuators:
  - name: j
    encoder: {counts_per_rev: 4096, gear_ratio: 50, sign: -1, counter_bits: 32}
    adc: {bits: 12, volts_min: 0, volts_max: 5, amps_per_volt: 2, offset_a: -5}
    output: {units_per_amp: 400, min: -1000, max: 1000}
    limits: {position_min_rad: -6.28, position_max_rad: 6.28, velocity_max_rad_s: 3.14,
             current_max_a: 2.4}
    gains: {kp_a_per_rad: 0, kd_a_s_per_rad: 0}
    plant: {torque_constant_nm_per_a: 0.1, back_emf_v_s_per_rad: 0.1,
            winding_resistance_ohm: 0.5, rotor_inertia_kg_m2: 1e-5, link_inertia_kg_m2: 1,
            viscous_nm_s_per_rad: 0, coulomb_nm: 0, amplifier_gain_v_per_v: 0.0012,
            adc_noise_a: 0.01}
)";
  const RobotConfig c = loadRobotConfigFromString(text, "one.yaml");
  ASSERT_EQ(c.actuators.size(), 1U);
  EXPECT_EQ(c.actuators[0].encoder.sign, -1);
  EXPECT_DOUBLE_EQ(c.actuators[0].encoder.gear_ratio, 50.0);
  EXPECT_EQ(c.actuators[0].encoder.counter_bits, 32U);
  EXPECT_DOUBLE_EQ(c.actuators[0].adc.offset_a, -5.0);
  EXPECT_DOUBLE_EQ(c.actuators[0].plant.adc_noise_a, 0.01);
  EXPECT_EQ(c.joints, (std::vector<std::string>{"j"}));
}

TEST(RobotConfig, ErrorCarriesFileLineAndField) {
  try {
    (void)loadRobotConfigFromString(edit({{15, "    counter_bits: 12"}}), "test.yaml");
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.line(), 15);
    EXPECT_EQ(e.field(), "actuator_defaults.encoder.counter_bits");
    EXPECT_EQ(e.problem(), "must be 16, 24 or 32, got 12");
    EXPECT_STREQ(e.what(),
                 "test.yaml:15: actuator_defaults.encoder.counter_bits: must be 16, 24 or 32, "
                 "got 12");
  }
}

struct BadCase {
  const char* name;
  std::vector<std::pair<int, std::string>> edits;
  const char* message;
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.name;
}

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, NamesFileLineAndField) {
  EXPECT_EQ(errorOf(edit(GetParam().edits)), GetParam().message);
}

// clang-format off
const BadCase kBadCases[] = {
  // --- syntax and structure
  {"YamlSyntax", {{47, "    limits: {position_min_rad: -0.3, position_max_rad: 0.3"}},
   "test.yaml:48: YAML syntax error: end of map flow not found"},
  {"UnknownTopLevelKey", {{3, "rt_prority: 80"}},
   "test.yaml:3: rt_prority: unknown key (expected one of: name, period_ns, rt_priority, cpu, "
   "velocity_filter_hz, max_overshoot_rad, safety, actuator_defaults, actuators, joints, "
    "couplings, homing_sequence, kinematics, can, daq, physics)"},
  {"UnknownKeyInDefaults", {{12, "    count_per_rev: 512"}},
   "test.yaml:12: actuator_defaults.encoder.count_per_rev: unknown key (expected one of: "
   "counts_per_rev, gear_ratio, sign, offset_rad, counter_bits)"},
  {"UnknownSectionInDefaults", {{30, "  gain:"}},
   "test.yaml:30: actuator_defaults.gain: unknown key (expected one of: encoder, adc, output, "
   "limits, gains, plant, homing)"},
  {"UnknownKeyInActuator", {{44, "    encodr:"}},
   "test.yaml:44: actuators[0].encodr: unknown key (expected one of: name, encoder, adc, "
   "output, limits, gains, plant, homing)"},
  // --- homing (line 48 is `  - name: a2`; its homing section lands on line 49)
  {"HomingUnknownKey", {{48, "  - name: a2\n    homing: {method: hard_stop, speed: 1}"}},
   "test.yaml:49: actuators[2].homing.speed: unknown key (expected one of: method, direction, "
   "speed_rad_s, current_limit_a, stop_current_a, stop_velocity_rad_s, stop_time_s, "
   "stop_angle_rad, backoff_rad, clearance_rad, max_travel_rad, min_travel_rad, "
   "plausibility_rad, drive_method, drive_offset_rad)"},
  {"HomingUnknownMethod", {{48, "  - name: a2\n    homing: {method: magnet}"}},
   "test.yaml:49: actuators[2].homing.method: must be none, hard_stop, absolute or drive, got "
   "'magnet'"},
  {"HomingMethodMissing", {{48, "  - name: a2\n    homing: {direction: 1}"}},
   "test.yaml:49: actuators[2].homing.method: missing (give it here or in actuator_defaults)"},
  {"HomingDirectionZero", {{48, "  - name: a2\n    homing: {method: hard_stop, direction: 0}"}},
   "test.yaml:49: actuators[2].homing.direction: must be -1 (lower stop) or +1 (upper stop), "
   "got 0"},
  {"HomingBackoffOutsideLimits",
   {{48, "  - name: a2\n    homing: {method: hard_stop, stop_angle_rad: -0.6, backoff_rad: 0.05}"}},
   "test.yaml:49: actuators[2].homing.backoff_rad: leaves the joint at -0.55 rad (stop_angle_rad "
   "- direction x backoff_rad), outside the position limits -0.5 .. 1.5"},
  {"HomingPushAboveStuckCurrent",
   {{48, "  - name: a2\n    homing: {method: hard_stop, current_limit_a: 0.3}"}},
   "test.yaml:49: actuators[2].homing.current_limit_a: must be below the stuck-encoder current "
   "(0.25 A, safety.stuck_encoder_current_a): a joint pressed on its stop does not move"},
  {"HomingStopCurrentUnreachable",
   {{48, "  - name: a2\n    homing: {method: hard_stop, stop_current_a: 0.2}"}},
   "test.yaml:49: actuators[2].homing.stop_current_a: must be below current_limit_a (0.15): the "
   "push on the stop must reach it"},
  {"HomingSpeedAboveLimit", {{48, "  - name: a2\n    homing: {method: hard_stop, speed_rad_s: 7}"}},
   "test.yaml:49: actuators[2].homing.speed_rad_s: must be at most limits.velocity_max_rad_s (6)"},
  {"HomingSequenceUnknownActuator",
   {{48, "  - name: a2\n    homing: {method: hard_stop}\nhoming_sequence: [[a2, a9]]"}},
   "test.yaml:50: homing_sequence[0][1]: no actuator named 'a9'"},
  {"HomingSequenceJointWithoutMethod",
   {{48, "  - name: a2\n    homing: {method: hard_stop}\nhoming_sequence: [[a2], [a0]]"}},
   "test.yaml:50: homing_sequence[1][0]: 'a0' has no homing method (homing.method: none)"},
  {"HomingSequenceTwice",
   {{48, "  - name: a2\n    homing: {method: hard_stop}\nhoming_sequence: [[a2], [a2]]"}},
   "test.yaml:50: homing_sequence[1][0]: 'a2' is listed twice"},
  {"UnknownKeyInActuatorSection", {{47, "    limits: {position_min_rad: -0.3, position_max: 0.3}"}},
   "test.yaml:47: actuators[1].limits.position_max: unknown key (expected one of: "
   "position_min_rad, position_max_rad, velocity_max_rad_s, current_max_a, "
   "acceleration_max_rad_s2, current_fault_a, i2t_continuous_a, i2t_peak_time_s)"},
  {"UnknownKeyInSafety", {{9, "  overrun_limit: 5"}},
   "test.yaml:9: safety.overrun_limit: unknown key (expected one of: setpoint_timeout_s, "
   "overrun_fault_limit, encoder_jump_rad, stuck_encoder_time_s, stuck_encoder_current_a, "
   "position_margin_rad, enable_ramp_s, hold_damping_a_s_per_rad, stall_fault_s, "
   "lost_frame_tolerance, current_filter_s)"},
  {"UnknownKeyInCoupling", {{51, "  - {joint: a2_tip, actuator: a2, ratio: 1.0, inertia: 2.0e-6}"}},
   "test.yaml:51: couplings[0].inertia: unknown key (expected one of: joint, actuator, ratio, "
   "link_inertia_kg_m2)"},
  {"DuplicateKey", {{14, "    sign: 1\n    gear_ratio: 50"}},
   "test.yaml:15: actuator_defaults.encoder.gear_ratio: duplicate key (first at line 13)"},
  {"SectionNotAMap", {{44, "    encoder: 5"}, {45, ""}},
   "test.yaml:44: actuators[0].encoder: expected a map, got '5'"},
  {"ActuatorsNotAList", {{42, "actuators: a0"}, {43, ""}, {44, ""}, {45, ""}, {46, ""}, {47, ""},
                         {48, ""}},
   "test.yaml:42: actuators: expected a list, got 'a0'"},
  // --- missing values
  {"MissingTopLevelKey", {{2, ""}},
   "test.yaml:1: period_ns: missing"},
  {"MissingActuatorField", {{15, ""}},
   "test.yaml:44: actuators[0].encoder.counter_bits: missing (give it here or in "
   "actuator_defaults)"},
  {"MissingActuatorName", {{48, "  - {}"}},
   "test.yaml:48: actuators[2].name: missing"},
  {"EmptyValue", {{13, "    gear_ratio:"}},
   "test.yaml:13: actuator_defaults.encoder.gear_ratio: expected a number, got nothing"},
  // --- types
  {"TextForNumber", {{13, "    gear_ratio: fast"}},
   "test.yaml:13: actuator_defaults.encoder.gear_ratio: expected a number, got 'fast'"},
  {"QuotedNumber", {{13, "    gear_ratio: \"100\""}},
   "test.yaml:13: actuator_defaults.encoder.gear_ratio: expected a number, got the quoted "
   "string '100'"},
  {"MapForNumber", {{45, "      offset_rad: {x: 1}"}},
   "test.yaml:45: actuators[0].encoder.offset_rad: expected a number, got a map"},
  {"FractionForInteger", {{3, "rt_priority: 80.5"}},
   "test.yaml:3: rt_priority: expected an integer, got '80.5'"},
  {"ExponentForInteger", {{2, "period_ns: 2e6"}},
   "test.yaml:2: period_ns: expected an integer, got '2e6'"},
  {"NameNotAnIdentifier", {{46, "  - name: a-1"}},
   "test.yaml:46: actuators[1].name: must be a name of letters, digits and '_' not starting "
   "with a digit, got 'a-1'"},
  // --- finiteness
  {"NanValue", {{31, "    kp_a_per_rad: .nan"}},
   "test.yaml:31: actuator_defaults.gains.kp_a_per_rad: must be a finite number, got '.nan'"},
  {"InfValue", {{26, "    position_min_rad: -.inf"}},
   "test.yaml:26: actuator_defaults.limits.position_min_rad: must be a finite number, got "
   "'-.inf'"},
  {"OverflowingValue", {{36, "    winding_resistance_ohm: 1e999"}},
   "test.yaml:36: actuator_defaults.plant.winding_resistance_ohm: must be a finite number, got "
   "'1e999'"},
  // --- encoder ranges
  {"CountsPerRevZero", {{12, "    counts_per_rev: 0"}},
   "test.yaml:12: actuator_defaults.encoder.counts_per_rev: must be > 0, got 0"},
  {"GearRatioZero", {{13, "    gear_ratio: 0"}},
   "test.yaml:13: actuator_defaults.encoder.gear_ratio: must be > 0, got 0"},
  // The direction is the encoder's sign; a negative ratio was accepted before.
  {"GearRatioNegative", {{13, "    gear_ratio: -100"}},
   "test.yaml:13: actuator_defaults.encoder.gear_ratio: must be > 0, got -100"},
  // 0 switched the enable ramp off silently.
  {"EnableRampZero", {{9, "  enable_ramp_s: 0"}},
   "test.yaml:9: safety.enable_ramp_s: must be > 0, got 0"},
  // llround(s * 1e9) overflowed for huge times.
  {"TimeoutUnbounded", {{8, "  setpoint_timeout_s: 1e12"}},
   "test.yaml:8: safety.setpoint_timeout_s: must be <= 3600, got 1e+12"},
  {"SignZero", {{14, "    sign: 0"}},
   "test.yaml:14: actuator_defaults.encoder.sign: must be -1 or +1, got 0"},
  {"SignTwo", {{14, "    sign: 2"}},
   "test.yaml:14: actuator_defaults.encoder.sign: must be -1 or +1, got 2"},
  {"CounterBitsInActuator", {{45, "      counter_bits: 12"}},
   "test.yaml:45: actuators[0].encoder.counter_bits: must be 16, 24 or 32, got 12"},
  {"PositionRangeBeyondCounter", {{12, "    counts_per_rev: 2048"}},
   "test.yaml:27: actuator_defaults.limits.position_max_rad: is 45633 counts from "
   "encoder.offset_rad, beyond the 16-bit counter's signed range (32767)"},
  {"VelocityTooFastToUnwrap", {{28, "    velocity_max_rad_s: 300"}, {26, "    position_min_rad: -0.1"},
                               {27, "    position_max_rad: 0.1"}, {12, "    counts_per_rev: 8192"},
                               {47, ""}},
   "test.yaml:28: actuator_defaults.limits.velocity_max_rad_s: moves 78228 counts per period, "
   "too close to half the 16-bit counter range for unwrapping (check encoder resolution and "
   "counter_bits)"},
  // --- A/D
  {"AdcBitsTooFew", {{17, "    bits: 7"}},
   "test.yaml:17: actuator_defaults.adc.bits: must be in 8..24, got 7"},
  {"AdcBitsTooMany", {{17, "    bits: 25"}},
   "test.yaml:17: actuator_defaults.adc.bits: must be in 8..24, got 25"},
  {"AdcVoltsNotOrdered", {{19, "    volts_max: -10"}},
   "test.yaml:19: actuator_defaults.adc.volts_max: must be greater than volts_min (-10)"},
  {"AmpsPerVoltZero", {{20, "    amps_per_volt: 0"}},
   "test.yaml:20: actuator_defaults.adc.amps_per_volt: must be > 0, got 0"},
  {"CurrentLimitBeyondAdc", {{20, "    amps_per_volt: 0.04"}},
   "test.yaml:29: actuator_defaults.limits.current_max_a: exceeds what the A/D channel "
   "measures (-0.4 .. 0.4 A)"},
  // --- output
  {"UnitsPerAmpNegative", {{22, "    units_per_amp: -20"}},
   "test.yaml:22: actuator_defaults.output.units_per_amp: must be > 0, got -20"},
  {"OutputNotOrdered", {{24, "    max: -10"}},
   "test.yaml:24: actuator_defaults.output.max: must be greater than min (-10)"},
  {"OutputExcludesZero", {{23, "    min: 1"}},
   "test.yaml:23: actuator_defaults.output.min: must be <= 0 so that a zero output is possible"},
  // --- limits
  {"PositionLimitsNotOrdered", {{47, "    limits: {position_min_rad: 0.3, position_max_rad: 0.3}"}},
   "test.yaml:47: actuators[1].limits.position_max_rad: must be greater than position_min_rad "
   "(0.3)"},
  {"VelocityLimitZero", {{28, "    velocity_max_rad_s: 0"}},
   "test.yaml:28: actuator_defaults.limits.velocity_max_rad_s: must be > 0, got 0"},
  {"CurrentLimitNegative", {{29, "    current_max_a: -0.5"}},
   "test.yaml:29: actuator_defaults.limits.current_max_a: must be > 0, got -0.5"},
  // --- gains
  {"KpNegative", {{31, "    kp_a_per_rad: -1.6"}},
   "test.yaml:31: actuator_defaults.gains.kp_a_per_rad: must be >= 0, got -1.6"},
  {"KdNegative", {{32, "    kd_a_s_per_rad: -0.1"}},
   "test.yaml:32: actuator_defaults.gains.kd_a_s_per_rad: must be >= 0, got -0.1"},
  // --- plant
  {"TorqueConstantZero", {{34, "    torque_constant_nm_per_a: 0"}},
   "test.yaml:34: actuator_defaults.plant.torque_constant_nm_per_a: must be > 0, got 0"},
  {"RotorInertiaNegative", {{37, "    rotor_inertia_kg_m2: -5e-8"}},
   "test.yaml:37: actuator_defaults.plant.rotor_inertia_kg_m2: must be > 0, got -5e-08"},
  {"ViscousNegative", {{39, "    viscous_nm_s_per_rad: -0.002"}},
   "test.yaml:39: actuator_defaults.plant.viscous_nm_s_per_rad: must be >= 0, got -0.002"},
  {"AmplifierGainZero", {{41, "    amplifier_gain_v_per_v: 0"}},
   "test.yaml:41: actuator_defaults.plant.amplifier_gain_v_per_v: must be > 0, got 0"},
  // --- timing
  {"PeriodZero", {{2, "period_ns: 0"}},
   "test.yaml:2: period_ns: must be in 1..100000000, got 0"},
  {"PeriodAbove100ms", {{2, "period_ns: 100000001"}},
   "test.yaml:2: period_ns: must be in 1..100000000, got 100000001"},
  {"PriorityZero", {{3, "rt_priority: 0"}},
   "test.yaml:3: rt_priority: must be in 1..99, got 0"},
  {"PriorityAbove99", {{3, "rt_priority: 100"}},
   "test.yaml:3: rt_priority: must be in 1..99, got 100"},
  {"CpuBelowMinusOne", {{4, "cpu: -2"}},
   "test.yaml:4: cpu: must be in -1..1023, got -2"},
  {"VelocityFilterAboveNyquist", {{5, "velocity_filter_hz: 250"}},
   "test.yaml:5: velocity_filter_hz: must be below half the loop rate (250 Hz)"},
  {"OvershootNegative", {{6, "max_overshoot_rad: -0.1"}},
   "test.yaml:6: max_overshoot_rad: must be >= 0, got -0.1"},
  {"SetpointTimeoutShorterThanPeriod", {{8, "  setpoint_timeout_s: 0.001"}},
   "test.yaml:8: safety.setpoint_timeout_s: must be longer than one period (0.002 s)"},
  {"OverrunLimitZero", {{9, "  overrun_fault_limit: 0"}},
   "test.yaml:9: safety.overrun_fault_limit: must be in 1..1000000, got 0"},
  // --- actuators, joints, couplings
  {"NoActuators", {{42, "actuators: []"}, {43, ""}, {44, ""}, {45, ""}, {46, ""}, {47, ""},
                   {48, ""}},
   "test.yaml:42: actuators: must list 1 to 32 actuators, got 0"},
  {"DuplicateActuatorName", {{48, "  - name: a0"}},
   "test.yaml:48: actuators[2].name: duplicate actuator name 'a0' (first at line 43)"},
  {"JointsMissAnActuator", {{49, "joints: [a0, a2, a2_tip]"}},
   "test.yaml:49: joints: does not list actuator 'a1' (every actuator is a joint)"},
  {"DuplicateJoint", {{49, "joints: [a0, a1, a2, a2_tip, a1]"}},
   "test.yaml:49: joints[4]: duplicate joint name 'a1' (first at line 49)"},
  {"JointNeitherActuatorNorCoupled", {{49, "joints: [a0, a1, a2, a2_tip, a1_tip]"}},
   "test.yaml:49: joints[4]: 'a1_tip' is neither an actuator nor the joint of a coupling"},
  {"CouplingToUnknownActuator", {{51, "  - {joint: a2_tip, actuator: a3, ratio: 1.0}"}},
   "test.yaml:51: couplings[0].actuator: no actuator named 'a3'"},
  {"CouplingOfUnlistedJoint", {{51, "  - {joint: a2_end, actuator: a2, ratio: 1.0}"}},
   "test.yaml:51: couplings[0].joint: 'a2_end' is not listed in joints"},
  {"CouplingOfAnActuator", {{51, "  - {joint: a1, actuator: a2, ratio: 1.0}"}},
   "test.yaml:51: couplings[0].joint: 'a1' is an actuator; only a joint without one can be "
   "coupled"},
  {"JointCoupledTwice", {{51, "  - {joint: a2_tip, actuator: a2, ratio: 1.0}\n"
                              "  - {joint: a2_tip, actuator: a1, ratio: 0.5}"}},
   "test.yaml:52: couplings[1].joint: 'a2_tip' is already coupled by couplings[0]"},
  {"CouplingRatioZero", {{51, "  - {joint: a2_tip, actuator: a2, ratio: 0}"}},
   "test.yaml:51: couplings[0].ratio: must not be 0"},
  {"CouplingInertiaNegative", {{51, "  - {joint: a2_tip, actuator: a2, ratio: 1, "
                                    "link_inertia_kg_m2: -1e-6}"}},
   "test.yaml:51: couplings[0].link_inertia_kg_m2: must be >= 0, got -1e-06"},
};
// clang-format on

INSTANTIATE_TEST_SUITE_P(Errors, BadConfig, ::testing::ValuesIn(kBadCases),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(RobotConfigErrors, EmptyDocument) {
  EXPECT_EQ(errorOf(""), "test.yaml: expected a map, got nothing");
}

TEST(RobotConfigErrors, TooManyActuators) {
  std::string text = "name: big\nperiod_ns: 2000000\nrt_priority: 80\n";
  text += std::string(kBase).substr(std::string(kBase).find("actuator_defaults:"));
  text = text.substr(0, text.find("actuators:"));
  text += "actuators:\n";
  for (std::size_t i = 0; i <= kMaxJoints; ++i) {
    text += "  - name: j" + std::to_string(i) + "\n";
  }
  EXPECT_EQ(errorOf(text), "test.yaml:36: actuators: must list 1 to 32 actuators, got 33");
}

TEST(RobotConfigErrors, KinematicsSectionIsNotValidated) {
  // Anything under kinematics: is the host kinematics code's business.
  EXPECT_NO_THROW((void)loadRobotConfigFromString(edit({{53, "  dh: [[1, 2], {bogus_key: .nan}]"}}),
                                                  "test.yaml"));
}

TEST(RobotConfigErrors, MissingFile) {
  try {
    (void)loadRobotConfig("no/such/robot.yaml");
    FAIL() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "no/such/robot.yaml: cannot open: no such file");
    EXPECT_EQ(e.line(), 0);
  }
}

TEST(RobotConfigErrors, FileNameAppearsInMessages) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path path = dir / "skillsynth_hal_config_test_bad.yaml";
  {
    std::ofstream out(path);
    out << edit({{3, "rt_priority: 120"}});
  }
  try {
    (void)loadRobotConfig(path);
    ADD_FAILURE() << "loaded";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":3: rt_priority: must be in 1..99, got 120");
  }
  std::filesystem::remove(path);
}

// --- every edit either loads a valid description or fails cleanly ---------------

// What any description the loader accepts must satisfy.
void expectValid(const RobotConfig& c, const std::string& context) {
  SCOPED_TRACE(context);
  EXPECT_GT(c.period_ns, 0);
  EXPECT_LE(c.period_ns, 100'000'000);
  EXPECT_GE(c.rt_priority, 1);
  EXPECT_LE(c.rt_priority, 99);
  ASSERT_GE(c.actuators.size(), 1U);
  ASSERT_LE(c.actuators.size(), kMaxJoints);
  for (const ActuatorConfig& a : c.actuators) {
    EXPECT_GT(a.encoder.counts_per_rev, 0.0);
    EXPECT_NE(a.encoder.gear_ratio, 0.0);
    EXPECT_TRUE(a.encoder.sign == 1 || a.encoder.sign == -1);
    EXPECT_TRUE(a.encoder.counter_bits == 16 || a.encoder.counter_bits == 24 ||
                a.encoder.counter_bits == 32);
    EXPECT_LT(a.adc.volts_min, a.adc.volts_max);
    EXPECT_LE(a.output.min, 0.0);
    EXPECT_GE(a.output.max, 0.0);
    EXPECT_LT(a.output.min, a.output.max);
    EXPECT_LT(a.limits.position_min_rad, a.limits.position_max_rad);
    EXPECT_GT(a.limits.current_max_a, 0.0);
    EXPECT_GE(a.gains.kp_a_per_rad, 0.0);
    EXPECT_GE(a.gains.kd_a_s_per_rad, 0.0);
    EXPECT_GT(a.plant.winding_resistance_ohm, 0.0);
  }
  for (const ActuatorConfig& a : c.actuators) {
    EXPECT_NE(std::find(c.joints.begin(), c.joints.end(), a.name), c.joints.end());
  }
  for (const CouplingConfig& k : c.couplings) {
    EXPECT_NE(std::find(c.joints.begin(), c.joints.end(), k.joint), c.joints.end());
    EXPECT_NE(k.ratio, 0.0);
  }
}

TEST(RobotConfigRobustness, EveryLineDeletedOrGarbledFailsCleanly) {
  const char* garbage[] = {
      "",      "x",    "-1",  "0",    "1e400", "[1, 2]", "{a: 1}",
      "\"q\"", ".nan", "- 3", "&a 1", "*nope", "0x10",   "99999999999999999999"};
  std::istringstream in(kBase);
  std::string line;
  std::size_t failures = 0;
  for (int n = 1; std::getline(in, line); ++n) {
    std::vector<std::string> variants{""};  // the line deleted
    const std::size_t colon = line.find(':');
    for (const char* g : garbage) {
      if (colon != std::string::npos) {
        variants.push_back(line.substr(0, colon + 1) + " " + g);
      }
      variants.push_back(line + g);
    }
    for (const std::string& v : variants) {
      const std::string context = "line " + std::to_string(n) + " -> '" + v + "'";
      try {
        expectValid(loadRobotConfigFromString(edit({{n, v}}), "test.yaml"), context);
      } catch (const ConfigError& e) {
        ++failures;
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("test.yaml", 0), 0U) << context << ": " << what;
        EXPECT_GE(e.line(), 0) << context;
        EXPECT_FALSE(e.problem().empty()) << context;
      } catch (const std::exception& e) {
        ADD_FAILURE() << context << ": not a ConfigError: " << e.what();
      }
    }
  }
  EXPECT_GT(failures, 500U);  // most edits are errors; the loop must have run
}

// --- the shipped robot descriptions ---------------------------------------------

std::filesystem::path sourceDir() {
  const char* dir = std::getenv("SKILLSYNTH_SOURCE_DIR");
  return dir != nullptr ? std::filesystem::path(dir) : std::filesystem::current_path();
}

TEST(ShippedConfig, GifuHandLoads) {
  const RobotConfig c = loadRobotConfig(sourceDir() / "config/gifu_hand.yaml");
  EXPECT_EQ(c.name, "gifu_hand");
  EXPECT_EQ(c.period_ns, 2'000'000);
  EXPECT_EQ(c.rt_priority, 80);
  const std::vector<std::string> actuators{
      "thumb_j1",  "thumb_j2",   "thumb_j3",    "thumb_j4",   "index_abd", "index_prox",
      "index_mid", "middle_abd", "middle_prox", "middle_mid", "ring_abd",  "ring_prox",
      "ring_mid",  "little_abd", "little_prox", "little_mid"};
  ASSERT_EQ(c.actuators.size(), actuators.size());
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    EXPECT_EQ(c.actuators[i].name, actuators[i]);
    EXPECT_EQ(c.actuators[i].encoder.counter_bits, 16U);
    // Voltage drive: a current maps to the voltage that drives it at standstill.
    EXPECT_DOUBLE_EQ(
        c.actuators[i].output.units_per_amp,
        c.actuators[i].plant.winding_resistance_ohm / c.actuators[i].plant.amplifier_gain_v_per_v);
  }
  EXPECT_EQ(c.joints.size(), 20U);
  ASSERT_EQ(c.couplings.size(), 4U);
  const char* fingers[] = {"index", "middle", "ring", "little"};
  for (std::size_t f = 0; f < 4; ++f) {
    EXPECT_EQ(c.couplings[f].joint, std::string(fingers[f]) + "_dist");
    EXPECT_EQ(c.couplings[f].actuator, std::string(fingers[f]) + "_mid");
    EXPECT_DOUBLE_EQ(c.couplings[f].ratio, 1.0);
    EXPECT_GT(c.couplings[f].link_inertia_kg_m2, 0.0);
  }
  EXPECT_GT(c.max_overshoot_rad, 0.0);
  // Homing: every actuator on a hard stop, flexion towards the lower stop
  // 0.1 rad beyond the limit, abduction towards +0.45; one finger at a time.
  for (const ActuatorConfig& a : c.actuators) {
    EXPECT_EQ(a.homing.method, HomingMethod::kHardStop) << a.name;
    const bool abduction = a.name.find("_abd") != std::string::npos;
    EXPECT_EQ(a.homing.direction, abduction ? 1 : -1) << a.name;
    EXPECT_DOUBLE_EQ(a.homing.stop_angle_rad,
                     abduction ? a.limits.position_max_rad + 0.1 : a.limits.position_min_rad - 0.1)
        << a.name;
    EXPECT_DOUBLE_EQ(a.homing.current_limit_a, 0.15) << a.name;
  }
  ASSERT_EQ(c.homing_sequence.size(), 5U);
  EXPECT_EQ(c.homing_sequence[0], (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(c.homing_sequence[4], (std::vector<std::size_t>{13, 14, 15}));
}

TEST(RobotConfigHoming, AHomingSectionIsReadAndMergedOverTheDefaults) {
  const RobotConfig c = loadRobotConfigFromString(
      edit({{48,
             "  - name: a2\n    homing: {method: hard_stop, direction: 1, stop_angle_rad: 1.6, "
             "backoff_rad: 0.2, speed_rad_s: 0.3}"}}),
      "test.yaml");
  EXPECT_EQ(c.actuators[0].homing.method, HomingMethod::kNone);  // no section: trusts its counter
  const HomingConfig& h = c.actuators[2].homing;
  EXPECT_EQ(h.method, HomingMethod::kHardStop);
  EXPECT_EQ(h.direction, 1);
  EXPECT_DOUBLE_EQ(h.stop_angle_rad, 1.6);
  EXPECT_DOUBLE_EQ(h.backoff_rad, 0.2);
  EXPECT_DOUBLE_EQ(h.speed_rad_s, 0.3);
  EXPECT_DOUBLE_EQ(h.current_limit_a, HomingConfig{}.current_limit_a);  // default kept
  EXPECT_TRUE(c.homing_sequence.empty());
}

TEST(ShippedConfig, Ur5Loads) {
  const RobotConfig c = loadRobotConfig(sourceDir() / "config/ur5.yaml");
  EXPECT_EQ(c.name, "ur5");
  const std::vector<std::string> actuators{"shoulder_pan", "shoulder_lift", "elbow",
                                           "wrist_1",      "wrist_2",       "wrist_3"};
  ASSERT_EQ(c.actuators.size(), actuators.size());
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const ActuatorConfig& a = c.actuators[i];
    EXPECT_EQ(a.name, actuators[i]);
    EXPECT_EQ(a.encoder.counter_bits, 32U);
    EXPECT_NEAR(a.limits.position_min_rad, -2.0 * 3.141592653589793, 1e-6);
    EXPECT_NEAR(a.limits.position_max_rad, 2.0 * 3.141592653589793, 1e-6);
    EXPECT_DOUBLE_EQ(a.limits.velocity_max_rad_s, 3.14);
  }
  EXPECT_EQ(c.joints, actuators);
  EXPECT_TRUE(c.couplings.empty());
}

}  // namespace
}  // namespace skillsynth::hal
