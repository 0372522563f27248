#include "skillsynth/host/physics/wave_gait.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "skillsynth/host/physics/keyframe_tape.hpp"

namespace skillsynth::host::physics {

Eigen::VectorXd waveStart() {
  Eigen::VectorXd w(WaveLayout::kDimension);
  w[WaveLayout::kProx0] = 0.705;
  w[WaveLayout::kMid0] = 0.886;
  w[WaveLayout::kProxAmp] = 0.566;
  w[WaveLayout::kMidAmp] = 0.138;
  w[WaveLayout::kAbdAmp] = 0.265;
  w[WaveLayout::kAbd0] = 0.056;
  w[WaveLayout::kTheta] = 0.484;
  w[WaveLayout::kInnerPhase] = 0.194;
  w[WaveLayout::kAbdPhase] = 0.235;
  w[WaveLayout::kKick] = 0.068;
  return w;
}

void waveBounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  lower.resize(WaveLayout::kDimension);
  upper.resize(WaveLayout::kDimension);
  lower << 0.3, 0.3, 0.0, 0.0, 0.0, -0.15, 0.0, -0.25, 0.0, -kMaxKickRad;
  upper << 1.0, 1.1, 0.6, 0.4, 0.3, 0.15, 1.0, 0.25, 1.0, kMaxKickRad;
}

Eigen::VectorXd waveKeyframes(const Eigen::VectorXd& w) {
  if (w.size() != WaveLayout::kDimension) {
    throw std::invalid_argument("waveKeyframes: expected " +
                                std::to_string(WaveLayout::kDimension) + " parameters, got " +
                                std::to_string(w.size()));
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(KeyframeLayout::dimension());
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  for (int k = 0; k < kKeyframes; ++k) {
    for (int f = 0; f < 4; ++f) {
      const double group = f < 2 ? 0.0 : w[WaveLayout::kTheta];
      const double inner = (f == 1 || f == 2) ? w[WaveLayout::kInnerPhase] : 0.0;
      const double phase = kTwoPi * (static_cast<double>(k) / kKeyframes - group - inner);
      x[KeyframeLayout::angle(k, 3 * f)] =
          w[WaveLayout::kAbd0] +
          w[WaveLayout::kAbdAmp] * std::cos(phase + kTwoPi * w[WaveLayout::kAbdPhase]);
      x[KeyframeLayout::angle(k, 3 * f + 1)] =
          w[WaveLayout::kProx0] + w[WaveLayout::kProxAmp] * std::cos(phase);
      x[KeyframeLayout::angle(k, 3 * f + 2)] =
          w[WaveLayout::kMid0] + w[WaveLayout::kMidAmp] * std::cos(phase);
    }
  }
  for (int j = 0; j < kKicks; ++j) {
    x[KeyframeLayout::kickAmplitude(j)] = w[WaveLayout::kKick];
    x[KeyframeLayout::kickInstant(j)] = (j + 0.5) / kKicks;
  }
  return x;
}

}  // namespace skillsynth::host::physics
