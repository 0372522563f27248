// The console's tape: loaded, prepared with prepare's options, sent in the
// controller's joint order with the missing joints held, refused where the
// controller would refuse it.

#include "skillsynth/host/console/tape_session.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/input_error.hpp"
#include "test_dirs.hpp"

namespace skillsynth::host::console {
namespace {

const std::vector<std::string> kJoints = {"index_abd", "index_prox", "index_mid"};

Recording tape(double amplitude_deg) {
  std::ostringstream csv;
  csv << "t,index_prox_deg,index_mid_deg\n";
  for (int i = 0; i < 90; ++i) {
    csv << i / 30.0 << "," << 20.0 + amplitude_deg * std::sin(i / 10.0) << ",10\n";
  }
  std::istringstream in(csv.str());
  return parseRecording(in, "tape.csv");
}

hal::RobotConfig robot() {
  return hal::loadRobotConfig(std::string(skillsynth::test::sourceDir()) +
                              "/config/gifu_hand.yaml");
}

TEST(TapeSession, PreparesAndSendsInTheControllersOrderHoldingTheRest) {
  TapeSession s(kJoints, robot());
  EXPECT_THROW(s.prepare({}), InputError);  // nothing loaded
  s.load(tape(15.0), "tape.csv");
  EXPECT_TRUE(s.loaded());
  EXPECT_FALSE(s.prepared());
  const auto v0 = s.version();
  TapeOptions o;
  o.speedup = 2.0;
  o.smooth = false;  // the raw tape, linearly interpolated: exact values
  o.kicks = false;
  s.prepare(o);
  EXPECT_GT(s.version(), v0);
  EXPECT_NEAR(s.rateHz(), 30.0, 1e-3);
  // 90 samples over 2.97 s at 30 Hz, twice as fast: about half as many.
  EXPECT_NEAR(static_cast<double>(s.samples()), 45.0, 2.0);
  const std::vector<double> q = s.sample(0, {0.25, 9.0, 9.0});
  ASSERT_EQ(q.size(), 3U);
  EXPECT_DOUBLE_EQ(q[0], 0.25);  // index_abd: not on the tape, held
  EXPECT_NEAR(q[1], 20.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(q[2], 10.0 * M_PI / 180.0, 1e-9);
  const nlohmann::json j = s.summary();
  EXPECT_EQ(j["held_joints"], 1);
  EXPECT_EQ(j["input_samples"], 90);
  EXPECT_EQ(j["options"]["speedup"], 2.0);
  const nlohmann::json p = s.plot(10);
  EXPECT_LE(p["t"].size(), 10U);
  ASSERT_EQ(p["series"].size(), 2U);
  EXPECT_EQ(p["series"][0]["joint"], "index_prox");
}

TEST(TapeSession, RefusesAColumnTheControllerLacksAndASampleOutOfRange) {
  TapeSession s(kJoints, robot());
  std::istringstream wrist("t,wrist_deg\n0,1\n0.0333333,2\n");
  try {
    s.load(parseRecording(wrist, "wrist.csv"), "wrist.csv");
    FAIL() << "a column the controller lacks was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wrist_deg"), std::string::npos) << e.what();
  }
  // index_prox swinging to 20 + 200 deg leaves its range (and its velocity limit).
  s.load(tape(200.0), "tape.csv");
  try {
    TapeOptions o;
    o.smooth = false;
    s.prepare(o);
    FAIL() << "a tape beyond the joint's range was prepared";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("index_prox"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(s.prepared());
}

}  // namespace
}  // namespace skillsynth::host::console

namespace skillsynth::host::console {
namespace {

TEST(TapeSession, TheShippedTapePreparesAtSpeedupTwo) {
  std::vector<std::string> joints;
  const hal::RobotConfig r = robot();
  for (const auto& a : r.actuators) {
    joints.push_back(a.name);
  }
  TapeSession s(joints, r);
  s.load(readRecording(std::string(skillsynth::test::sourceDir()) + "/config/tapes/swap_seed1.csv"),
         "swap_seed1.csv");
  TapeOptions o;
  o.speedup = 2.0;
  s.prepare(o);
  EXPECT_EQ(s.summary()["held_joints"], 0);
  EXPECT_NEAR(s.summary()["duration_s"].get<double>(), 3.7, 0.2);
}

}  // namespace
}  // namespace skillsynth::host::console
