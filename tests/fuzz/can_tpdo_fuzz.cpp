// libFuzzer target: TPDO1 decoding (pdo_codec.hpp).
#include "can_fuzz_frame.hpp"
#include "fuzz_check.hpp"
#include "skillsynth/can/pdo_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace skillsynth::can;
  const CanFrame f = fuzz::frameFrom(data, size);
  if (const auto pdo = decodeTxPdo1(f)) {
    SKILLSYNTH_FUZZ_CHECK(f.len == kTxPdo1Length && !f.isError() && !f.isFd() && !f.isRemote());
    SKILLSYNTH_FUZZ_CHECK(f.id > 0x180 && f.id <= 0x1FF);
    // Re-encoding gives the same bytes: nothing beyond len was read.
    const CanFrame again = encodeTxPdo1(static_cast<std::uint8_t>(f.id - 0x180), *pdo);
    SKILLSYNTH_FUZZ_CHECK(std::memcmp(again.data.data(), f.data.data(), kTxPdo1Length) == 0);
  }
  for (const DriveMode mode : {DriveMode::kCyclicSyncTorque, DriveMode::kCyclicSyncPosition}) {
    if (const auto rx = decodeRxPdo1(f, static_cast<std::uint8_t>(f.id & 0x7F), mode)) {
      SKILLSYNTH_FUZZ_CHECK(f.len == rxPdo1Length(mode));
    }
  }
  return 0;
}
