#include "ingress_gate.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>

namespace skillsynth::rt::comms {
namespace {

SetpointLimits twoJoints() {
  SetpointLimits l;
  l.joint_count = 2;
  for (std::size_t j = 0; j < 2; ++j) {
    l.position_min_rad[j] = -1.0;
    l.position_max_rad[j] = 1.0;
    l.velocity_max_rad_s[j] = 5.0;
    l.current_max_a[j] = 2.0;
  }
  return l;
}

Setpoint setpoint(std::uint64_t sequence) {
  Setpoint s;
  s.sequence = sequence;
  s.stamp_ns = 1'000;
  s.joint_count = 2;
  return s;
}

constexpr std::uint64_t kWriterA = 11;
constexpr std::uint64_t kWriterB = 22;

TEST(IngressGate, FirstStreamOwnsAndItsSequenceMustRise) {
  IngressGate gate("hand", twoJoints(), IngressRates{});
  EXPECT_TRUE(gate.takeSetpoint(setpoint(100), kWriterA));
  EXPECT_EQ(gate.owner(), kWriterA);
  EXPECT_FALSE(gate.takeSetpoint(setpoint(200), kWriterB));  // not the owner
  EXPECT_FALSE(gate.takeSetpoint(setpoint(100), kWriterA));  // stale
  EXPECT_TRUE(gate.takeSetpoint(setpoint(101), kWriterA));
  EXPECT_EQ(gate.setpoints().accepted.load(), 2U);
  EXPECT_EQ(gate.setpoints().not_owner.load(), 1U);
  EXPECT_EQ(gate.setpoints().sequence.load(), 1U);
  EXPECT_EQ(gate.ownerChanges(), 1U);
}

TEST(IngressGate, AnOpenedStreamGoesToTheNextWriterFromAnySequence) {
  IngressGate gate("hand", twoJoints(), IngressRates{});
  ASSERT_TRUE(gate.takeSetpoint(setpoint(5'000), kWriterA));
  gate.openStream();  // an accepted enable, seen by the comms thread
  EXPECT_EQ(gate.owner(), 0U);
  // A host whose sequences start lower (a reboot) takes over: the taking
  // thread forgot the last sequence at its next take.
  EXPECT_TRUE(gate.takeSetpoint(setpoint(3), kWriterB));
  EXPECT_EQ(gate.owner(), kWriterB);
  EXPECT_FALSE(gate.takeSetpoint(setpoint(5'001), kWriterA));
  EXPECT_TRUE(gate.takeSetpoint(setpoint(4), kWriterB));
  EXPECT_EQ(gate.ownerChanges(), 2U);
}

// The setpoints are taken on one thread (a listener on Cyclone's receive
// thread, or the setpoint thread) while the comms thread opens the stream on
// each enable. Handshake: after each open, the taking thread's next take
// starts from any sequence (run under the tsan preset too).
TEST(IngressGate, AnOpenFromTheCommsThreadReachesTheTakingThread) {
  IngressGate gate("hand", twoJoints(), IngressRates{});
  constexpr int kOpens = 500;
  std::atomic<int> opens{0};
  std::atomic<int> acks{0};
  std::thread comms([&] {
    for (int i = 1; i <= kOpens; ++i) {
      gate.openStream();
      opens.store(i, std::memory_order_release);
      while (acks.load(std::memory_order_acquire) != i) {
        std::this_thread::yield();
      }
    }
  });
  int refused = 0;
  for (int i = 1; i <= kOpens; ++i) {
    while (opens.load(std::memory_order_acquire) != i) {
      std::this_thread::yield();
    }
    const auto writer = static_cast<std::uint64_t>(i);
    refused += gate.takeSetpoint(setpoint(1), writer) ? 0 : 1;
    refused += gate.takeSetpoint(setpoint(2), writer) ? 0 : 1;
    refused += gate.takeSetpoint(setpoint(2), writer) ? 1 : 0;  // stale: must be refused
    acks.store(i, std::memory_order_release);
  }
  comms.join();
  EXPECT_EQ(refused, 0);
  EXPECT_EQ(gate.setpoints().accepted.load(), 2U * kOpens);
  EXPECT_EQ(gate.setpoints().sequence.load(), static_cast<std::uint64_t>(kOpens));
  EXPECT_EQ(gate.ownerChanges(), static_cast<std::uint32_t>(kOpens));
}

// Without a handshake: opens race the takes; every take is counted once,
// accepted or rejected, and no take is lost (the tsan preset checks the rest).
TEST(IngressGate, OpensRacingTakesCountEveryTakeOnce) {
  IngressGate gate("hand", twoJoints(), IngressRates{});
  std::atomic<bool> stop{false};
  std::thread comms([&] {
    while (!stop.load(std::memory_order_acquire)) {
      gate.openStream();
      std::this_thread::yield();
    }
  });
  constexpr std::uint64_t kTakes = 20'000;
  std::uint64_t accepted = 0;
  for (std::uint64_t k = 1; k <= kTakes; ++k) {
    accepted += gate.takeSetpoint(setpoint(k), kWriterA + (k % 2)) ? 1U : 0U;
  }
  stop.store(true, std::memory_order_release);
  comms.join();
  const SetpointCounters& c = gate.setpoints();
  EXPECT_EQ(c.accepted.load(), accepted);
  EXPECT_EQ(c.accepted.load() + c.rejected.load(), kTakes);
  EXPECT_GT(accepted, 0U);
}

skillsynth_proto_JointSetpoint wireSetpoint(std::uint64_t sequence) {
  skillsynth_proto_JointSetpoint w{};
  std::memcpy(w.robot_id, "hand", 5);
  w.sequence_number = sequence;
  w.stamp_ns = 1'000;
  w.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
  w.joint_count = 2;
  return w;
}

// While the comms thread moves the setpoint reader between partitions, two
// readers match the owner and the filter sees each sample twice in a row:
// the copy gets the first one's verdict (both readers store what passed, so
// the new reader is seen delivering) and is not counted again. Outside that
// window a repeated sample is counted and left to the taking thread (stale
// sequence), as before.
TEST(IngressGate, WithTwoReadersTheSecondCopyHasTheFirstsVerdictUncounted) {
  IngressGate gate("hand", twoJoints(), IngressRates{});
  ASSERT_TRUE(gate.admitSetpoint(wireSetpoint(1), kWriterA, 0));
  EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(1), kWriterA, 1));  // one reader: counted
  EXPECT_EQ(gate.setpoints().received.load(), 2U);
  gate.setDuplicateReaders(true);
  EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(2), kWriterA, 2));
  EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(2), kWriterA, 2));  // the copy
  EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(2), kWriterB, 2));  // another writer's
  EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(3), kWriterA, 3));
  EXPECT_EQ(gate.setpoints().received.load(), 5U);
  EXPECT_EQ(gate.setpoints().rejected.load(), 0U);
  // A refused sample's copy is refused too, and counted once.
  auto invalid = wireSetpoint(4);
  invalid.joint_count = 3;
  EXPECT_FALSE(gate.admitSetpoint(invalid, kWriterA, 4));
  EXPECT_FALSE(gate.admitSetpoint(invalid, kWriterA, 4));
  EXPECT_EQ(gate.setpoints().received.load(), 6U);
  EXPECT_EQ(gate.setpoints().rejected.load(), 1U);
  EXPECT_EQ(gate.setpoints().joint_count.load(), 1U);
  gate.setDuplicateReaders(false);
  EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(3), kWriterA, 5));
  EXPECT_EQ(gate.setpoints().received.load(), 7U);
}

