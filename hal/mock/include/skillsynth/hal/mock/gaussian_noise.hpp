#pragma once
// Seeded, allocation-free Gaussian noise for the bench plant's A/D channels.
// Own generator (xoshiro256**, seeded by splitmix64) and Box-Muller transform
// rather than <random>: std::normal_distribution's output is implementation
// defined, and the mock must give the same codes for the same seed on every
// standard library.

#include <array>
#include <cstdint>

namespace skillsynth::hal::mock {

/// Standard normal samples from a fixed seed. Fixed size, no allocation; one
/// instance per thread (not thread-safe).
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) noexcept;

  /// Next sample of N(0, 1). Constant time (no rejection loop).
  [[nodiscard]] double nextStandard() noexcept;

  /// Next sample of N(0, sigma^2); exactly 0 (and no draw) when sigma <= 0, so a
  /// noiseless channel does not shift the stream of the others.
  [[nodiscard]] double next(double sigma) noexcept;

 private:
  [[nodiscard]] std::uint64_t nextBits() noexcept;
  /// Uniform in (0, 1]: never 0, so log() in Box-Muller is finite.
  [[nodiscard]] double nextUniformOpen() noexcept;

  std::array<std::uint64_t, 4> state_{};
  double spare_ = 0.0;  // Box-Muller yields two samples; the second waits here
  bool has_spare_ = false;
};

}  // namespace skillsynth::hal::mock
