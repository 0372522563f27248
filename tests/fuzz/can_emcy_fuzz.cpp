// libFuzzer target: EMCY decoding (cia301.hpp).
#include "can_fuzz_frame.hpp"
#include "fuzz_check.hpp"
#include "skillsynth/can/cia301.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skillsynth::can;
  const CanFrame f = fuzz::frameFrom(data, size);
  if (const auto e = cia301::decodeEmergency(f)) {
    SKILLSYNTH_FUZZ_CHECK(f.len == 8 && f.id > 0x080 && f.id <= 0x0FF && e->node == f.id - 0x080);
    const CanFrame again = cia301::makeEmergency(*e);
    SKILLSYNTH_FUZZ_CHECK(std::memcmp(again.data.data(), f.data.data(), 8) == 0);
  }
  return 0;
}
