// Recording CSV reader (host/common): any text is either a recording that the
// writer writes back and the reader reads back to the same numbers, or is
// refused with an InputError.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/recording.hpp"

using skillsynth::host::InputError;
using skillsynth::host::Recording;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Recording rec;
  try {
    rec = skillsynth::host::parseRecording(in, "fuzz.csv");
  } catch (const InputError&) {
    return 0;
  }
  SKILLSYNTH_FUZZ_CHECK(rec.sampleCount() > 0 && rec.jointCount() > 0);
  SKILLSYNTH_FUZZ_CHECK(static_cast<std::size_t>(rec.values.rows()) == rec.sampleCount());
  SKILLSYNTH_FUZZ_CHECK(static_cast<std::size_t>(rec.values.cols()) == rec.jointCount());
  SKILLSYNTH_FUZZ_CHECK(rec.sample_lines.size() == rec.sampleCount());
  SKILLSYNTH_FUZZ_CHECK(rec.values.allFinite());
  for (std::size_t i = 1; i < rec.t_s.size(); ++i) {
    SKILLSYNTH_FUZZ_CHECK(rec.t_s[i] > rec.t_s[i - 1]);
  }
  // What was accepted must survive the writer and read back exactly.
  std::istringstream again(skillsynth::host::formatRecording(rec));
  const Recording back = skillsynth::host::parseRecording(again, "fuzz-written.csv");
  SKILLSYNTH_FUZZ_CHECK(back.columns == rec.columns);
  SKILLSYNTH_FUZZ_CHECK(back.t_s == rec.t_s);
  SKILLSYNTH_FUZZ_CHECK(back.values == rec.values);
  SKILLSYNTH_FUZZ_CHECK(back.comments == rec.comments);
  return 0;
}
