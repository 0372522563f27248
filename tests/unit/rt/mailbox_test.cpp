// Single-threaded semantics of the two mailboxes.

#include <gtest/gtest.h>

#include <cstdint>

#include "skillsynth/rt/controller_channels.hpp"
#include "skillsynth/rt/spsc_ring.hpp"
#include "skillsynth/rt/triple_buffer.hpp"

namespace skillsynth::rt {
namespace {

TEST(TripleBufferTest, NothingToReadBeforeTheFirstWrite) {
  TripleBuffer<int> box;
  int out = -1;
  EXPECT_FALSE(box.read(out));
  EXPECT_EQ(out, -1);
}

TEST(TripleBufferTest, ReadsTheLatestOnceThenNothingNew) {
  TripleBuffer<int> box;
  box.write(1);
  box.write(2);
  box.write(3);
  int out = 0;
  EXPECT_TRUE(box.read(out));
  EXPECT_EQ(out, 3);
  out = -1;
  EXPECT_FALSE(box.read(out));
  EXPECT_EQ(out, -1);
  box.write(4);
  EXPECT_TRUE(box.read(out));
  EXPECT_EQ(out, 4);
}

TEST(TripleBufferTest, AlternatingWritesAndReadsNeverLoseTheLatest) {
  TripleBuffer<std::uint64_t> box;
  std::uint64_t out = 0;
  for (std::uint64_t v = 1; v < 100; ++v) {
    box.write(v);
    if (v % 3 == 0) {
      box.write(v * 1000);
      ASSERT_TRUE(box.read(out));
      ASSERT_EQ(out, v * 1000);
    } else {
      ASSERT_TRUE(box.read(out));
      ASSERT_EQ(out, v);
    }
    ASSERT_FALSE(box.read(out));
  }
}

TEST(TripleBufferTest, WriteSaysWhenItSupersededAnUnreadValue) {
  TripleBuffer<int> box;
  EXPECT_FALSE(box.write(1));  // nothing published before
  EXPECT_TRUE(box.write(2));   // 1 was never read
  EXPECT_TRUE(box.write(3));   // nor 2
  int out = 0;
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out, 3);
  EXPECT_FALSE(box.write(4));  // 3 was read
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out, 4);
  EXPECT_FALSE(box.write(5));
}

TEST(TripleBufferTest, CarriesAWholeSetpoint) {
  TripleBuffer<Setpoint> box;
  Setpoint sp;
  sp.sequence = 42;
  sp.joint_count = 16;
  sp.position_rad[15] = 0.75;
  box.write(sp);
  Setpoint out;
  ASSERT_TRUE(box.read(out));
  EXPECT_EQ(out.sequence, 42U);
  EXPECT_EQ(out.position_rad[15], 0.75);
}

TEST(SpscRingTest, EmptyThenFullThenEmpty) {
  SpscRing<int, 4> ring;
  int out = 0;
  EXPECT_FALSE(ring.tryPop(out));
  for (int v = 0; v < 4; ++v) {
    EXPECT_TRUE(ring.tryPush(v));
  }
  EXPECT_FALSE(ring.tryPush(99));  // full: refused, nothing overwritten
  for (int v = 0; v < 4; ++v) {
    ASSERT_TRUE(ring.tryPop(out));
    EXPECT_EQ(out, v);
  }
  EXPECT_FALSE(ring.tryPop(out));
  EXPECT_EQ(ring.capacity(), 4U);
}

TEST(SpscRingTest, WrapsAroundManyTimesInOrder) {
  SpscRing<std::uint32_t, 8> ring;
  std::uint32_t next_in = 0;
  std::uint32_t next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int pushes = 1 + round % 8;
    for (int k = 0; k < pushes; ++k) {
      if (ring.tryPush(next_in)) {
        ++next_in;
      }
    }
    std::uint32_t out = 0;
    const int pops = 1 + (round * 7) % 8;
    for (int k = 0; k < pops && ring.tryPop(out); ++k) {
      ASSERT_EQ(out, next_out);
      ++next_out;
    }
  }
  EXPECT_GT(next_out, 3000U);
}

TEST(ControllerChannelsTest, HasTheAgreedCapacities) {
  EXPECT_EQ(decltype(ControllerChannels::commands)::capacity(), 16U);
  EXPECT_EQ(decltype(ControllerChannels::states)::capacity(), 1024U);
}

}  // namespace
}  // namespace skillsynth::rt
