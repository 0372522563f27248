#pragma once
// A low-dimensional family of keyframe tapes (keyframe_tape.hpp) for the
// swap search: the four fingers cycle around a cup posture, the index and
// middle fingers as one group, the ring and little fingers as the other,
// `theta` of a period behind, the middle and ring fingers a further
// `inner_phase` behind their group (so the wave runs across the hand):
//
//   phase_f(k)   = 2 pi (k / K - group_f theta - inner_f inner_phase)
//   proximal_f,k = prox0 + prox_amp cos(phase_f(k))
//   middle_f,k   = mid0 + mid_amp cos(phase_f(k))
//   abduction_f,k = abd0 + abd_amp cos(phase_f(k) + 2 pi abd_phase)
//   every kick amplitude `kick`, the kicks spread over the period.
//
// Ten parameters instead of 59: a CMA-ES with the suite's evaluations can
// afford this space on a shared CPU, and the tape it finds is a keyframe tape
// like any other (its 59 parameters in its comment). The default point is
// the start the swap search was run from (picked from 30 random draws of the
// family, each played on two perturbations: the one that swapped once per
// period without a drop). Non-RT host code.

#include <Eigen/Core>

namespace skillsynth::host::physics {

struct WaveLayout {
  static constexpr int kProx0 = 0;
  static constexpr int kMid0 = 1;
  static constexpr int kProxAmp = 2;
  static constexpr int kMidAmp = 3;
  static constexpr int kAbdAmp = 4;
  static constexpr int kAbd0 = 5;
  static constexpr int kTheta = 6;
  static constexpr int kInnerPhase = 7;
  static constexpr int kAbdPhase = 8;
  static constexpr int kKick = 9;
  static constexpr int kDimension = 10;
};

/// The default start of the family (see above), rad and periods.
[[nodiscard]] Eigen::VectorXd waveStart();
/// Box of the family's parameters.
void waveBounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper);
/// The keyframe parameters (KeyframeLayout) of a wave point. Throws
/// std::invalid_argument for a wrong dimension.
[[nodiscard]] Eigen::VectorXd waveKeyframes(const Eigen::VectorXd& wave);

}  // namespace skillsynth::host::physics