// A copy does not spend the writer's rate: with a burst of 2, two samples and
// their copies pass, the third sample is the one limited, and its copy too.
TEST(IngressGate, ACopyIsNotRateLimitedTwiceNorSpendsTheRate) {
  IngressRates rates;
  rates.setpoint = RateLimit::of(1.0, 2);
  IngressGate gate("hand", twoJoints(), rates);
  gate.setDuplicateReaders(true);
  for (std::uint64_t seq = 1; seq <= 2; ++seq) {
    EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(seq), kWriterA, 0)) << seq;
    EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(seq), kWriterA, 0)) << "copy of " << seq;
  }
  EXPECT_FALSE(gate.admitSetpoint(wireSetpoint(3), kWriterA, 0));
  EXPECT_FALSE(gate.admitSetpoint(wireSetpoint(3), kWriterA, 0));
  EXPECT_EQ(gate.setpoints().received.load(), 3U);
  EXPECT_EQ(gate.setpoints().rate_limited.load(), 1U);
}

// Both readers store each sample; the taking thread sees both copies, in
// either order and interleaved with the next samples. The second copy is
// neither forwarded again nor a stale sequence; a rejected sample's copy is
// not counted twice. Without two readers a repeat is stale, as before.
TEST(IngressGate, TheSecondReadersCopyIsTakenOnceAndNeverStale) {
  IngressGate gate("hand", twoJoints(), IngressRates{});
  gate.setDuplicateReaders(true);
  EXPECT_TRUE(gate.takeSetpoint(setpoint(10), kWriterA));
  EXPECT_FALSE(gate.takeSetpoint(setpoint(10), kWriterA));  // the copy
  EXPECT_TRUE(gate.takeSetpoint(setpoint(11), kWriterA));
  EXPECT_TRUE(gate.takeSetpoint(setpoint(12), kWriterA));
  EXPECT_FALSE(gate.takeSetpoint(setpoint(11), kWriterA));  // the slower reader's
  EXPECT_FALSE(gate.takeSetpoint(setpoint(12), kWriterA));
  EXPECT_FALSE(gate.takeSetpoint(setpoint(300), kWriterB));  // not the owner: counted
  EXPECT_FALSE(gate.takeSetpoint(setpoint(300), kWriterB));  // its copy: not again
  EXPECT_FALSE(gate.takeSetpoint(setpoint(9), kWriterA));    // stale: counted
  EXPECT_FALSE(gate.takeSetpoint(setpoint(9), kWriterA));    // its copy: not again
  EXPECT_EQ(gate.setpoints().accepted.load(), 3U);
  EXPECT_EQ(gate.setpoints().rejected.load(), 2U);
  EXPECT_EQ(gate.setpoints().not_owner.load(), 1U);
  EXPECT_EQ(gate.setpoints().sequence.load(), 1U);
  // An enable between a sample and its copy: the copy does not open the new
  // stream (it would be applied twice).
  gate.openStream();
  EXPECT_FALSE(gate.takeSetpoint(setpoint(12), kWriterA));
  EXPECT_EQ(gate.owner(), 0U);
  EXPECT_TRUE(gate.takeSetpoint(setpoint(13), kWriterA));
  EXPECT_EQ(gate.owner(), kWriterA);
  gate.setDuplicateReaders(false);
  EXPECT_FALSE(gate.takeSetpoint(setpoint(13), kWriterA));  // one reader: stale
  EXPECT_EQ(gate.setpoints().sequence.load(), 2U);
  EXPECT_EQ(gate.setpoints().accepted.load(), 4U);
}

