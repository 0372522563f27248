#pragma once
// The physics bench's backend: the robot description's actuators driven in a
// MuJoCo scene (mujoco_scene.hpp), seen through the same raw units as the
// real hand's boards. Each actuator is the bench plant's DC motor
// (hal/mock/actuator_plant.hpp, same parameters from the same config):
//
//   V = amplifier_gain * clamp(output, DAC range)     motor volts
//   i = (V - ke N qd) / R                             winding current, A
//   tau = N kt i                                      joint torque, N m
//
// so the torque saturates at the stall torque of the DAC's full scale and
// back-EMF limits the speed, exactly as on the mock. The joint's viscous and
// Coulomb friction, its armature (reflected rotor inertia) and the coupling
// of each distal joint to its middle joint are in the MJCF model.
// The encoders are quantised by the description's encoder (counts, wrap),
// the currents measured through its A/D (with its noise), as the decoders
// expect them.
//
// Time is simulated like the mock's: writeFromRt() latches the outputs and
// advances the scene one robot period (period / timestep MuJoCo steps, the
// motor torque recomputed at every step); readFromRt() samples it. Free
// running, the loop runs as fast as MuJoCo; on the 2 ms clock, in real time.

#include <atomic>
#include <cstdint>

#include "skillsynth/hal/hardware_interface.hpp"
#include "skillsynth/hal/joint_types.hpp"
#include "skillsynth/hal/mock/actuator_plant.hpp"
#include "skillsynth/hal/mock/gaussian_noise.hpp"
#include "skillsynth/hal/mujoco/mujoco_scene.hpp"
#include "skillsynth/hal/robot_config.hpp"

namespace skillsynth::hal::mujoco {

struct MujocoOptions {
  /// Seed of the A/D noise.
  std::uint64_t seed = 1;
  /// Initial angle per actuator, rad (coupled joints follow their ratio).
  JointVector initial_position_rad{};
  /// Initial ball positions in the palm frame (see MujocoScene::reset).
  std::array<Vec3, 2> ball_start_palm_m{Vec3{0.016, 0.0, 0.0005}, Vec3{-0.016, 0.0, 0.0005}};
};

class MujocoHardware final : public HardwareInterface {
 public:
  /// Resets `scene` (which must outlive the backend) to the initial state.
  /// Non-RT. Throws std::invalid_argument when the period is not a whole
  /// number of MuJoCo steps, or an actuator or coupled joint has no hinge
  /// joint of its name in the model.
  MujocoHardware(const RobotConfig& config, MujocoScene& scene, const MujocoOptions& options);

  [[nodiscard]] std::size_t actuatorCount() const noexcept override { return count_; }
  /// True: the counts are the simulated joint angle through the encoder's
  /// offset from the first read on (an absolute encoder), so no homing.
  [[nodiscard]] bool referencedAtStart(std::size_t actuator) const noexcept override {
    return actuator < count_;
  }
  void start() override;
  void stop() noexcept override;
  /// Encoder counts and current codes now. RT.
  [[nodiscard]] HalStatus readFromRt(SensorFrame& frame) noexcept override;
  /// Latches the outputs and integrates one period. A wrong actuator count
  /// runs the period at zero outputs and returns kDeviceError; so does a
  /// scene MuJoCo found diverged. RT.
  [[nodiscard]] HalStatus writeFromRt(const OutputFrame& frame) noexcept override;

  // ---- Ground truth, on the thread that runs the loop (or after it ended).
  [[nodiscard]] std::int64_t simTimeNs() const noexcept { return sim_time_ns_; }
  [[nodiscard]] double truePositionRad(std::size_t actuator) const noexcept;
  [[nodiscard]] double trueCurrentA(std::size_t actuator) const noexcept;
  [[nodiscard]] double appliedOutput(std::size_t actuator) const noexcept;
  /// True once MuJoCo flagged the state as diverged.
  [[nodiscard]] bool diverged() const noexcept { return diverged_; }
  [[nodiscard]] const MujocoScene& scene() const noexcept { return scene_; }
  [[nodiscard]] unsigned stepsPerPeriod() const noexcept { return steps_per_period_; }

 private:
  void latch(const OutputFrame* frame) noexcept;

  MujocoScene& scene_;
  std::size_t count_ = 0;
  std::int64_t period_ns_ = 0;
  unsigned steps_per_period_ = 1;
  PerJoint<int> qpos_{};
  PerJoint<int> dof_{};
  PerJoint<EncoderConfig> encoders_{};
  PerJoint<AdcConfig> adcs_{};
  PerJoint<double> adc_noise_a_{};
  PerJoint<double> output_min_{};
  PerJoint<double> output_max_{};
  PerJoint<double> volts_per_output_{};
  PerJoint<double> torque_per_amp_{};  // N kt
  PerJoint<double> amps_per_volt_{};   // 1 / R
  PerJoint<double> amps_per_rad_s_{};  // ke N / R
  JointVector output_{};
  JointVector current_a_{};
  mock::GaussianNoise noise_;
  std::atomic<bool> started_{false};
  bool diverged_ = false;
  std::int64_t sim_time_ns_ = 0;
};

}  // namespace skillsynth::hal::mujoco
