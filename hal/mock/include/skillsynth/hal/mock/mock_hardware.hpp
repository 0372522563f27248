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
  /// Arms the plant with zero outputs. Non-RT.
  void start() override;
  /// Zeroes the outputs; later reads/writes return kNotStarted. Non-RT, after
  /// the loop has stopped calling read/write (as with real devices).
  void stop() noexcept override;

  /// Encoder counts and current codes at the current simulated time. RT.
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
  void clearFaults() noexcept { faults_.clearFaults(); }
  [[nodiscard]] const FaultInjector& faults() const noexcept { return faults_; }

  // ---- Ground truth for tests: any thread. Values are those after the last
  // writeFromRt (or the initial state); each is atomic on its own.
  [[nodiscard]] std::int64_t simTimeNs() const noexcept;
  [[nodiscard]] double truePositionRad(std::size_t actuator) const noexcept;
  [[nodiscard]] double trueVelocityRadS(std::size_t actuator) const noexcept;
  /// Winding current, A, without noise or quantisation.
  [[nodiscard]] double trueCurrentA(std::size_t actuator) const noexcept;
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
  void publishTruth() noexcept;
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
  PerJoint<std::uint32_t> last_counts_{};  // what the counter showed last (stuck encoder)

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
};

}  // namespace skillsynth::hal::mock
