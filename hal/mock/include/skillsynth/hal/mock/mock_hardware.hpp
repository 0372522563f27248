#pragma once
// The bench backend: a HardwareInterface over one simulated plant per actuator
// (actuator_plant.hpp), with the encoders, A/D converters and faults of real
// hardware. Sensor frames are encoded with hal/conversions.hpp, so their
// quantisation and saturation are exactly what the decoders expect.
//
// Time is simulated: each writeFromRt() latches the outputs and advances the
// plant one robot period; readFromRt() samples it at the current simulated
// time. A loop that never sleeps runs faster than real time; a loop on a
// 2 ms clock runs the plant in step with the wall clock.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/mock/actuator_plant.hpp"
#include "skillsynth/hal/mock/fault_injector.hpp"
#include "skillsynth/hal/mock/gaussian_noise.hpp"
#include "skillsynth/hal/mock/mock_options.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal::mock {

class MockHardware final : public HardwareInterface {
 public:
  /// Builds the plant from `config` (every actuator's plant, encoder, adc and
  /// output sections, the couplings and period_ns). Allocates everything it
  /// will ever need. Non-RT; throws std::invalid_argument naming the field on
  /// a config that cannot describe a plant.
  MockHardware(const RobotConfig& config, const MockOptions& options);

  [[nodiscard]] std::size_t actuatorCount() const noexcept override;
  /// MockOptions::safe_output (zero by default).
  [[nodiscard]] double safeOutput(std::size_t actuator) const noexcept override;
  /// MockOptions::referenced_at_start, for every actuator.
  [[nodiscard]] bool referencedAtStart(std::size_t actuator) const noexcept override;
  /// Arms the plant at the safe outputs. Non-RT.
  void start() override;
  /// Applies the safe outputs; later reads/writes return kNotStarted. Non-RT,
  /// after the loop has stopped calling read/write (as with real devices).
  void stop() noexcept override;

  /// Encoder counts and current codes at the current simulated time, and a
  /// status per actuator (kNoData for an injected lost frame: the frame then
  /// repeats the last values; kDeviceError; kSaturated when the A/D code is
  /// at a range end). RT.
  [[nodiscard]] HalStatus readFromRt(SensorFrame& frame) noexcept override;
  /// Latches the outputs (clamped to the DAC range) and integrates one period.
  /// A frame whose actuator_count differs is rejected (kDeviceError) and the
  /// period runs with zero outputs, as a drive that safe-stops would. RT.
  [[nodiscard]] HalStatus writeFromRt(const OutputFrame& frame) noexcept override;

  // ---- Fault injection: any thread, while the loop runs (see FaultInjector).
  void injectStuckEncoder(std::size_t actuator) noexcept { faults_.injectStuckEncoder(actuator); }
  void injectEncoderJump(std::size_t actuator, std::int64_t counts) noexcept {
    faults_.injectEncoderJump(actuator, counts);
  }
  void injectAdcSaturation(std::size_t actuator) noexcept { faults_.injectAdcSaturation(actuator); }
  void injectDeadActuator(std::size_t actuator) noexcept { faults_.injectDeadActuator(actuator); }
  void injectLateCycle(std::int64_t delay_ns) noexcept { faults_.injectLateCycle(delay_ns); }
  void injectLostFrames(std::size_t actuator, std::uint32_t frames) noexcept {
    faults_.injectLostFrames(actuator, frames);
  }
  void injectDeviceError(std::size_t actuator) noexcept { faults_.injectDeviceError(actuator); }
  void injectReadError(HalStatus status, std::uint32_t reads) noexcept {
    faults_.injectReadError(status, reads);
  }
  void injectWriteError(std::uint32_t writes) noexcept { faults_.injectWriteError(writes); }
  void injectCurrentOffset(std::size_t actuator, double current_a) noexcept {
    faults_.injectCurrentOffset(actuator, current_a);
  }
  void injectJam(std::size_t actuator) noexcept { faults_.injectJam(actuator); }
  void injectMissingStops(std::size_t actuator) noexcept { faults_.injectMissingStops(actuator); }
  void clearFaults() noexcept { faults_.clearFaults(); }
  [[nodiscard]] const FaultInjector& faults() const noexcept { return faults_; }

