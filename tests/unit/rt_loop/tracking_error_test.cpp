#include "skillsynth/rt/tracking_error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace skillsynth::rt {
namespace {

StateSample sample(SafetyState state, double ref0, double pos0, double ref1, double pos1) {
  StateSample s;
  s.state = state;
  s.joint_count = 2;
  s.reference_rad[0] = ref0;
  s.position_rad[0] = pos0;
  s.reference_rad[1] = ref1;
  s.position_rad[1] = pos1;
  return s;
}

TEST(TrackingError, RmsAndMaxPerJointOverEnabledCyclesOnly) {
  TrackingError t;
  t.record(sample(SafetyState::kEnabled, 1.0, 0.9, 0.0, 0.0));   // e0 = 0.1
  t.record(sample(SafetyState::kEnabled, 1.0, 1.3, 0.0, 0.0));   // e0 = -0.3
  t.record(sample(SafetyState::kHold, 5.0, 0.0, 5.0, 0.0));      // not counted
  t.record(sample(SafetyState::kDisabled, 5.0, 0.0, 5.0, 0.0));  // not counted
  EXPECT_EQ(t.samples(), 2U);
  EXPECT_EQ(t.jointCount(), 2U);
  EXPECT_NEAR(t.joint(0).rms_rad, std::sqrt((0.01 + 0.09) / 2.0), 1e-12);
  EXPECT_NEAR(t.joint(0).max_abs_rad, 0.3, 1e-12);
  EXPECT_EQ(t.joint(1).rms_rad, 0.0);
  EXPECT_EQ(t.joint(40).rms_rad, 0.0);
}

TEST(TrackingError, NothingCountedGivesZeros) {
  TrackingError t;
  t.record(sample(SafetyState::kFault, 1.0, 0.0, 1.0, 0.0));
  EXPECT_EQ(t.samples(), 0U);
  EXPECT_EQ(t.joint(0).max_abs_rad, 0.0);
}

}  // namespace
}  // namespace skillsynth::rt
