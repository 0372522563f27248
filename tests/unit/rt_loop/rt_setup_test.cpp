#include "skillsynth/rt/rt_setup.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <thread>

namespace skillsynth::rt {
namespace {

// These steps need privileges the test may or may not have; each test checks
// that the result is either a success that really took effect or a refusal
// that names the call and the errno text.

TEST(RtSetup, StackPrefaultTouchesTheRequestedBytes) {
  RtStepResult r;
  std::thread t([&] { r = prefaultStack(256 * 1024); });
  t.join();
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.step, RtStep::kStackPrefault);
  EXPECT_EQ(r.detail, "256 KiB touched");
  EXPECT_TRUE(prefaultStack(0).skipped);
}

TEST(RtSetup, SchedFifoEitherTakesEffectOrSaysWhy) {
  RtStepResult r;
  int policy = -1;
  int priority = -1;
  std::thread t([&] {
    r = setSchedFifo(10);
    sched_param p{};
    pthread_getschedparam(pthread_self(), &policy, &p);
    priority = p.sched_priority;
  });
  t.join();
  if (r.ok) {
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(priority, 10);
  } else {
    EXPECT_EQ(r.error, EPERM);
    EXPECT_NE(r.detail.find("SCHED_FIFO"), std::string::npos) << r.detail;
  }
}

TEST(RtSetup, InvalidPriorityIsRefusedWithTheErrnoText) {
  RtStepResult r;
  std::thread t([&] { r = setSchedFifo(1000); });
  t.join();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, EINVAL);
  EXPECT_NE(r.detail.find("Invalid argument"), std::string::npos) << r.detail;
}

TEST(RtSetup, AffinitySkippedWithoutCpuAndPinsWithOne) {
  EXPECT_TRUE(setCpuAffinity(-1).skipped);
  // The highest CPU this process may use (a container's cpuset may exclude 0).
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  int target = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &allowed)) {
      target = c;
    }
  }
  ASSERT_GE(target, 0);
  RtStepResult r;
  int cpu = -1;
  std::thread t([&] {
    r = setCpuAffinity(target);
    cpu = sched_getcpu();
  });
  t.join();
  ASSERT_TRUE(r.ok) << r.detail;
  EXPECT_EQ(cpu, target);
}

TEST(RtSetup, KeepOffCpuMovesTheThreadAndWhatItCreatesOffThatCpu) {
  EXPECT_TRUE(keepOffCpu(-1).skipped);
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  int last = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &allowed)) {
      last = c;
    }
  }
  ASSERT_GE(last, 0);
  RtStepResult r;
  RtStepResult again;
  RtStepResult rt_pin;
  cpu_set_t child_mask;
  CPU_ZERO(&child_mask);
  int rt_cpu = -1;
  std::thread t([&] {
    r = keepOffCpu(last);
    again = keepOffCpu(last);  // already out of the mask: nothing to do
    // A thread created now starts with the narrowed mask (the comms and
    // Cyclone threads), and the RT thread may still pin itself onto `last`.
    std::thread child([&] { (void)sched_getaffinity(0, sizeof child_mask, &child_mask); });
    child.join();
    std::thread rt([&] {
      rt_pin = setCpuAffinity(last);
      rt_cpu = sched_getcpu();
    });
    rt.join();
  });
  t.join();
  ASSERT_TRUE(r.ok) << r.detail;
  if (CPU_COUNT(&allowed) == 1) {
    EXPECT_TRUE(r.skipped) << r.detail;  // nowhere else to go: they share it
    EXPECT_TRUE(CPU_ISSET(last, &child_mask));
    return;
  }
  EXPECT_FALSE(r.skipped) << r.detail;
  EXPECT_EQ(r.detail, "other threads kept off CPU " + std::to_string(last) + " (" +
                          std::to_string(CPU_COUNT(&allowed) - 1) + " CPUs left to them)");
  EXPECT_TRUE(again.skipped);
  EXPECT_FALSE(CPU_ISSET(last, &child_mask));
  EXPECT_EQ(CPU_COUNT(&child_mask), CPU_COUNT(&allowed) - 1);
  ASSERT_TRUE(rt_pin.ok) << rt_pin.detail;
  EXPECT_EQ(rt_cpu, last);
}

TEST(RtSetup, KernelCheckNamesWhatItFound) {
  const RtStepResult r = checkRtKernel();
  EXPECT_EQ(r.step, RtStep::kRtKernel);
  EXPECT_FALSE(r.detail.empty());
  if (!r.ok) {
    EXPECT_NE(r.detail.find("not a PREEMPT_RT kernel"), std::string::npos) << r.detail;
  }
}

TEST(RtSetup, ReportListsOnlyRefusedSteps) {
  RtSetupReport report;
  report.steps.push_back(RtStepResult{RtStep::kLockMemory, true, false, 0, "ok"});
  EXPECT_TRUE(report.allOk());
  report.steps.push_back(
      RtStepResult{RtStep::kSchedFifo, false, false, EPERM, "pthread_setschedparam: denied"});
  EXPECT_FALSE(report.allOk());
  EXPECT_EQ(report.describeFailures(), "sched_fifo: pthread_setschedparam: denied\n");
}

}  // namespace
}  // namespace skillsynth::rt
