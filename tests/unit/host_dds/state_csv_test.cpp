// `monitor --csv`'s text of the JointState stream (host/dds/state_csv.hpp):
// the header once, named from the status, and rows timed from the first
// sample with values that read back exact.

#include "skillsynth/host/dds/state_csv.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace skillsynth::host::dds {
namespace {

State twoJoints(std::int64_t stamp_ns, std::uint64_t cycle) {
  State s{};
  s.stamp_ns = stamp_ns;
  s.cycle = cycle;
  s.safety_state = skillsynth_proto_SAFETY_STATE_ENABLED;
  s.joint_count = 2;
  s.position_rad[0] = 0.1;
  s.position_rad[1] = -1.5;
  s.reference_rad[0] = 0.125;
  s.reference_rad[1] = -1.5;
  s.command_a[0] = 0.5;
  s.current_a[1] = 2.0 / 3.0;
  return s;
}

TEST(StateCsv, TheHeaderComesOnceAndRowsAreTimedFromTheFirstSample) {
  StateCsv csv;
  const std::vector<std::string> names = {"thumb_cmc"};  // the second joint unnamed
  const std::string first = csv.textFor(twoJoints(5'000'000'000, 7), names);
  const std::string enabled = std::to_string(skillsynth_proto_SAFETY_STATE_ENABLED);
  EXPECT_EQ(first,
            "# skillsynth monitor: JointState stream (SI units)\n"
            "t,cycle,state,thumb_cmc_pos_rad,j1_pos_rad,thumb_cmc_ref_rad,j1_ref_rad,"
            "thumb_cmc_cmd_a,j1_cmd_a,thumb_cmc_cur_a,j1_cur_a\n"
            "0,7," +
                enabled + ",0.10000000000000001,-1.5,0.125,-1.5,0.5,0,0,0.66666666666666663\n");
  const std::string second = csv.textFor(twoJoints(5'002'500'000, 8), {"a", "b"});
  EXPECT_EQ(second, "0.0025,8," + enabled +
                        ",0.10000000000000001,-1.5,0.125,-1.5,0.5,0,0,0.66666666666666663\n");
  EXPECT_EQ(csv.rows(), 2U);
}

TEST(StateCsv, AJointBeyondTheNamesIsCountedFromZero) {
  EXPECT_EQ(jointLabelOf({"a", "b"}, 1), "b");
  EXPECT_EQ(jointLabelOf({"a", "b"}, 2), "j2");
  EXPECT_EQ(jointLabelOf({}, 0), "j0");
}

}  // namespace
}  // namespace skillsynth::host::dds
