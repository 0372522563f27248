#include "skillsynth/host/learn/change_point_score.hpp"

#include <algorithm>

namespace skillsynth::host::learn {

ChangePointScore& ChangePointScore::operator+=(const ChangePointScore& other) {
  detected += other.detected;
  reference += other.reference;
  matched += other.matched;
  return *this;
}

ChangePointScore scoreChangePoints(const std::vector<int>& detected,
                                   const std::vector<int>& reference, int tolerance) {
  std::vector<int> d = detected;
  std::vector<int> r = reference;
  std::sort(d.begin(), d.end());
  std::sort(r.begin(), r.end());
  // Sweeping both in order and giving each detected point the earliest
  // reference point still free within the tolerance is a maximum one-to-one
  // matching: the windows [x - tol, x + tol] all have the same width.
  ChangePointScore s;
  s.detected = static_cast<int>(d.size());
  s.reference = static_cast<int>(r.size());
  std::size_t j = 0;
  for (const int x : d) {
    while (j < r.size() && r[j] < x - tolerance) {
      ++j;
    }
    if (j < r.size() && r[j] <= x + tolerance) {
      ++s.matched;
      ++j;
    }
  }
  return s;
}

}  // namespace skillsynth::host::learn
