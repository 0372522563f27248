#pragma once
// Precision and recall of detected change points against reference ones
// within a tolerance: each reference point is matched to at most one
// detected point and vice versa, as many pairs as possible. Non-RT host code.

#include <vector>

namespace skillsynth::host::learn {

struct ChangePointScore {
  int detected = 0;
  int reference = 0;
  int matched = 0;
  [[nodiscard]] double precision() const { return detected > 0 ? 1.0 * matched / detected : 0.0; }
  [[nodiscard]] double recall() const { return reference > 0 ? 1.0 * matched / reference : 0.0; }
  ChangePointScore& operator+=(const ChangePointScore& other);
};

/// `detected` and `reference` in the same units (sample indices); a pair
/// matches when |d - r| <= tolerance.
[[nodiscard]] ChangePointScore scoreChangePoints(const std::vector<int>& detected,
                                                 const std::vector<int>& reference, int tolerance);

}  // namespace skillsynth::host::learn
