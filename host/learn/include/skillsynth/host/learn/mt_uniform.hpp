#pragma once
// Uniform numbers in [0, 1) as numpy's legacy RandomState(seed).rand() draws
// them: MT19937 seeded by init_genrand(seed), 53 bits from two 32-bit words
// ((a >> 5) * 2^26 + (b >> 6)) / 2^53 (genrand_res53 of Matsumoto and
// Nishimura's mt19937ar.c). With it, vMCI's resampling draws the same numbers
// as the Python reference under the same seed, so the two can be compared
// run for run. Non-RT host code.

#include <cstdint>
#include <random>

namespace skillsynth::host::learn {

class MtUniform {
 public:
  explicit MtUniform(std::uint32_t seed) : engine_(seed) {}

  /// The next number in [0, 1).
  double next() {
    const auto a = static_cast<std::uint32_t>(engine_() >> 5U);
    const auto b = static_cast<std::uint32_t>(engine_() >> 6U);
    return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) / 9007199254740992.0;
  }

  /// An integer in [0, n) for n > 0 (a multiply-shift of next(): fine for
  /// shuffling a data set, not for cryptography).
  std::size_t below(std::size_t n) {
    const auto k = static_cast<std::size_t>(next() * static_cast<double>(n));
    return k < n ? k : n - 1;
  }

 private:
  std::mt19937 engine_;  // std::mt19937's seeding is init_genrand ([rand.eng.mers])
};

}  // namespace skillsynth::host::learn
