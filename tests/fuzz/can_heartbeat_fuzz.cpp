// libFuzzer target: heartbeat and NMT decoding (cia301.hpp).
#include "can_fuzz_frame.hpp"
#include "fuzz_check.hpp"
#include "skillsynth/can/cia301.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skillsynth::can;
  const CanFrame f = fuzz::frameFrom(data, size);
  if (const auto hb = cia301::decodeHeartbeat(f)) {
    SKILLSYNTH_FUZZ_CHECK(f.len == 1 && f.id > 0x700 && f.id <= 0x77F);
    SKILLSYNTH_FUZZ_CHECK(static_cast<std::uint8_t>(hb->state) == f.data[0]);
  }
  if (const auto nmt = cia301::decodeNmt(f)) {
    SKILLSYNTH_FUZZ_CHECK(f.len == 2 && f.id == 0 && nmt->node == f.data[1] && nmt->node <= 127);
  }
  if (cia301::isSync(f)) {
    SKILLSYNTH_FUZZ_CHECK(f.len <= 1 && f.id == 0x080);
  }
  return 0;
}
