#pragma once
// The `physics:` section of a robot description (config/gifu_hand.yaml): what
// the MuJoCo bench adds to the hand the rest of the file describes (contacts,
// armature, the balls, the tilt). The HAL loader skips this key. Lengths m,
// masses kg, angles rad, times s. Non-RT; loading throws InputError
// ("file:line: field: what"), every unknown key included.

#include <array>
#include <string>
#include <vector>

namespace skillsynth::host::physics {

struct BallKind {
  std::string name;
  double radius_m = 0.0125;
  double mass_kg = 0.006;
  double friction = 0.3;  ///< sliding friction coefficient of the ball's surface
};

struct ArmatureConfig {
  double abduction_kg_m2 = 1e-3;
  double proximal_kg_m2 = 1e-3;
  double middle_kg_m2 = 7e-4;
  double distal_kg_m2 = 3e-4;
  double thumb_kg_m2 = 1e-3;
};

struct PhysicsConfig {
  std::string source_file;
  double timestep_s = 0.001;
  double hand_tilt_rad = 0.26;  ///< palm up, turned about the hand's y axis, fingertips down
  double finger_radius_m = 0.008;
  double palm_length_m = 0.095;  ///< from the wrist end (hand frame x = 0)
  double palm_width_m = 0.090;
  std::array<double, 2> palm_centre_m{0.055, -0.002};  ///< hand frame (x, y)
  ArmatureConfig armature;
  /// Proximal and middle angle of the four fingers in the rest posture a run
  /// starts from (abduction and thumb 0): the fingers curl away from the
  /// palm's centre, so balls placed there touch no finger.
  double rest_flexion_rad = 0.5;
  double solref_timeconst_s = 0.004;
  double hand_friction = 1.0;
  double ball_friction = 0.3;  ///< default of a ball kind without its own
  std::vector<BallKind> balls;
  std::string ball_pair;  ///< the kind both balls are, nominally
  /// Palm frame (x, y) and height of the ball's bottom above the palm, m.
  std::array<std::array<double, 3>, 2> ball_start_m{{{0.016, 0.0, 0.0005}, {-0.016, 0.0, 0.0005}}};

  /// The kind named `name`; throws std::out_of_range listing the kinds.
  [[nodiscard]] const BallKind& ballKind(const std::string& name) const;
};

/// Loads the `physics:` section of `path`. Throws InputError.
[[nodiscard]] PhysicsConfig loadPhysicsConfig(const std::string& path);

}  // namespace skillsynth::host::physics
