// skillsynth-rt --dds-receive-priority (docs/latency.md): the controller's
// Cyclone receive threads run at the asked SCHED_FIFO priority, setpoints
// still arrive, and a priority not below the loop's is bad input.

#include <gtest/gtest.h>
#include <sched.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dds_fixture.hpp"
#include "process_log.hpp"

namespace skillsynth::test {
namespace {

TEST_F(DdsFixture, ReceivePriorityPutsTheControllersReceiveThreadsAtSchedFifo) {
  ASSERT_NO_FATAL_FAILURE(startController(182, {"--dds-receive-priority", "60"}));
  const std::string log = slurp(logPath("rt"));
  if (log.find("left SCHED_OTHER") != std::string::npos &&
      log.find("not permitted") != std::string::npos) {
    GTEST_SKIP() << "no CAP_SYS_NICE here: " << log;
  }
  EXPECT_NE(log.find("DDS receive thread(s) at SCHED_FIFO 60"), std::string::npos) << log;
  int receive = 0;
  const std::filesystem::path tasks = "/proc/" + std::to_string(rt_->pid()) + "/task";
  for (const auto& t : std::filesystem::directory_iterator(tasks)) {
    std::string name;
    std::ifstream(t.path() / "comm") >> name;
    if (name != "recv" && name != "recvUC" && name != "recvMC") {
      continue;
    }
    ++receive;
    const auto tid = static_cast<pid_t>(std::stol(t.path().filename().string()));
    sched_param sp{};
    ASSERT_EQ(::sched_getparam(tid, &sp), 0) << name;
    EXPECT_EQ(::sched_getscheduler(tid), SCHED_FIFO) << name;
    EXPECT_EQ(sp.sched_priority, 60) << name;
  }
  EXPECT_GE(receive, 2) << "recv and recvUC (loopback.xml: no multicast)";

  // The listener take on those threads still delivers the stream.
  ASSERT_TRUE(command(skillsynth_proto_COMMAND_ENABLE).acknowledged);
  startStreaming(100.0);
  EXPECT_TRUE(waitState([](const dds::State& s) { return s.setpoint_sequence > 1050; },
                        std::chrono::seconds(10)));
  stopStreaming();
}

TEST_F(DdsFixture, ReceivePriorityNotBelowTheLoopsIsBadInput) {
  source_dir_ = envOr("SKILLSYNTH_SOURCE_DIR", ".");
  binary_dir_ = binaryDir();
  ChildProcess rt({binary_dir_ + "/rt/app/skillsynth-rt", "--hal", "mock", "--robot",
                   source_dir_ + "/config/gifu_hand.yaml", "--source", "dds", "--domain", "183",
                   "--allow-non-rt", "--dds-receive-priority", "80"},
                  logPath("rt"));
  const auto rc = rt.wait(std::chrono::seconds(20));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 2);
  EXPECT_NE(slurp(logPath("rt"))
                .find("--dds-receive-priority 80: must be below the loop's "
                      "SCHED_FIFO priority 80"),
            std::string::npos)
      << slurp(logPath("rt"));
}

}  // namespace
}  // namespace skillsynth::test
