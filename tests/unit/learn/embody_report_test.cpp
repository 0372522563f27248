// `skillsynth embody`'s parts that need no mapping run: the options handed to
// the embodiment mapping, and what is written and printed of a result.

#include "embody_report.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "embody_options.hpp"
#include "skillsynth/host/input_error.hpp"

namespace {

namespace learn = skillsynth::host::learn;
using skillsynth::cli::EmbodyCliOptions;

TEST(EmbodyOptions, FreeParametersAndTheFixedTool) {
  EmbodyCliOptions o;
  o.free = "rotation,scale";
  o.window = 7;
  o.seed = 9;
  o.max_evaluations = 200;
  const learn::EmbodimentOptions eo = skillsynth::cli::embodimentOptions(o);
  EXPECT_FALSE(eo.free_offset);
  EXPECT_TRUE(eo.free_rotation);
  EXPECT_TRUE(eo.free_scale);
  EXPECT_EQ(eo.smoothing_window, 7);
  EXPECT_EQ(eo.cma.seed, 9U);
  EXPECT_EQ(eo.cma.max_evaluations, 200);

  learn::EmbodimentTarget target;
  target.tool_rotvec_rad = Eigen::Vector3d(0.0, 0.4, 0.0);
  // Without --tool-rotvec, the description's: 0.4 rad about y.
  const Eigen::Matrix3d described = skillsynth::cli::fixedToolRotation(o, target);
  EXPECT_TRUE(described.isApprox(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).matrix(), 1e-12));
  o.tool_rotvec = "0.5,0,0";
  const Eigen::Matrix3d given = skillsynth::cli::fixedToolRotation(o, target);
  EXPECT_TRUE(given.isApprox(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).matrix(), 1e-12));
  o.tool_rotvec = "abc";
  try {
    (void)skillsynth::cli::fixedToolRotation(o, target);
    FAIL() << "--tool-rotvec abc was taken";
  } catch (const skillsynth::host::InputError& e) {
    EXPECT_STREQ(e.what(), "--tool-rotvec: 'abc' is not a number in '0,0,0,abc'");
  }
}

/// A mapping of 31 samples with one unreachable and a limit not checked.
learn::EmbodimentResult oneFailure() {
  learn::EmbodimentResult r;
  r.parameters.offset_m = Eigen::Vector3d(0.1, -0.2, 0.35);
  r.parameters.scale = 0.5;
  r.samples = 31;
  r.reachable = 30;
  r.colliding = 1;
  r.max_deviation_m = 0.0025;
  r.max_velocity_rad_s = Eigen::Vector2d(1.5, 0.25);
  r.failures = {"unreachable: 1 of 31 poses, the first at t = 0.500 s"};
  r.unchecked = {"acceleration (the description gives no limits)"};
  r.evaluations = 433;
  r.optimisation_s = 0.5;
  r.total_s = 0.75;
  r.mapped.t_s = {0.0, 0.5};
  r.q_rad = Eigen::MatrixXd::Constant(2, 2, 0.25);
  return r;
}

TEST(EmbodyReport, TheRecordingSaysWhetherEveryCheckPassed) {
  EmbodyCliOptions o;
  o.segment = "seg.csv";
  o.robot = "config/ur5.yaml";
  learn::EmbodimentTarget target;
  target.joint_names = {"shoulder_pan", "elbow"};
  const skillsynth::host::Recording failed =
      skillsynth::cli::embodiedRecording(o, target, oneFailure());
  EXPECT_EQ(failed.comments,
            (std::vector<std::string>{"skillsynth embody seg.csv --robot config/ur5.yaml",
                                      "FAILED: unreachable: 1 of 31 poses, the first at t = "
                                      "0.500 s"}));
  EXPECT_EQ(failed.columns, (std::vector<std::string>{"shoulder_pan_rad", "elbow_rad"}));
  EXPECT_EQ(failed.t_s, (std::vector<double>{0.0, 0.5}));
  EXPECT_EQ(failed.values(1, 1), 0.25);
  learn::EmbodimentResult ok = oneFailure();
  ok.failures.clear();
  EXPECT_EQ(skillsynth::cli::embodiedRecording(o, target, ok).comments[1], "all checks passed");
}

TEST(EmbodyReport, JsonAndTextNameTheMapTheChecksAndTheOutputs) {
  EmbodyCliOptions o;
  o.segment = "seg.csv";
  o.output = "joints.csv";
  const learn::EmbodimentResult r = oneFailure();
  const nlohmann::json j = skillsynth::cli::embodyReportJson(o, "ur5", r, false);
  EXPECT_EQ(j["segment"], "seg.csv");
  EXPECT_EQ(j["robot"], "ur5");
  EXPECT_TRUE(j["output"].is_null());
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_EQ(j["failures"].size(), 1U);
  EXPECT_EQ(j["reachable"], 30);
  EXPECT_EQ(j["offset_m"], nlohmann::json::parse("[0.1, -0.2, 0.35]"));
  EXPECT_EQ(j["scale"].get<double>(), 0.5);
  EXPECT_EQ(j["max_velocity_rad_s"], nlohmann::json::parse("[1.5, 0.25]"));
  EXPECT_EQ(j["evaluations"], 433);
  EXPECT_TRUE(j["plot"].is_null());
  EXPECT_EQ(skillsynth::cli::embodyReportJson(o, "ur5", r, true)["output"], "joints.csv");

  std::ostringstream text;
  skillsynth::cli::printEmbodyReport(text, o, "ur5", r, false);
  EXPECT_EQ(text.str(),
            "embody: seg.csv -> ur5, 31 samples; b = (0.100, -0.200, 0.350) m, s = 0.500\n"
            "  reachable 30 of 31, self-colliding 1, largest deviation after smoothing 2.5 mm\n"
            "  CMA-ES 433 evaluations, 0.500 s (total 0.750 s)\n"
            "  FAILED unreachable: 1 of 31 poses, the first at t = 0.500 s\n"
            "  not checked: acceleration (the description gives no limits)\n"
            "  nothing written (--write-failed writes it)\n");
  o.plot = "embody.png";
  std::ostringstream written;
  skillsynth::cli::printEmbodyReport(written, o, "ur5", r, true);
  const std::string tail = "  wrote joints.csv\n  plot embody.png\n";
  EXPECT_EQ(written.str().substr(written.str().size() - tail.size()), tail);
}

}  // namespace
