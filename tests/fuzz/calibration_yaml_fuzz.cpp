// Calibration YAML reader (host/calib): any text is either a finite 4x4 M or
// an InputError naming the file and line.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Eigen::Matrix4d m = skillsynth::host::calib::parseCalibrationYaml(text, "fuzz.yaml");
    SKILLSYNTH_FUZZ_CHECK(m.allFinite());
  } catch (const skillsynth::host::InputError& e) {
    SKILLSYNTH_FUZZ_CHECK(std::string(e.what()).rfind("fuzz.yaml", 0) == 0);
  }
  return 0;
}
