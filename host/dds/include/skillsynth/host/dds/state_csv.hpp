#pragma once
// The JointState stream as `skillsynth monitor --csv` records it, in SI
// units: a comment line and a header naming each joint's four columns, then
// one row per sample, its time counted from the first sample's stamp. Kept
// apart from the file it goes to, so the text is checked without a
// controller. Non-RT.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::host::dds {

/// Joint `j`'s name in `names` (the status's), or `j<j>` beyond them (no
/// status seen yet, or a state with more joints than the status named).
[[nodiscard]] std::string jointLabelOf(const std::vector<std::string>& names, std::uint32_t j);

class StateCsv {
 public:
  /// The text that records `state`: before the first sample, the header
  /// (its joints counted from that sample and named from `names`); then the
  /// sample's row: t, cycle, safety state, and every joint's pos_rad,
  /// ref_rad, cmd_a, cur_a (17 significant digits, so they read back exact).
  [[nodiscard]] std::string textFor(const State& state, const std::vector<std::string>& names);

  /// Rows made so far (the header not counted).
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }

 private:
  bool header_done_ = false;
  std::int64_t first_stamp_ns_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace skillsynth::host::dds
