#pragma once
// One MuJoCo model and its simulation state: the generated Gifu Hand with two
// balls (host/physics writes the MJCF). Owns mjModel and mjData, finds the
// named parts the bench needs (the actuated joints, the balls, the palm
// frame), applies the perturbations of a randomisation suite to the loaded
// model, and reports what the tests and the swap detector look at: the
// balls' centres in the palm frame and the deepest contact penetration.
//
// Names the model must have: one hinge joint per actuated joint (named as the
// robot description's actuators), free bodies `ball_a` and `ball_b` with one
// sphere geom each, a static body `hand` and a site `palm_centre` whose axes
// are the palm frame (x across the fingers, index side positive; y towards
// the fingertips; z out of the palm).
//
// Non-RT set-up (construction, perturb, reset) may allocate and throw; step()
// and the accessors do neither (MuJoCo works in its preallocated mjData).

#include <array>
#include <cstdint>
#include <memory>
#include <string>

struct mjModel_;
struct mjData_;

namespace skillsynth::hal::mujoco {

using Vec3 = std::array<double, 3>;

/// Changes to the nominal scene, applied once after loading (non-RT).
struct ScenePerturbation {
  double ball_radius_scale = 1.0;
  double ball_mass_scale = 1.0;
  double ball_friction_scale = 1.0;
  double extra_tilt_rad = 0.0;  ///< hand turned further about its own y axis (fingertips down)
};

class MujocoScene {
 public:
  /// Loads MJCF text (through MuJoCo's virtual file system); `name` is used in
  /// messages. Throws std::runtime_error with MuJoCo's message, or naming the
  /// part the model lacks.
  static MujocoScene fromXml(const std::string& xml, const std::string& name);
  /// Loads an MJCF file. Throws as fromXml.
  static MujocoScene fromFile(const std::string& path);

  MujocoScene(MujocoScene&&) noexcept;
  MujocoScene& operator=(MujocoScene&&) noexcept;
  MujocoScene(const MujocoScene&) = delete;
  MujocoScene& operator=(const MujocoScene&) = delete;
  ~MujocoScene();

  /// Scales the balls and turns the hand. Non-RT; call before reset().
  void perturb(const ScenePerturbation& p);

  /// Back to the initial state (qpos0), balls placed with their lowest point
  /// `ball_start_palm_m[k][2]` above the palm at (x, y) in the palm frame.
  void reset(const std::array<Vec3, 2>& ball_start_palm_m);

  /// Moves ball 0 or 1 so its centre is `centre_palm_m` (palm frame), at
  /// rest and unturned, and recomputes the state (contacts included).
  /// Non-RT set-up.
  void placeBall(int ball, const Vec3& centre_palm_m);

  /// The smallest distance, m, between ball 0 or 1 and any geom it can touch
  /// (the hand's and the other ball), negative when they overlap; `probe_m`
  /// when nothing is nearer than `probe_m`. Non-RT: runs MuJoCo's collision
  /// with the ball's contact margin widened to `probe_m`, then restores it.
  [[nodiscard]] double ballClearanceM(int ball, double probe_m);

  /// Viscous damping on both balls' free joints that slows every velocity
  /// component with the time constant `time_constant_s` (translation m / tau,
  /// rotation I / tau): a hand setting the balls down gently. 0 restores the
  /// model's own damping. RT-safe (no allocation). The Euler integrator takes
  /// joint damping implicitly, so a short time constant stays stable.
  void holdBalls(double time_constant_s) noexcept;

  /// Speed of ball 0 or 1's centre, m/s.
  [[nodiscard]] double ballSpeedMps(int ball) const noexcept;

  /// One MuJoCo step. RT-safe (no allocation); returns false when MuJoCo
  /// flagged the state as diverged (bad accelerations) since construction.
  bool step() noexcept;

  /// Index of a hinge joint's position and velocity; throws std::out_of_range.
  [[nodiscard]] int qposAddress(const std::string& joint) const;
  [[nodiscard]] int dofAddress(const std::string& joint) const;

  [[nodiscard]] double timestepS() const noexcept;
  [[nodiscard]] double timeS() const noexcept;
  /// Centre of ball 0 (`ball_a`) or 1 (`ball_b`) in the palm frame, m.
  [[nodiscard]] Vec3 ballInPalm(int ball) const noexcept;
  /// Radius of ball 0 or 1 as loaded and perturbed, m.
  [[nodiscard]] double ballRadiusM(int ball) const noexcept;
  /// Deepest penetration among the current contacts, m (0 without contact).
  [[nodiscard]] double maxPenetrationM() const noexcept;
  /// Number of contacts now.
  [[nodiscard]] int contactCount() const noexcept;

  [[nodiscard]] mjModel_* model() noexcept { return model_; }
  [[nodiscard]] mjData_* data() noexcept { return data_; }
  [[nodiscard]] const mjModel_* model() const noexcept { return model_; }
  [[nodiscard]] const mjData_* data() const noexcept { return data_; }

 private:
  MujocoScene(mjModel_* model, const std::string& name);
  void release() noexcept;

  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::string name_;
  std::array<int, 2> ball_body_{-1, -1};
  std::array<int, 2> ball_geom_{-1, -1};
  std::array<int, 2> ball_qpos_{-1, -1};
  std::array<int, 2> ball_dof_{-1, -1};
  std::array<std::array<double, 6>, 2> ball_damping_{};  // the model's own, per free dof
  int hand_body_ = -1;
  int palm_site_ = -1;
  int bad_qacc_at_start_ = 0;
};

}  // namespace skillsynth::hal::mujoco
