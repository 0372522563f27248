// The speed curriculum's staging, on scripted validations: which speed-up
// comes next, when a stage is kept, where a failed stage is retried and
// when the curriculum ends.

#include "skillsynth/host/physics/speed_curriculum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace {

namespace physics = skillsynth::host::physics;

physics::CurriculumStage validated(int clean, int runs = 15) {
  physics::CurriculumStage s;
  s.clean_runs = clean;
  s.runs = runs;
  return s;
}

TEST(SpeedCurriculum, KeptStagesAdvanceThroughThePlanInOrder) {
  // Planned out of order and with one not above the start: sorted, skipped.
  physics::SpeedCurriculum c(2.5, {4.0, 3.0, 2.0, 5.0}, 11, 1);
  ASSERT_TRUE(c.next().has_value());
  EXPECT_DOUBLE_EQ(*c.next(), 3.0);
  EXPECT_TRUE(c.report(validated(12)));
  EXPECT_DOUBLE_EQ(c.keptAlpha(), 3.0);
  EXPECT_DOUBLE_EQ(*c.next(), 4.0);
  EXPECT_TRUE(c.report(validated(11)));  // exactly the required clean runs: kept
  EXPECT_DOUBLE_EQ(*c.next(), 5.0);
  EXPECT_TRUE(c.report(validated(15)));
  EXPECT_FALSE(c.next().has_value());
  EXPECT_DOUBLE_EQ(c.keptAlpha(), 5.0);
  ASSERT_EQ(c.stages().size(), 3U);
  EXPECT_DOUBLE_EQ(c.stages()[1].alpha, 4.0);
  EXPECT_TRUE(c.stages()[1].kept);
  EXPECT_THROW(c.report(validated(15)), std::logic_error);
}

TEST(SpeedCurriculum, AFailedStageIsRetriedHalfwayInLogAlphaThenThePlanResumes) {
  physics::SpeedCurriculum c(2.5, {4.0, 6.0}, 10, 1);
  EXPECT_FALSE(c.report(validated(9)));  // 4 fails
  ASSERT_TRUE(c.next().has_value());
  EXPECT_DOUBLE_EQ(*c.next(), std::sqrt(2.5 * 4.0));  // 3.162
  EXPECT_TRUE(c.report(validated(10)));
  EXPECT_NEAR(c.keptAlpha(), 3.162, 1e-3);
  EXPECT_DOUBLE_EQ(*c.next(), 4.0);  // tried again, from the better start
  EXPECT_TRUE(c.report(validated(13)));
  EXPECT_DOUBLE_EQ(*c.next(), 6.0);
  EXPECT_FALSE(c.stages()[0].kept);
  EXPECT_DOUBLE_EQ(c.stages()[0].alpha, 4.0);
}

TEST(SpeedCurriculum, AStageThatWentAboveItsFloorCountsWhereItGot) {
  physics::SpeedCurriculum c(2.5, {5.0, 6.0}, 10, 1);
  physics::CurriculumStage s = validated(11);
  s.reached_alpha = 5.78;  // the search raised alpha above the floor of 5
  EXPECT_TRUE(c.report(s));
  EXPECT_DOUBLE_EQ(c.keptAlpha(), 5.78);
  EXPECT_DOUBLE_EQ(*c.next(), 6.0);
  EXPECT_FALSE(c.report(validated(8)));
  // Halfway from where it got, not from the floor: sqrt(5.78 x 6) = 5.889;
  // a step of 1.9 %, below kMinStepRatio: over.
  EXPECT_FALSE(c.next().has_value());
  // Reached below the floor (a point clamped to the box): the floor counts.
  physics::SpeedCurriculum low(2.5, {3.0}, 10, 1);
  physics::CurriculumStage at = validated(12);
  at.reached_alpha = 2.9;
  EXPECT_TRUE(low.report(at));
  EXPECT_DOUBLE_EQ(low.keptAlpha(), 3.0);
}

TEST(SpeedCurriculum, EndsAfterTheRetriesOrWhenTheStepBecomesTooSmall) {
  physics::SpeedCurriculum twice(2.5, {4.0}, 10, 1);
  EXPECT_FALSE(twice.report(validated(3)));  // 4 fails
  EXPECT_FALSE(twice.report(validated(3)));  // 3.16 fails too: one retry only
  EXPECT_FALSE(twice.next().has_value());
  EXPECT_DOUBLE_EQ(twice.keptAlpha(), 2.5);  // the start stays the result

  physics::SpeedCurriculum none(2.5, {3.0}, 10, 0);
  EXPECT_FALSE(none.report(validated(0)));
  EXPECT_FALSE(none.next().has_value());

  // 2.5 -> 2.7: the midpoint 2.598 is less than 4 % above 2.5: no retry.
  physics::SpeedCurriculum fine(2.5, {2.7}, 10, 3);
  EXPECT_FALSE(fine.report(validated(0)));
  EXPECT_FALSE(fine.next().has_value());
}

TEST(SpeedCurriculum, RefusesMeaninglessSettings) {
  EXPECT_THROW(physics::SpeedCurriculum(0.0, {3.0}, 1, 1), std::invalid_argument);
  EXPECT_THROW(physics::SpeedCurriculum(2.5, {3.0}, -1, 1), std::invalid_argument);
  EXPECT_THROW(physics::SpeedCurriculum(2.5, {3.0}, 1, -1), std::invalid_argument);
  physics::SpeedCurriculum empty(2.5, {}, 1, 1);
  EXPECT_FALSE(empty.next().has_value());
}

}  // namespace
