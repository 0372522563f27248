// Calibration point-pair CSV reader (host/calib): any text is either point
// pairs with one file line per pair and finite coordinates, or an InputError.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/input_error.hpp"

using skillsynth::host::InputError;
using skillsynth::host::calib::PointPairs;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  // The first byte picks the mode (`calibrate --apply` reads h only).
  const bool with_g = (data[0] & 1U) == 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::istringstream in(text);
  PointPairs pairs;
  try {
    pairs = skillsynth::host::calib::parsePointPairs(in, "fuzz.csv", with_g);
  } catch (const InputError&) {
    return 0;
  }
  const auto n = pairs.h_mm.rows();
  SKILLSYNTH_FUZZ_CHECK(n > 0);
  SKILLSYNTH_FUZZ_CHECK(pairs.lines.size() == static_cast<std::size_t>(n));
  SKILLSYNTH_FUZZ_CHECK(pairs.g_mm.rows() == (with_g ? n : 0));
  SKILLSYNTH_FUZZ_CHECK(pairs.h_mm.allFinite() && pairs.g_mm.allFinite());
  for (std::size_t i = 1; i < pairs.lines.size(); ++i) {
    SKILLSYNTH_FUZZ_CHECK(pairs.lines[i] > pairs.lines[i - 1]);
  }
  return 0;
}
