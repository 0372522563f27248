// `skillsynth home`'s reading of a homing: the --joints mask in the
// controller's actuator order, an unknown joint refused with the known ones
// listed, each phase change reported once, a joint's done time stamped at
// its first "done", and "every joint asked for is referenced" for an
// explicit mask and for the controller's own choice (mask 0).

#include "skillsynth/host/dds/homing_watch.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace skillsynth::host::dds {
namespace {

const std::vector<std::string> kNames = {"thumb_abd", "index_prox", "index_mid", "middle_prox"};

TEST(HomingMask, SetsTheBitsOfTheNamedJointsInActuatorOrder) {
  EXPECT_EQ(homingMask(kNames, {}, "gifu_hand"), 0U);
  EXPECT_EQ(homingMask(kNames, {"index_mid"}, "gifu_hand"), 0b0100U);
  EXPECT_EQ(homingMask(kNames, {"middle_prox", "thumb_abd"}, "gifu_hand"), 0b1001U);
}

TEST(HomingMask, AnUnknownJointIsRefusedListingTheKnownOnes) {
  try {
    (void)homingMask(kNames, {"index_mid", "pinky"}, "gifu_hand");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "'pinky' is not a joint of gifu_hand (thumb_abd, index_prox, index_mid, "
                 "middle_prox)");
  }
}

TEST(HomingWatch, ReportsEachPhaseChangeOnceAndStampsTheFirstDone) {
  HomingWatch watch(kNames);
  Status s{};
  EXPECT_TRUE(watch.update(s, 0.1).empty());  // all idle, as at the start
  s.homing_phase[1] = 3;                      // search
  s.homing_phase[2] = 1;                      // waiting
  EXPECT_EQ(watch.update(s, 0.5), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_TRUE(watch.update(s, 0.7).empty());  // the same status again
  s.homing_phase[1] = kHomingPhaseDone;
  EXPECT_EQ(watch.update(s, 2.25), (std::vector<std::uint32_t>{1}));
  EXPECT_DOUBLE_EQ(watch.joints()[1].done_after_s, 2.25);
  EXPECT_LT(watch.joints()[2].done_after_s, 0.0);
  // Done, failed, done again: the first done time stays.
  s.homing_phase[1] = 6;
  (void)watch.update(s, 3.0);
  s.homing_phase[1] = kHomingPhaseDone;
  (void)watch.update(s, 4.0);
  EXPECT_DOUBLE_EQ(watch.joints()[1].done_after_s, 2.25);
  EXPECT_EQ(watch.joints()[1].name, "index_prox");
  EXPECT_EQ(watch.joints()[2].phase, 1);
}

TEST(HomingWatch, EveryAskedJointReferencedFollowsTheMaskOrTheControllersChoice) {
  Status s{};
  s.referenced_mask = 0b0110;
  EXPECT_TRUE(everyAskedJointReferenced(s, 0b0100));
  EXPECT_TRUE(everyAskedJointReferenced(s, 0b0110));
  EXPECT_FALSE(everyAskedJointReferenced(s, 0b0111));
  // Mask 0: the joints the controller homed (its homing_mask).
  s.homing_mask = 0b0010;
  EXPECT_TRUE(everyAskedJointReferenced(s, 0));
  s.homing_mask = 0b1010;
  EXPECT_FALSE(everyAskedJointReferenced(s, 0));
}

}  // namespace
}  // namespace skillsynth::host::dds
