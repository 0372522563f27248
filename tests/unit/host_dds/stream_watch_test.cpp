// What play stops on (issue 9): the controller's status while streaming.

#include "skillsynth/host/dds/stream_watch.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace skillsynth::host::dds {
namespace {

Status status(std::uint8_t state, std::uint64_t rejected = 0) {
  Status s{};
  s.safety_state = state;
  s.setpoints_rejected = rejected;
  s.joint_count = 2;
  std::strcpy(s.joint_names[0], "index_abd");
  std::strcpy(s.joint_names[1], "index_prox");
  return s;
}

TEST(StreamWatch, FaultStopsTheStreamWithItsReason) {
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_ENABLED));
  EXPECT_FALSE(w.update(status(skillsynth_proto_SAFETY_STATE_ENABLED)));
  Status f = status(skillsynth_proto_SAFETY_STATE_FAULT);
  std::strcpy(f.fault_text, "position_limit");
  f.fault_joint = 1;
  const auto failure = w.update(f);
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->kind, "fault");
  EXPECT_EQ(failure->reason, "controller FAULT: position_limit on joint 1 (index_prox)");
  // Stays failed, whatever comes next.
  EXPECT_TRUE(w.update(status(skillsynth_proto_SAFETY_STATE_ENABLED)));
}

TEST(StreamWatch, TheStatusesTakenAreAccountedForTheToolsRobotOnly) {
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_ENABLED));
  Status other = status(skillsynth_proto_SAFETY_STATE_ESTOP);
  std::strcpy(other.robot_id, "ur5");
  Status ours = status(skillsynth_proto_SAFETY_STATE_ENABLED, 0);
  std::strcpy(ours.robot_id, "gifu_hand");
  // Another robot's ESTOP on the same domain is not this stream's failure.
  EXPECT_FALSE(w.updateFrom({other, ours}, "gifu_hand", false));
  EXPECT_TRUE(w.followed());
  // Without a robot every controller's status counts, in order: the ESTOP
  // is the failure, the newest status the one after it.
  Status later = ours;
  later.setpoints_received = 7;
  const auto failure = w.updateFrom({other, later}, "", false);
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->kind, "estop");
  EXPECT_EQ(w.latest().setpoints_received, 7U);
  // Failed once, failed for good; no statuses at all say so too.
  EXPECT_EQ(w.updateFrom({}, "gifu_hand", true)->kind, "estop");
}

TEST(StreamWatch, AfterTheEndHoldIsExpected) {
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_ENABLED));
  EXPECT_FALSE(w.updateFrom({status(skillsynth_proto_SAFETY_STATE_ENABLED)}, "", false));
  EXPECT_FALSE(w.updateFrom({status(skillsynth_proto_SAFETY_STATE_HOLD)}, "", true));
  EXPECT_EQ(w.updateFrom({status(skillsynth_proto_SAFETY_STATE_HOLD, 2)}, "", true)->kind,
            "rejected");
}

TEST(StreamWatch, EstopAtAnyTime) {
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_DISABLED));
  const auto failure = w.update(status(skillsynth_proto_SAFETY_STATE_ESTOP));
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->kind, "estop");
}

TEST(StreamWatch, HoldOnlyAfterTheStreamWasFollowed) {
  // Still holding from an earlier stream: not this stream's failure.
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_HOLD));
  EXPECT_FALSE(w.update(status(skillsynth_proto_SAFETY_STATE_HOLD)));
  EXPECT_FALSE(w.update(status(skillsynth_proto_SAFETY_STATE_ENABLED)));
  const auto failure = w.update(status(skillsynth_proto_SAFETY_STATE_HOLD));
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->kind, "hold");
}

TEST(StreamWatch, AStreamIntoAHoldingControllerWasNeverFollowed) {
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_HOLD));
  Status h = status(skillsynth_proto_SAFETY_STATE_HOLD);
  std::strcpy(h.safety_state_text, "HOLD");
  EXPECT_FALSE(w.update(h));
  EXPECT_FALSE(w.updateAfterEnd(h));
  const auto failure = w.notFollowed();
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->kind, "not_followed");
  EXPECT_NE(failure->reason.find("it stayed HOLD"), std::string::npos) << failure->reason;
  StreamWatch ok(status(skillsynth_proto_SAFETY_STATE_ENABLED));
  EXPECT_FALSE(ok.update(status(skillsynth_proto_SAFETY_STATE_ENABLED)));
  EXPECT_FALSE(ok.notFollowed());
}

TEST(StreamWatch, HoldAfterTheEndIsPlaysOwn) {
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_ENABLED));
  EXPECT_FALSE(w.update(status(skillsynth_proto_SAFETY_STATE_ENABLED)));
  EXPECT_FALSE(w.updateAfterEnd(status(skillsynth_proto_SAFETY_STATE_HOLD)));
  EXPECT_TRUE(w.updateAfterEnd(status(skillsynth_proto_SAFETY_STATE_HOLD, 1)));
}

TEST(StreamWatch, AnyRejectedSampleSinceTheStartFails) {
  StreamWatch w(status(skillsynth_proto_SAFETY_STATE_ENABLED, 5));  // earlier streams' rejections
  EXPECT_FALSE(w.update(status(skillsynth_proto_SAFETY_STATE_ENABLED, 5)));
  EXPECT_EQ(w.rejected(), 0U);
  Status r = status(skillsynth_proto_SAFETY_STATE_ENABLED, 6);
  std::strcpy(r.last_rejection, "non_finite");
  const auto failure = w.update(r);
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->kind, "rejected");
  EXPECT_EQ(failure->reason, "1 setpoint(s) rejected by the controller: non_finite");
  EXPECT_EQ(w.rejected(), 1U);
}

}  // namespace
}  // namespace skillsynth::host::dds
