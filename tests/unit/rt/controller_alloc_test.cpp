// The Controller allocates only in its constructor: every operator new in
// this program is counted while the counter is armed, around the RT calls.
// (The whole-loop test with malloc interposition and page faults belongs to
// the cyclic executive; this one pins the control core alone.)

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>

#include "controller_bench.hpp"

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};

void* countedAlloc(std::size_t size) {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

void* operator new(std::size_t size) {
  return countedAlloc(size);
}
void* operator new[](std::size_t size) {
  return countedAlloc(size);
}
void operator delete(void* p) noexcept {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  std::free(p);
}
void operator delete[](void* p) noexcept {
  operator delete(p);
}
void operator delete(void* p, std::size_t /*size*/) noexcept {
  operator delete(p);
}
void operator delete[](void* p, std::size_t /*size*/) noexcept {
  operator delete(p);
}

namespace skillsynth::rt {
namespace {

using testing::ControllerBench;
using testing::kMs;

TEST(ControllerAllocationTest, NoAllocationInAnyStateOrTransition) {
  for (const InterpolationMode mode : {InterpolationMode::kHold, InterpolationMode::kLinear}) {
    ControllerBench bench(testing::benchRobot(), mode);
    g_allocations = 0;
    g_armed = true;
    std::array<int, 6> visited{};  // cycles per SafetyState
    std::int64_t stamp = 0;
    double q = 0.0;
    for (int k = 0; k < 20'000; ++k) {
      const int phase = k % 2000;
      if (phase == 10) {
        bench.command(CommandKind::kEnable);
      }
      if (phase < 1200 && phase % 17 == 0) {
        stamp += 34 * kMs;
        bench.offer(0.2 * ((k / 17) % 3), -0.1, stamp);  // 30 Hz stream with steps
      }
      if (phase == 1500) {
        bench.command(CommandKind::kEnable);  // from the watchdog's HOLD
      }
      if (phase == 1650) {
        bench.command(CommandKind::kReset);  // after the HAL error below
      }
      if (phase == 1700) {
        bench.setAdcCode(0, 0);  // a fault
      }
      if (phase == 1750) {
        bench.setAdcCode(0, 32768);
        bench.command(CommandKind::kReset);
      }
      if (phase == 1800) {
        bench.command(CommandKind::kEstop);
      }
      if (phase == 1900) {
        bench.command(CommandKind::kReset);
      }
      q = 0.0002 * (k % 100 < 50 ? k % 50 : 50 - k % 50);  // a slow triangle
      bench.setPosition(1, q);
      bench.cycle(phase == 1600 ? hal::HalStatus::kTimeout : hal::HalStatus::kOk, k % 101 == 0);
      ++visited[static_cast<std::size_t>(bench.state())];
    }
    g_armed = false;
    EXPECT_EQ(g_allocations.load(), 0) << "mode " << static_cast<int>(mode);
    EXPECT_EQ(bench.status().cycles, 20'000U);
    for (std::size_t st = 1; st < visited.size(); ++st) {  // every state but INIT was run
      EXPECT_GT(visited[st], 0) << toString(static_cast<SafetyState>(st));
    }
  }
}

TEST(ControllerAllocationTest, TheCounterCounts) {
  g_allocations = 0;
  g_armed = true;
  // Through a volatile pointer: a new/delete pair whose pointer goes nowhere
  // may be elided (C++14), and the TSan build's -O1 did elide it.
  int* volatile p = new int(3);
  delete p;
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 2);
}

}  // namespace
}  // namespace skillsynth::rt
