#pragma once
// A comedi instruction list of fixed capacity with the sample words its
// instructions point at, built once at start-up and then run every cycle
// without allocation. Neither copyable nor movable: the list points into
// itself.

#include <comedi.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace skillsynth::drivers::daq {

/// Every instruction carries at most two sample words (INSN_BITS: mask, bits).
inline constexpr std::size_t kMaxWordsPerInsn = 2;

template <std::size_t Capacity>
class InsnList {
 public:
  InsnList() noexcept { list_.insns = insns_.data(); }
  InsnList(const InsnList&) = delete;
  InsnList& operator=(const InsnList&) = delete;

  /// Appends an instruction with `n` sample words (1 or 2) and returns its
  /// index. Non-RT. @throws std::length_error beyond Capacity.
  std::size_t add(unsigned insn, unsigned subdevice, unsigned chanspec, unsigned n) {
    if (list_.n_insns >= Capacity || n < 1 || n > kMaxWordsPerInsn) {
      throw std::length_error("DAQ instruction list full or bad sample count");
    }
    const std::size_t i = list_.n_insns;
    comedi_insn& in = insns_[i];
    in = comedi_insn{};
    in.insn = insn;
    in.n = n;
    in.data = &words_[i][0];
    in.subdev = subdevice;
    in.chanspec = chanspec;
    list_.n_insns += 1;
    return i;
  }

  /// Sample word `word` of instruction `i` (what a read filled in, what a
  /// write sends). RT.
  [[nodiscard]] lsampl_t& word(std::size_t i, std::size_t w = 0) noexcept { return words_[i][w]; }
  [[nodiscard]] lsampl_t word(std::size_t i, std::size_t w = 0) const noexcept {
    return words_[i][w];
  }

  [[nodiscard]] std::size_t size() const noexcept { return list_.n_insns; }
  [[nodiscard]] bool empty() const noexcept { return list_.n_insns == 0; }
  [[nodiscard]] const comedi_insn& insn(std::size_t i) const noexcept { return insns_[i]; }
  [[nodiscard]] comedi_insn& insn(std::size_t i) noexcept { return insns_[i]; }
  /// The list as comedi_do_insnlist takes it.
  [[nodiscard]] comedi_insnlist& list() noexcept { return list_; }

 private:
  std::array<comedi_insn, Capacity> insns_{};
  std::array<std::array<lsampl_t, kMaxWordsPerInsn>, Capacity> words_{};
  comedi_insnlist list_{};
};

}  // namespace skillsynth::drivers::daq
