#pragma once
// Fixture of the DDS integration tests: the real skillsynth-rt (--hal mock,
// --source dds) as a child process on its own DDS domain over loopback
// (config/dds/loopback.xml), and an in-test DDS participant as the host peer
// (setpoint streamer, state collector, status reader). The `skillsynth`
// binary is spawned where a second process is the point of the test.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "skillsynth/hal/robot_config.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/dds/controller_client.hpp"
#include "skillsynth/host/dds/endpoints.hpp"

namespace skillsynth::test {

namespace dds = host::dds;

inline std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

/// The build tree: SKILLSYNTH_BINARY_DIR, or else three levels above this
/// test program (<build>/tests/integration/dds/dds_integration_test).
inline std::string binaryDir() {
  const std::string env = envOr("SKILLSYNTH_BINARY_DIR", "");
  if (!env.empty()) {
    return env;
  }
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe");
  return exe.parent_path().parent_path().parent_path().parent_path().string();
}

/// The host program the tests spawn: SKILLSYNTH_TEST_CLI (the TSan checker
/// runs the ci build's, cmake/SkillsynthTesting.cmake says why), or else this
/// build's.
inline std::string hostCli() {
  return envOr("SKILLSYNTH_TEST_CLI", binaryDir() + "/host/cli/skillsynth");
}

class DdsFixture : public ::testing::Test {
 protected:
  /// Each test passes its own domain id, so parallel ctest runs never meet.
  /// `robot_file`: another robot description (default config/gifu_hand.yaml).
  void startController(std::uint32_t domain, const std::vector<std::string>& extra = {},
                       std::string robot_file = {}) {
    domain_id_ = domain;
    source_dir_ = envOr("SKILLSYNTH_SOURCE_DIR", ".");
    binary_dir_ = binaryDir();
    const std::string uri =
        "file://" + std::filesystem::absolute(source_dir_ + "/config/dds/loopback.xml").string();
    ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
    if (robot_file.empty()) {
      robot_file = source_dir_ + "/config/gifu_hand.yaml";
    }
    config_ = hal::loadRobotConfig(robot_file);
    rt_binary_ = binary_dir_ + "/rt/app/skillsynth-rt";
    cli_binary_ = hostCli();
    ASSERT_TRUE(std::filesystem::exists(rt_binary_)) << rt_binary_ << " not built";
    ASSERT_TRUE(std::filesystem::exists(cli_binary_)) << cli_binary_ << " not built";

    host_ = std::make_unique<dds::Domain>(domain, host_security_);
    status_reader_ = std::make_unique<dds::Reader<dds::Status>>(*host_);
    state_reader_ = std::make_unique<dds::Reader<dds::State>>(*host_);
    setpoint_writer_ = std::make_unique<dds::Writer<dds::Setpoint>>(*host_);
    collector_ = std::thread([this] { collectStates(); });

    std::vector<std::string> argv = {rt_binary_,
                                     "--hal",
                                     hal_,
                                     "--robot",
                                     robot_file,
                                     "--source",
                                     "dds",
                                     "--domain",
                                     std::to_string(domain),
                                     "--allow-non-rt",
                                     "--duration",
                                     "120"};
    if (hal_ == "mock" && mock_referenced_) {
      argv.emplace_back("--mock-referenced");  // not about homing: enable at once
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    rt_ = std::make_unique<ChildProcess>(argv, logPath("rt"));
    const auto ready = waitStatus(
        [](const dds::Status& s) {
          return s.safety_state == skillsynth_proto_SAFETY_STATE_DISABLED;
        },
        std::chrono::seconds(20));
    ASSERT_TRUE(ready.has_value())
        << "skillsynth-rt never reported DISABLED; see " << logPath("rt");
    ASSERT_TRUE(setpoint_writer_->waitForReaders(1, std::chrono::seconds(10)));
    ASSERT_TRUE(waitState([](const dds::State&) { return true; }, std::chrono::seconds(10)));
    const dds::State first = states().back();
    start_rad_.assign(first.position_rad, first.position_rad + jointCount());
  }

  void TearDown() override {
    stopStreaming();
    stop_collector_.store(true);
    if (collector_.joinable()) {
      collector_.join();
    }
    if (rt_) {
      rt_->signal(SIGTERM);
      (void)rt_->wait(std::chrono::seconds(10));
    }
  }

  [[nodiscard]] std::string logPath(const std::string& what) const {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return binary_dir_ + "/tests/integration/dds/" + info->name() + "_" + what + ".log";
  }

  /// The newest status matching `accept`, or nullopt after `timeout`.
  std::optional<dds::Status> waitStatus(const std::function<bool(const dds::Status&)>& accept,
                                        std::chrono::milliseconds timeout) {
    auto s = dds::waitForStatus(*status_reader_, "", timeout, [&](const dds::Status& st) {
      last_status_ = st;
      return accept(st);
    });
    return s;
  }

  /// Sends a command from this process and waits for its acknowledgement.
  dds::CommandResult command(std::uint8_t kind) {
    return dds::sendCommand(*host_, config_.name, kind, std::chrono::seconds(10));
  }

  /// One setpoint with `positions` (the robot's actuator count), `sequence`.
  dds::Setpoint makeSetpoint(std::uint64_t sequence, const std::vector<double>& positions) const {
    dds::Setpoint sp{};
    sp.sequence_number = sequence;
    sp.stamp_ns = dds::monotonicNs();
    sp.mode = skillsynth_proto_SETPOINT_MODE_POSITION;
    sp.joint_count = static_cast<std::uint32_t>(positions.size());
    for (std::size_t j = 0; j < positions.size() && j < skillsynth_proto_MAX_JOINTS; ++j) {
      sp.position_rad[j] = positions[j];
    }
    return sp;
  }

  [[nodiscard]] std::size_t jointCount() const { return config_.actuators.size(); }
  /// Centre of the test motion of actuator j, rad: the measured start
  /// position, kept 0.2 rad inside the limits, so the enable ramp is gentle.
  [[nodiscard]] double midRad(std::size_t j) const {
    const auto& l = config_.actuators[j].limits;
    const double start = j < start_rad_.size() ? start_rad_[j] : 0.0;
    return std::clamp(start, l.position_min_rad + 0.2, l.position_max_rad - 0.2);
  }
  /// The test trajectory: a 0.5 Hz sine of 0.1 rad about midRad(j).
  [[nodiscard]] std::vector<double> sinePositions(double t_s) const {
    std::vector<double> q(jointCount());
    for (std::size_t j = 0; j < q.size(); ++j) {
      q[j] = midRad(j) + 0.1 * std::sin(2.0 * M_PI * 0.5 * t_s);
    }
    return q;
  }

  /// Streams the sine at `rate_hz` from a thread until stopStreaming().
  void startStreaming(double rate_hz) {
    stream_stop_.store(false);
    streamer_ = std::thread([this, rate_hz] {
      const std::int64_t t0 = dds::monotonicNs();
      const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz);
      std::int64_t next = t0;
      while (!stream_stop_.load()) {
        const std::int64_t now = dds::monotonicNs();
        const auto q = sinePositions(static_cast<double>(now - t0) * 1e-9);
        const std::uint64_t seq = next_sequence_++;
        {
          const std::lock_guard<std::mutex> lock(sent_mutex_);
          sent_[seq] = q;
        }
        setpoint_writer_->write(makeSetpoint(seq, q));
        next += period_ns;
        std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
            std::chrono::nanoseconds(next)));  // pacing the stream, not waiting for an event
      }
    });
  }
  void stopStreaming() {
    stream_stop_.store(true);
    if (streamer_.joinable()) {
      streamer_.join();
    }
  }

  /// A copy of every state sample collected so far.
  std::vector<dds::State> states() {
    const std::lock_guard<std::mutex> lock(states_mutex_);
    return states_;
  }
  /// Waits until a collected state sample satisfies `pred`.
  bool waitState(const std::function<bool(const dds::State&)>& pred,
                 std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    std::size_t checked = 0;
    while (std::chrono::steady_clock::now() < end) {
      {
        const std::lock_guard<std::mutex> lock(states_mutex_);
        for (; checked < states_.size(); ++checked) {
          if (pred(states_[checked])) {
            return true;
          }
        }
      }
      std::unique_lock<std::mutex> lock(states_mutex_);
      states_cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
    return false;
  }

  std::uint32_t domain_id_ = 0;
  std::string source_dir_;
  std::string binary_dir_;
  std::string rt_binary_;
  std::string cli_binary_;
  /// The in-test host's DDS Security folder (empty: plain), set before startController.
  std::string host_security_;
  /// false: the mock starts unreferenced, as the hand does (the homing tests).
  bool mock_referenced_ = true;
  /// The HAL backend: mock (bench plant) or mujoco (the simulated hand; add
  /// its --mujoco-model to `extra`).
  std::string hal_ = "mock";
  hal::RobotConfig config_;
  std::unique_ptr<dds::Domain> host_;
  std::unique_ptr<dds::Reader<dds::Status>> status_reader_;
  std::unique_ptr<dds::Reader<dds::State>> state_reader_;
  std::unique_ptr<dds::Writer<dds::Setpoint>> setpoint_writer_;
  std::unique_ptr<ChildProcess> rt_;
  std::optional<dds::Status> last_status_;
  std::vector<double> start_rad_;

  std::atomic<std::uint64_t> next_sequence_{1000};
  std::mutex sent_mutex_;
  std::map<std::uint64_t, std::vector<double>> sent_;

 private:
  void collectStates() {
    std::vector<dds::State> batch;
    while (!stop_collector_.load()) {
      (void)state_reader_->wait(std::chrono::milliseconds(20));
      batch.clear();
      state_reader_->takeAll(batch);
      if (!batch.empty()) {
        const std::lock_guard<std::mutex> lock(states_mutex_);
        states_.insert(states_.end(), batch.begin(), batch.end());
        states_cv_.notify_all();
      }
    }
  }

  std::thread collector_;
  std::atomic<bool> stop_collector_{false};
  std::mutex states_mutex_;
  std::condition_variable states_cv_;
  std::vector<dds::State> states_;
  std::thread streamer_;
  std::atomic<bool> stream_stop_{false};
};

}  // namespace skillsynth::test