// Cyclone's receive threads filter other writers' samples at the same time
// (recv and recvUC, a flooder of the same host): one of them filtered between
// a sample and its copy must not make the copy count as a sample of its own
// (received twice), nor may a record of the last sample shared by the
// threads tear (the writer of one sample paired with the sequence of another).
TEST(IngressGate, ASampleFilteredOnAnotherThreadDoesNotLetTheCopyThrough) {
  IngressRates rates;
  rates.setpoint = RateLimit::of(1e12, 1'000'000);  // not about the rate
  IngressGate gate("hand", twoJoints(), rates);
  gate.setDuplicateReaders(true);
  const auto onOtherThread = [&gate](std::uint64_t sequence, std::uint64_t writer) {
    bool admitted = false;
    std::thread t([&] { admitted = gate.admitSetpoint(wireSetpoint(sequence), writer, 0); });
    t.join();
    return admitted;
  };
  for (std::uint64_t seq = 1; seq <= 50; ++seq) {
    ASSERT_TRUE(gate.admitSetpoint(wireSetpoint(seq), kWriterA, 0)) << seq;
    ASSERT_TRUE(onOtherThread(1'000 + seq, kWriterB)) << seq;  // meanwhile, elsewhere
    ASSERT_TRUE(gate.admitSetpoint(wireSetpoint(seq), kWriterA, 0)) << "copy of " << seq;
  }
  // The other thread's own copy is still recognised there.
  std::thread t([&] {
    EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(7), kWriterB, 0));
    EXPECT_TRUE(gate.admitSetpoint(wireSetpoint(7), kWriterB, 0));
  });
  t.join();
  EXPECT_EQ(gate.setpoints().received.load(), 101U);
  EXPECT_EQ(gate.setpoints().rejected.load(), 0U);
}

// Two threads each filter their own writer's stream with every sample twice
// (two readers), as fast as they can: every sample and its copy pass and
// each sample is counted once, whatever the interleaving.
TEST(IngressGate, ConcurrentStreamsWithTwoReadersCountEverySampleOnce) {
  constexpr std::uint64_t kSamples = 20'000;
  IngressRates rates;
  rates.setpoint = RateLimit::of(1e12, 1'000'000);  // not about the rate
  IngressGate gate("hand", twoJoints(), rates);
  gate.setDuplicateReaders(true);
  std::atomic<std::uint64_t> wrong{0};
  const auto stream = [&](std::uint64_t writer) {
    for (std::uint64_t seq = 1; seq <= kSamples; ++seq) {
      const auto now = static_cast<std::int64_t>(seq);
      if (!gate.admitSetpoint(wireSetpoint(seq), writer, now)) {
        wrong.fetch_add(1);
      }
      if (!gate.admitSetpoint(wireSetpoint(seq), writer, now)) {
        wrong.fetch_add(1);
      }
    }
  };
  std::thread a(stream, kWriterA);
  std::thread b(stream, kWriterB);
  a.join();
  b.join();
  EXPECT_EQ(wrong.load(), 0U);
  EXPECT_EQ(gate.setpoints().received.load(), 2 * kSamples);
}

}  // namespace
}  // namespace skillsynth::rt::comms
