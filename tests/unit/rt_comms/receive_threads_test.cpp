// raiseReceiveThreads (rt/comms/src/receive_threads.hpp): Cyclone's receive
// threads of this process end at SCHED_FIFO with the asked priority, found
// by name once the participant has made them, and no other thread does.
#include "receive_threads.hpp"

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/types.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_dirs.hpp"

namespace {

namespace comms = skillsynth::rt::comms;

// Not used by another test (the DDS tests' ids are 100..181).
constexpr dds_domainid_t kDomain = 190;

struct Task {
  std::string name;
  int policy = -1;
  int priority = -1;
};

std::vector<Task> tasks() {
  std::vector<Task> out;
  for (const auto& t : std::filesystem::directory_iterator("/proc/self/task")) {
    Task task;
    std::ifstream(t.path() / "comm") >> task.name;
    const auto tid = static_cast<pid_t>(std::stol(t.path().filename().string()));
    task.policy = ::sched_getscheduler(tid);
    sched_param sp{};
    if (::sched_getparam(tid, &sp) == 0) {
      task.priority = sp.sched_priority;
    }
    out.push_back(task);
  }
  return out;
}

bool isReceive(const std::string& name) {
  return name == "recv" || name == "recvUC" || name == "recvMC";
}

TEST(ReceiveThreads, WithoutAParticipantThereIsNoneToRaise) {
  const comms::ReceiveThreads r = comms::raiseReceiveThreads(10, 50'000'000);
  EXPECT_EQ(r.raised, 0);
  EXPECT_TRUE(r.error.empty()) << r.error;
}

TEST(ReceiveThreads, RaisesCyclonesReceiveThreadsAndNoOther) {
  const std::string uri =
      std::string("file://") + skillsynth::test::sourceDir() + "/config/dds/loopback.xml";
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  const dds_entity_t pp = dds_create_participant(kDomain, nullptr, nullptr);
  ASSERT_GT(pp, 0) << dds_strretcode(pp);
  const comms::ReceiveThreads r = comms::raiseReceiveThreads(10, 2'000'000'000);
  if (r.raised == 0 && r.error.find("not permitted") != std::string::npos) {
    dds_delete(pp);
    GTEST_SKIP() << "no CAP_SYS_NICE here: " << r.error;
  }
  EXPECT_TRUE(r.error.empty()) << r.error;
  int receive = 0;
  bool unicast = false;
  for (const Task& t : tasks()) {
    if (isReceive(t.name)) {
      ++receive;
      unicast = unicast || t.name == "recvUC";
      EXPECT_EQ(t.policy, SCHED_FIFO) << t.name;
      EXPECT_EQ(t.priority, 10) << t.name;
    } else {
      EXPECT_NE(t.policy, SCHED_FIFO) << t.name;
    }
  }
  // loopback.xml (no multicast): recv, and recvUC, which receives the data.
  EXPECT_EQ(r.raised, receive);
  EXPECT_TRUE(unicast);
  dds_delete(pp);
}

}  // namespace
