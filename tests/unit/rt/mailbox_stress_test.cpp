// Two threads hammer each mailbox. Run under ThreadSanitizer too (tsan preset):
// a data race in the lock-free code is reported there as a failure.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "skillsynth/rt/spsc_ring.hpp"
#include "skillsynth/rt/triple_buffer.hpp"

namespace skillsynth::rt {
namespace {

// Big enough that a torn copy (half old, half new) is likely to show if the
// buffer ever let reader and writer share a slot.
struct Payload {
  std::uint64_t sequence = 0;
  std::array<std::uint64_t, 30> words{};
  std::uint64_t checksum = 0;
};

std::uint64_t mix(std::uint64_t sequence, std::size_t i) {
  std::uint64_t x = sequence * 0x9E3779B97F4A7C15ULL + i;
  x ^= x >> 31;
  return x * 0xBF58476D1CE4E5B9ULL;
}

Payload makePayload(std::uint64_t sequence) {
  Payload p;
  p.sequence = sequence;
  std::uint64_t sum = sequence;
  for (std::size_t i = 0; i < p.words.size(); ++i) {
    p.words[i] = mix(sequence, i);
    sum = (sum ^ p.words[i]) * 0x100000001B3ULL;
  }
  p.checksum = sum;
  return p;
}

bool intact(const Payload& p) {
  std::uint64_t sum = p.sequence;
  for (std::size_t i = 0; i < p.words.size(); ++i) {
    if (p.words[i] != mix(p.sequence, i)) {
      return false;
    }
    sum = (sum ^ p.words[i]) * 0x100000001B3ULL;
  }
  return sum == p.checksum;
}

// Generous bound so a defect cannot hang the suite; never a timing assertion.
constexpr auto kBound = std::chrono::seconds(100);

TEST(MailboxStressTest, TripleBufferNeverTearsNorGoesBackwards) {
  constexpr std::uint64_t kWrites = 200'000;
  TripleBuffer<Payload> box;
  std::atomic<bool> writer_done{false};
  std::atomic<bool> reader_has_read{false};
  std::uint64_t superseded = 0;  // the writer's, read after join
  const auto deadline = std::chrono::steady_clock::now() + kBound;
  std::thread writer([&] {
    for (std::uint64_t seq = 1; seq <= kWrites; ++seq) {
      superseded += box.write(makePayload(seq)) ? 1 : 0;
      // Halfway, wait for the reader: on a loaded box the writer could
      // otherwise finish before the reader first runs, and one read proves
      // nothing about reading while writes go on.
      while (seq == kWrites / 2 && !reader_has_read.load(std::memory_order_acquire) &&
             std::chrono::steady_clock::now() < deadline) {
        std::this_thread::yield();
      }
    }
    writer_done.store(true, std::memory_order_release);
  });

  std::uint64_t last = 0;
  std::uint64_t reads = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  Payload got;
  const auto take = [&] {
    ++reads;
    reader_has_read.store(true, std::memory_order_release);
    torn += intact(got) ? 0 : 1;
    backwards += got.sequence <= last ? 1 : 0;  // each fresh read is newer
    last = got.sequence;
  };
  while (last < kWrites && std::chrono::steady_clock::now() < deadline) {
    if (box.read(got)) {
      take();
    } else if (writer_done.load(std::memory_order_acquire)) {
      if (box.read(got)) {  // the writer's last value, published before `done`
        take();
      }
      break;
    }
  }
  writer.join();
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(backwards, 0U);
  EXPECT_EQ(last, kWrites);  // the last value written always arrives
  EXPECT_GT(reads, 1U);      // at least one read before the halfway point and the last value
  // Every value was either read once or superseded, as write() reported.
  EXPECT_EQ(reads + superseded, kWrites);
}

TEST(MailboxStressTest, SpscRingDeliversEveryValueOnceInOrder) {
  constexpr std::uint64_t kValues = 500'000;
  SpscRing<Payload, 64> ring;
  std::uint64_t refused = 0;
  std::thread producer([&] {
    for (std::uint64_t seq = 1; seq <= kValues; ++seq) {
      const Payload p = makePayload(seq);
      while (!ring.tryPush(p)) {
        ++refused;  // full: the RT side would count and drop; here we retry
        std::this_thread::yield();
      }
    }
  });

  std::uint64_t expected = 1;
  std::uint64_t torn = 0;
  std::uint64_t out_of_order = 0;
  const auto deadline = std::chrono::steady_clock::now() + kBound;
  Payload got;
  while (expected <= kValues && std::chrono::steady_clock::now() < deadline) {
    if (!ring.tryPop(got)) {
      std::this_thread::yield();
      continue;
    }
    torn += intact(got) ? 0 : 1;
    out_of_order += got.sequence == expected ? 0 : 1;
    expected = got.sequence + 1;
  }
  producer.join();
  RecordProperty("ring_full_retries", static_cast<int>(refused));
  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(out_of_order, 0U);
  EXPECT_EQ(expected, kValues + 1);
  EXPECT_FALSE(ring.tryPop(got));  // nothing extra
}

}  // namespace
}  // namespace skillsynth::rt