  // ---- Ground truth for tests: any thread. Values are those after the last
  // writeFromRt (or the initial state); each is atomic on its own.
  [[nodiscard]] std::int64_t simTimeNs() const noexcept;
  [[nodiscard]] double truePositionRad(std::size_t actuator) const noexcept;
  [[nodiscard]] double trueVelocityRadS(std::size_t actuator) const noexcept;
  /// Winding current, A, without noise or quantisation.
  [[nodiscard]] double trueCurrentA(std::size_t actuator) const noexcept;
  /// The output the plant is driven with now: the last written (clamped to
  /// the output range), or the safe output after start()/stop().
  [[nodiscard]] double appliedOutput(std::size_t actuator) const noexcept;
  /// Writes that reached the plant since construction.
  [[nodiscard]] std::uint64_t writes() const noexcept { return writes_.load(kTruthOrder); }
  /// Kinematic joints (config.joints: actuated ones and coupled ones, e.g.
  /// index_dist = ratio * index_mid), rad.
  [[nodiscard]] std::size_t kinematicJointCount() const noexcept { return kinematic_count_; }
  [[nodiscard]] double trueKinematicPositionRad(std::size_t joint) const noexcept;
  /// Index of a kinematic joint by name. Non-RT; throws std::out_of_range.
  [[nodiscard]] std::size_t kinematicJointIndex(std::string_view name) const;
  /// Lumped parameters of an actuator (immutable after construction).
  [[nodiscard]] const ActuatorPlantParams& plantParams(std::size_t actuator) const noexcept;
  /// Sub-step length, s.
  [[nodiscard]] double substepS() const noexcept { return substep_s_; }

 private:
  static constexpr auto kTruthOrder = std::memory_order_relaxed;

  void publishTruth() noexcept;
  void applyStopFaults() noexcept;
  void applyOutputs(const OutputFrame* frame) noexcept;
  [[nodiscard]] std::uint32_t encoderCounts(std::size_t i) noexcept;
  [[nodiscard]] std::int32_t adcCode(std::size_t i) noexcept;

  std::size_t count_ = 0;
  std::int64_t period_ns_ = 0;
  unsigned substeps_ = 1;
  double substep_s_ = 0.0;
  std::uint64_t stamp_offset_ns_ = 0;

  PerJoint<EncoderConfig> encoders_{};
  PerJoint<AdcConfig> adcs_{};
  PerJoint<std::uint32_t> counter_masks_{};
  PerJoint<std::int32_t> adc_top_codes_{};
  PerJoint<double> adc_noise_a_{};
  PerJoint<ActuatorPlant> plants_{};
  PerJoint<std::uint32_t> last_counts_{};    // what the counter showed last (stuck encoder)
  PerJoint<std::int32_t> last_adc_codes_{};  // repeated in a lost frame
  PerJoint<OutputConfig> outputs_config_{};
  JointVector safe_output_{};
  bool referenced_at_start_ = false;
  PerJoint<std::uint32_t> power_up_counts_{};  // MockOptions::encoder_offset_counts, wrapped
  PerJoint<double> stop_min_rad_{};            // the plant's stops as configured
  PerJoint<double> stop_max_rad_{};
  PerJoint<std::uint8_t> stop_fault_{};  // 0 none, 1 jammed, 2 missing: applied to the plant

  std::size_t kinematic_count_ = 0;
  PerJoint<std::size_t> kinematic_actuator_{};  // actuator a kinematic joint follows
  PerJoint<double> kinematic_ratio_{};
  std::vector<std::string> kinematic_names_;

  GaussianNoise noise_;
  FaultInjector faults_;
  std::atomic<bool> started_{false};

  // RT-thread state and its published copy.
  std::int64_t sim_time_ns_ = 0;
  std::atomic<std::int64_t> published_time_ns_{0};
  PerJoint<std::atomic<double>> published_position_rad_{};
  PerJoint<std::atomic<double>> published_velocity_rad_s_{};
  PerJoint<std::atomic<double>> published_current_a_{};
  PerJoint<std::atomic<double>> published_output_{};
  std::atomic<std::uint64_t> writes_{0};
};

}  // namespace skillsynth::hal::mock
