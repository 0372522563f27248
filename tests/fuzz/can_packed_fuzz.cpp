// libFuzzer target: packed four-joint frames (packed_frames.hpp).
#include "can_fuzz_frame.hpp"
#include "fuzz_check.hpp"
#include "skillsynth/can/cia301.hpp"
#include "skillsynth/can/packed_frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skillsynth::can;
  const CanFrame f = fuzz::frameFrom(data, size);
  if (const auto k = packedFrameIndex(f, 0x310, 4)) {
    SKILLSYNTH_FUZZ_CHECK(f.len == kPackedFrameLength && *k < 4 && f.id == 0x310 + *k);
    const auto v = decodePacked(f, f.id);
    SKILLSYNTH_FUZZ_CHECK(v.has_value());
    for (std::size_t j = 0; j < kJointsPerPackedFrame; ++j) {
      SKILLSYNTH_FUZZ_CHECK(static_cast<std::uint16_t>((*v)[j]) == cia301::getU16(&f.data[2 * j]));
    }
  } else {
    SKILLSYNTH_FUZZ_CHECK(!decodePacked(f, f.id).has_value() || f.id < 0x310 || f.id >= 0x314);
  }
  return 0;
}
