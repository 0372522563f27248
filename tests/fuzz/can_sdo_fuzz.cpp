// libFuzzer target: SDO responses (client side) and requests (the emulator's
// server side) (cia301.hpp).
#include "can_fuzz_frame.hpp"
#include "fuzz_check.hpp"
#include "skillsynth/can/cia301.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skillsynth::can;
  const CanFrame f = fuzz::frameFrom(data, size);
  if (const auto m = cia301::decodeSdoResponse(f)) {
    SKILLSYNTH_FUZZ_CHECK(f.len == 8 && f.id > 0x580 && f.id <= 0x5FF);
    SKILLSYNTH_FUZZ_CHECK(m->size <= 4);
    SKILLSYNTH_FUZZ_CHECK(m->size == 4 || m->kind != cia301::SdoKind::kUpload ||
                          m->value < (1U << (8U * m->size)));
  }
  if (const auto m = cia301::decodeSdoRequest(f)) {
    SKILLSYNTH_FUZZ_CHECK(f.len == 8 && f.id > 0x600 && f.id <= 0x67F);
    SKILLSYNTH_FUZZ_CHECK(m->size <= 4);
  }
  return 0;
}
