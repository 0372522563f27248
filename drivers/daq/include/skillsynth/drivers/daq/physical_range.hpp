#pragma once
// Raw code <-> physical value of one comedi channel, from the range table and
// maxdata fetched at start-up. The arithmetic is comedilib's own
// (lib/range.c, comedi_to_phys/comedi_from_phys, in the same operation order
// so results agree to the bit; tests/unit/daq checks it against libcomedi),
// without its global out-of-range switch: saturation is asked for explicitly.
// RT-safe: noexcept, no allocation.

#include <cstdint>

namespace skillsynth::drivers::daq {

/// comedi UNIT_volt, UNIT_mA, UNIT_none (comedi.h).
enum class RangeUnit : std::uint8_t { kVolt = 0, kMilliAmpere = 1, kNone = 2 };

/// One channel's range: code 0 reads `min`, code `maxdata` reads `max`.
struct PhysicalRange {
  double min = 0.0;
  double max = 0.0;
  RangeUnit unit = RangeUnit::kVolt;
  std::uint32_t maxdata = 0;
};

/// comedi_to_phys with COMEDI_OOR_NUMBER: the value a code stands for.
/// Returns NaN for a range with maxdata 0 (as comedilib does).
[[nodiscard]] double toPhysical(const PhysicalRange& range, std::uint32_t code) noexcept;

/// comedi_from_phys: the nearest code, clamped to 0 .. maxdata. A NaN value
/// (which comedilib does not define) gives the code nearest to 0.0, so a
/// broken command can never drive an output to either rail.
[[nodiscard]] std::uint32_t fromPhysical(const PhysicalRange& range, double value) noexcept;

/// True for the codes comedilib turns into NaN under COMEDI_OOR_NAN: 0 and
/// maxdata, where the converter is at the end of its range.
[[nodiscard]] bool isSaturated(const PhysicalRange& range, std::uint32_t code) noexcept;

}  // namespace skillsynth::drivers::daq
