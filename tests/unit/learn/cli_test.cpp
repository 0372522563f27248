// End to end through the built `skillsynth` binary: dtw, dmp fit | rollout,
// embody, learn, segment, classify.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../../support/cli_fixture.hpp"
#include "test_dirs.hpp"

namespace {

namespace fs = std::filesystem;

using skillsynth::test::CommandResult;

class CliTest : public skillsynth::test::CliFixture {
 protected:
  CliTest() : CliFixture("skillsynth_learn_cli") {}

  /// The shipped run and its manual segmentation copied into demos/ as
  /// <name>.tsv and <name>_manually_segmented.json; returns the folder.
  fs::path copyShippedRun(const std::string& name = "subject1_run1") const {
    const std::string shipped = std::string(skillsynth::test::sourceDir()) +
                                "/tests/data/pick_and_place_mocap/subject1_run1";
    fs::path data = dir_ / "demos";
    fs::create_directories(data);
    fs::copy_file(shipped + ".tsv", data / (name + ".tsv"));
    fs::copy_file(shipped + "_manually_segmented.json", data / (name + "_manually_segmented.json"));
    return data;
  }
};

TEST_F(CliTest, DtwOfTheDtaidistanceExampleAndItsAverage) {
  // s1 = 0 0 1 2 1 0 1 0 0, s2 = 0 1 2 0 0 0 0 0 0 (dtaidistance README):
  // sqrt(2).
  const double s1[] = {0, 0, 1, 2, 1, 0, 1, 0, 0};
  const double s2[] = {0, 1, 2, 0, 0, 0, 0, 0, 0};
  std::string a = "# series A\nt,x\n";
  std::string b = "t,x\n";
  for (int i = 0; i < 9; ++i) {
    a += std::to_string(0.1 * i) + "," + std::to_string(s1[i]) + "\n";
    b += std::to_string(0.5 * i) + "," + std::to_string(s2[i]) + "\n";  // time is not compared
  }
  const auto r = run("dtw " + write("a.csv", a) + " " + write("b.csv", b) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["distance"].get<double>(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(j["average_distance"].get<double>(), std::sqrt(2.0) / 9.0, 1e-12);
  const auto band = run("dtw " + path("a.csv") + " " + path("b.csv") + " --window 0 --json");
  ASSERT_EQ(band.status, 0) << band.err;
  EXPECT_NEAR(nlohmann::json::parse(band.out)["distance"].get<double>(), std::sqrt(8.0), 1e-12);
}

TEST_F(CliTest, DtwRefusesMismatchedColumnsAndBadRows) {
  write("a.csv", "t,x,y\n0,1,2\n1,2,3\n");
  write("b.csv", "t,x,z\n0,1,2\n1,2,3\n");
  const auto cols = run("dtw " + path("a.csv") + " " + path("b.csv"));
  EXPECT_EQ(cols.status, 2);
  EXPECT_NE(cols.err.find("b.csv:1"), std::string::npos) << cols.err;
  write("c.csv", "t,x,y\n0,1,2\n1,oops,3\n");
  const auto bad = run("dtw " + path("a.csv") + " " + path("c.csv") + " --json");
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(bad.out.empty());
  EXPECT_NE(bad.err.find("c.csv:3"), std::string::npos) << bad.err;
  const auto notime = run("dtw " + write("d.csv", "x,y\n0,1\n") + " " + path("a.csv"));
  EXPECT_EQ(notime.status, 2);
}

TEST_F(CliTest, DmpFitThenRolloutToANewGoalAndDuration) {
  std::string demo = "t,q1_rad,q2_rad\n";
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    demo += std::to_string(t) + "," + std::to_string(std::cos(2.0 * M_PI * t)) + "," +
            std::to_string(0.5 * t * t) + "\n";
  }
  const auto fit = run("dmp fit " + write("demo.csv", demo) + " -o " + path("dmp.json") +
                       " --weights 20 --json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  const auto jf = nlohmann::json::parse(fit.out);
  EXPECT_EQ(jf["weights"].size(), 2U);
  EXPECT_EQ(jf["weights"][0].size(), 20U);
  // dfki-ric/movement_primitives on this same input (20 weights, RK4, dt 0.01)
  // reproduces it with a largest error of 0.0622615 (the cosine at the end,
  // where the imitation forces zero final velocity): ours must agree.
  EXPECT_NEAR(jf["reproduction_max_error"].get<double>(), 0.0622615, 1e-6);
  const auto roll = run("dmp rollout " + path("dmp.json") + " -o " + path("out.csv") +
                        " --goal 0.2,1.0 --duration 2 --dt 0.02 --json");
  ASSERT_EQ(roll.status, 0) << roll.err;
  const auto jr = nlohmann::json::parse(roll.out);
  EXPECT_EQ(jr["samples"], 101);
  EXPECT_NEAR(jr["duration_s"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(jr["final_goal_error"].get<double>(), 0.0035962,
              1e-6);  // the reference: 0.0035962
  std::ifstream in(path("out.csv"));
  std::string comment;
  std::string header;
  std::getline(in, comment);
  std::getline(in, header);
  EXPECT_EQ(header, "t,q1_rad,q2_rad");
  const auto wrong = run("dmp rollout " + path("dmp.json") + " -o " + path("x.csv") + " --goal 1");
  EXPECT_EQ(wrong.status, 2);
  EXPECT_NE(wrong.err.find("--goal"), std::string::npos) << wrong.err;
  EXPECT_FALSE(fs::exists(path("x.csv")));
}

TEST_F(CliTest, DmpFitsAPoseTrajectoryWithQuaternionsAndRollsItOutToANewGoal) {
  // 1 s: a 20 cm move in x while the tool turns 1 rad about z (tool down).
  std::string demo = "t,x,y,z,qw,qx,qy,qz\n";
  char line[256];
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    const double s = 0.5 - 0.5 * std::cos(M_PI * t);
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(Eigen::AngleAxisd(s, Eigen::Vector3d::UnitZ())) *
        Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);
    std::snprintf(line, sizeof line, "%.6f,%.9f,0.1,0.3,%.12f,%.12f,%.12f,%.12f\n", t, 0.2 * s,
                  q.w(), q.x(), q.y(), q.z());
    demo += line;
  }
  const auto fit =
      run("dmp fit " + write("pose.csv", demo) + " -o " + path("cdmp.json") + " --json");
  ASSERT_EQ(fit.status, 0) << fit.err;
  const auto jf = nlohmann::json::parse(fit.out);
  EXPECT_EQ(jf["format"], "skillsynth-cartesian-dmp-1");
  EXPECT_EQ(jf["orientation_weights"].size(), 3U);
  EXPECT_LT(jf["reproduction_max_position_error"].get<double>(), 0.005);   // ours: 3.1 mm
  EXPECT_LT(jf["reproduction_max_angle_error_rad"].get<double>(), 0.005);  // ours: 0.0022
  // A new goal: 0.5 rad about z further, run for three execution times.
  const Eigen::Quaterniond g =
      Eigen::Quaterniond(Eigen::AngleAxisd(1.5, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);
  std::snprintf(line, sizeof line, "0.3,0.1,0.3,%.12f,%.12f,%.12f,%.12f", g.w(), g.x(), g.y(),
                g.z());
  const auto roll = run("dmp rollout " + path("cdmp.json") + " -o " + path("pose_out.csv") +
                        " --goal " + line + " --duration 1 --json");
  ASSERT_EQ(roll.status, 0) << roll.err;
  const auto jr = nlohmann::json::parse(roll.out);
  EXPECT_EQ(jr["samples"], 101);
  EXPECT_LT(jr["final_angle_error_rad"].get<double>(), 0.005);  // ours: 0.0011
  EXPECT_LT(jr["final_position_error"].get<double>(), 1e-3);    // ours: 3e-5
  std::ifstream in(path("pose_out.csv"));
  std::string comment;
  std::string header;
  std::getline(in, comment);
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,z,qw,qx,qy,qz");
  // A quaternion that is not of unit norm is refused with its line.
  const auto bad = run("dmp fit " +
                       write("bad_pose.csv",
                             "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n"
                             "0.1,0,0,0,1,0.5,0,0\n0.2,0,0,0,1,0,0,0\n") +
                       " -o " + path("bad.json"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad_pose.csv:3"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(path("bad.json")));
}

TEST_F(CliTest, HelpOnEveryLearningCommand) {
  const auto parent = run("dmp --help");
  EXPECT_EQ(parent.status, 0);
  EXPECT_NE(parent.out.find("rollout"), std::string::npos);
  for (const char* c :
       {"dtw --help", "dmp fit --help", "dmp rollout --help", "embody --help", "learn --help"}) {
    const auto r = run(c);
    EXPECT_EQ(r.status, 0) << c;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << c;
  }
}

TEST_F(CliTest, EmbodyACsvSegmentOnUr5AndRefuseAnUnreachableOne) {
  // A 30 cm arc sampled at 30 Hz, position only: the tool keeps pointing down.
  std::string seg = "t,x,y,z\n";
  for (int i = 0; i <= 30; ++i) {
    const double a = i / 30.0;
    seg += std::to_string(a) + "," + std::to_string(0.3 * a) + "," +
           std::to_string(0.1 * std::sin(M_PI * a)) + ",0\n";
  }
  const std::string root = skillsynth::test::sourceDir();
  const auto r =
      run("embody " + write("seg.csv", seg) + " --robot " + root + "/config/ur5.yaml -o " +
          path("joints.csv") + " --json --plot " + path("embody.png"));
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["ok"].get<bool>());
  {
    std::ifstream png(path("embody.png"), std::ios::binary);
    char magic[4] = {};
    png.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  }
  EXPECT_EQ(j["reachable"], 31);
  EXPECT_EQ(j["samples"], 31);
  std::ifstream in(path("joints.csv"));
  std::string line;
  while (std::getline(in, line) && line.rfind('#', 0) == 0) {
  }
  EXPECT_EQ(line,
            "t,shoulder_pan_rad,shoulder_lift_rad,elbow_rad,wrist_1_rad,"
            "wrist_2_rad,wrist_3_rad");
  // 12 m long: no offset makes it reachable; reported, nothing written.
  std::string far = "t,x,y,z\n";
  for (int i = 0; i <= 10; ++i) {
    far += std::to_string(0.1 * i) + "," + std::to_string(1.2 * i) + ",0,0\n";
  }
  const auto f = run("embody " + write("far.csv", far) + " --robot " + root +
                     "/config/ur5.yaml -o " + path("far_joints.csv") + " --json");
  EXPECT_EQ(f.status, 1) << f.err;
  const auto jf = nlohmann::json::parse(f.out);
  EXPECT_FALSE(jf["ok"].get<bool>());
  EXPECT_NE(jf["failures"][0].get<std::string>().find("unreachable"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("far_joints.csv")));
  const auto bad = run("embody " + write("bad.csv", "t,x,y\n0,1,2\n") + " --robot " + root +
                       "/config/ur5.yaml -o " + path("b.csv"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.csv:1"), std::string::npos) << bad.err;
}

TEST_F(CliTest, LearnOneLabelledSegmentOntoTwoRobots) {
  const std::string root = skillsynth::test::sourceDir();
  const fs::path data = dir_ / "demos";
  fs::create_directories(data);
  fs::copy_file(root + "/tests/data/pick_and_place_mocap/subject1_run1.tsv", data / "run1.tsv");
  std::ofstream(data / "run1_manually_segmented.json")
      << R"([{"start index": 690, "end index": 797, "label": "approach_forward"}])";
  const auto r = run("learn " + data.string() + " --robots ur5,ur10 --config-dir " + root +
                     "/config -o " + path("out") + " --json --plot");
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["segments"], 1);
  // Exit 0 only when every segment reached every robot.
  EXPECT_EQ(r.status, j["robots"]["ur5"]["transferred"] == 1 ? 0 : 1);
  // The UR5 follows this segment only with its elbow a little faster than
  // 3.14 rad/s (docs/learning.md): the report counts the reason.
  EXPECT_EQ(j["robots"]["ur5"]["total"], 1);
  EXPECT_EQ(j["robots"]["ur5"]["transferred"].get<int>() +
                j["robots"]["ur5"]["failure_reasons"].value("velocity", 0),
            1);
  EXPECT_EQ(j["robots"]["ur10"]["transferred"], 1);
  // The DMP's tool path, and the mapping's, stay within a centimetre
  // (average DTW) of the demonstration placed in the robot's frame.
  EXPECT_LT(j["robots"]["ur10"]["mean_average_dtw_m"].get<double>(), 0.01);
  EXPECT_LT(j["robots"]["ur10"]["mean_average_dtw_mapping_m"].get<double>(), 0.01);
  EXPECT_GT(j["robots"]["ur10"]["mapping_ms_median"].get<double>(), 0.0);
  EXPECT_EQ(j["transferred_to_all_robots"].get<int>(),
            j["robots"]["ur5"]["transferred"].get<int>());
  for (const char* robot : {"ur5", "ur10"}) {
    const auto png = path(std::string("out/") + robot + "_workspace.png");
    std::ifstream in(png, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
  }
  EXPECT_TRUE(fs::exists(path("out/report.json")));
  EXPECT_TRUE(fs::exists(path("out/run1_0_ur10_joints.csv")));
  EXPECT_TRUE(fs::exists(path("out/run1_0_ur10_dmp.json")));
}

TEST_F(CliTest, LearnRefusesBadInputWithExit2BeforeAnyMapping) {
  const std::string root = skillsynth::test::sourceDir();
  const std::string config = " --config-dir " + root + "/config -o " + path("out");
  const fs::path data = copyShippedRun();
  const auto free = run("learn " + data.string() + " --free offset,shear" + config);
  EXPECT_EQ(free.status, 2);
  EXPECT_EQ(free.err,
            "skillsynth learn: --free: unknown parameter 'shear' (offset, rotation, scale)\n");
  const auto missing = run("learn " + path("nowhere") + config);
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, "skillsynth learn: " + path("nowhere") + ": not a directory\n");
  fs::create_directories(dir_ / "empty");
  const auto empty = run("learn " + path("empty") + config);
  EXPECT_EQ(empty.status, 2);
  EXPECT_EQ(empty.err, "skillsynth learn: " + path("empty") + ": no .tsv recordings\n");
  const auto robots = run("learn " + data.string() + " --robots ," + config);
  EXPECT_EQ(robots.status, 2);
  EXPECT_EQ(robots.err, "skillsynth learn: --robots: no robot named\n");
  EXPECT_FALSE(fs::exists(path("out")));  // refused before the output folder is made
}

TEST_F(CliTest, LearnSkipsARunWithoutSegmentationAndCountsATooShortSegment) {
  const std::string root = skillsynth::test::sourceDir();
  const fs::path data = dir_ / "demos";
  fs::create_directories(data);
  const std::string shipped = root + "/tests/data/pick_and_place_mocap/subject1_run1.tsv";
  fs::copy_file(shipped, data / "a.tsv");
  fs::copy_file(shipped, data / "b.tsv");  // no b_manually_segmented.json
  std::ofstream(data / "a_manually_segmented.json")
      << R"([{"start index": 700, "end index": 701, "label": "tiny"}])";
  const auto r = run("learn " + data.string() + " --robots ur10 --config-dir " + root +
                     "/config -o " + path("out"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find((data / "b.tsv").string() +
                       ": no b_manually_segmented.json, skipped (learn takes the manual "
                       "segmentation;"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("1 segments from 1 recordings onto 1 robots"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("learn: 1 segments, report in " + path("out/report.json") +
                       "; transferred to all 1 robots: 0\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("    too short: 1 segments\n"), std::string::npos) << r.out;
  std::ifstream in(path("out/report.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["per_segment"][0]["failures"],
            nlohmann::json::parse(R"(["too short: fewer than 4 samples"])"));
  EXPECT_EQ(j["robots"]["ur10"]["failure_reasons"]["too short"], 1);
  EXPECT_EQ(j["robots"]["ur10"]["transferred"], 0);
}

TEST_F(CliTest, SegmentGivesTheReferenceBordersInFrameNumbers) {
  const fs::path data = copyShippedRun();
  const std::string tsv = (data / "subject1_run1.tsv").string();
  const auto r = run("segment " + tsv + " -o " + path("seg.json") + " --score --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The Python reference (seed 0) on this run: samples 0 13 48 79 137 164 204
  // 245 at 20 Hz, i.e. frames 690 + 3 i.
  EXPECT_EQ(j["change_point_frames"],
            nlohmann::json::parse("[690, 729, 834, 927, 1101, 1182, 1302, 1425]"));
  EXPECT_EQ(j["segments"].size(), 7U);
  EXPECT_EQ(j["segments"][1]["start index"], 729);
  EXPECT_EQ(j["segments"][1]["end index"], 834);
  // Manual borders 690 734 797 ... 1427 as samples: 0 15 36 ... 246 -> 245.
  EXPECT_EQ(j["manual_change_point_samples"][1], 15);
  EXPECT_EQ(j["manual_change_point_samples"].back(), 245);
  EXPECT_EQ(j["score"]["all"]["manual"], 13);
  EXPECT_EQ(j["score"]["all"]["detected"], 8);
  std::ifstream in(path("seg.json"));
  EXPECT_EQ(nlohmann::json::parse(in)["change_point_frames"], j["change_point_frames"]);
  EXPECT_NE(r.err.find("246/246"), std::string::npos);  // progress on standard error

  const auto m = run("segment " + tsv + " --method minima --json");
  ASSERT_EQ(m.status, 0) << m.err;
  const auto jm = nlohmann::json::parse(m.out);
  EXPECT_EQ(jm["method"], "minima");
  EXPECT_EQ(jm["change_point_frames"][0], 690);
  EXPECT_EQ(jm["change_point_frames"].back(), 1425);
}

TEST_F(CliTest, SegmentOfSeveralFilesPrintsEachAndTheSummedScore) {
  const fs::path data = copyShippedRun();
  copyShippedRun("b");
  const std::string a = (data / "subject1_run1.tsv").string();
  const std::string b = (data / "b.tsv").string();
  const auto r = run("segment " + a + " " + b + " --method minima --score");
  ASSERT_EQ(r.status, 0) << r.err;
  // The same recording twice: each line as one file's, and totals of twice
  // 8 of 10 borders matching 8 of 13 manual ones (interior 6/8 and 6/11).
  const std::string borders =
      ": minima, 9 segments, borders at frames 690 816 954 1029 1095 1185 1293 1323 1350 1425 (";
  const std::string vs =
      "  vs manual within 3 samples: precision 0.80 recall 0.62 (interior 0.75 0.55)\n";
  EXPECT_EQ(r.out.rfind(a + borders, 0), 0U) << r.out;
  EXPECT_NE(r.out.find(" s)\n" + vs + b + borders), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" s)\n" + vs + "2 files, "), std::string::npos) << r.out;
  const std::string summary =
      " s; all borders: precision 0.800 recall 0.615; interior: precision 0.750 recall 0.545\n";
  EXPECT_EQ(r.out.substr(r.out.size() - summary.size()), summary) << r.out;

  const auto j = run("segment " + a + " " + b + " --method minima --score --json --tolerance 0");
  ASSERT_EQ(j.status, 0) << j.err;
  const auto out = nlohmann::json::parse(j.out);
  ASSERT_EQ(out["runs"].size(), 2U);
  EXPECT_EQ(out["runs"][1]["source"], b);
  EXPECT_EQ(out["score"]["tolerance_samples"], 0);
  EXPECT_EQ(out["score"]["all"]["detected"], 20);
  EXPECT_EQ(out["score"]["all"]["manual"], 26);
  EXPECT_EQ(out["score"]["all"]["matched"],
            out["runs"][0]["score"]["all"]["matched"].get<int>() * 2);
}

TEST_F(CliTest, SegmentRefusesBadInputWithExit2) {
  const std::string root = skillsynth::test::sourceDir();
  const std::string tsv = root + "/tests/data/pick_and_place_mocap/subject1_run1.tsv";
  EXPECT_EQ(run("segment --help").status, 0);
  const auto method = run("segment " + tsv + " --method kmeans");
  EXPECT_EQ(method.status, 2);
  EXPECT_NE(method.err.find("vmci or minima"), std::string::npos) << method.err;
  const auto marker = run("segment " + tsv + " --marker Nose --json");
  EXPECT_EQ(marker.status, 2);
  EXPECT_TRUE(marker.out.empty());
  EXPECT_NE(marker.err.find("no marker 'Nose'"), std::string::npos) << marker.err;
  const std::string bad = write("bad.tsv",
                                "FREQUENCY\t60\nMARKER_NAMES\tHand top\n"
                                "Frame\tTime\tHand top X\tHand top Y\tHand top Z\n"
                                "1\t0\t1\t2\t3\n2\t0.1\t1\t2\n");
  const auto rows = run("segment " + bad + " -o " + path("out.json"));
  EXPECT_EQ(rows.status, 2);
  EXPECT_NE(rows.err.find("bad.tsv:5:"), std::string::npos) << rows.err;
  EXPECT_FALSE(fs::exists(path("out.json")));
  const auto score = run("segment " + bad + " --score");  // no manual file beside it
  EXPECT_EQ(score.status, 2);
  const std::string lone = path("lone.tsv");
  fs::copy_file(tsv, lone);
  const auto unscored = run("segment " + lone + " --score -q");
  EXPECT_EQ(unscored.status, 2);
  EXPECT_TRUE(unscored.out.empty());
  EXPECT_NE(unscored.err.find(lone + ": --score needs " + path("lone_manually_segmented.json")),
            std::string::npos)
      << unscored.err;
  EXPECT_EQ(run("segment " + tsv + " " + tsv + " -o " + path("two.json")).status, 2);
}

TEST_F(CliTest, SegmentPlotWritesAPng) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "gnuplot not installed";
  }
  const std::string root = skillsynth::test::sourceDir();
  const auto r = run("segment " + root + "/tests/data/pick_and_place_mocap/subject1_run1.tsv" +
                     " -q --plot " + path("seg.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream png(path("seg.png"), std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(fs::file_size(path("seg.png")), 20000U);
}

TEST_F(CliTest, ClassifyLabelsSegmentsByTheNearestManualOne) {
  const fs::path data = copyShippedRun();
  const std::string tsv = (data / "subject1_run1.tsv").string();
  // A manual segment labels itself at distance 0; another is labelled too.
  write("segs.json", R"({"source": ")" + tsv +
                         R"(", "segments": [{"start index": 820, "end index": 912},
                                            {"start index": 700, "end index": 790}]})");
  const auto r = run("classify --train " + data.string() + " --segments " + path("segs.json") +
                     " -o " + path("labels.json") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["training_examples"], 6);
  ASSERT_EQ(j["segments"].size(), 2U);
  EXPECT_EQ(j["segments"][0]["label"], "move_obj_table");
  EXPECT_DOUBLE_EQ(j["segments"][0]["distance_m"].get<double>(), 0.0);
  EXPECT_EQ(j["segments"][1]["label"], "approach_forward");  // 690..797 is nearest
  EXPECT_EQ(j["segments"][1]["nearest"]["start index"], 690);
  std::ifstream in(path("labels.json"));
  EXPECT_EQ(nlohmann::json::parse(in)["segments"].size(), 2U);

  // What `segment -o` writes is what classify reads.
  ASSERT_EQ(run("segment " + tsv + " -q -o " + path("auto.json")).status, 0);
  const auto a = run("classify --train " + tsv + " --segments " + path("auto.json") + " --json");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(nlohmann::json::parse(a.out)["segments"].size(), 7U);

  // A segment outside the recording's frames, and bad usage.
  write("outside.json",
        R"({"source": ")" + tsv + R"(", "segments": [{"start index": 5, "end index": 90}]})");
  const auto o = run("classify --train " + tsv + " --segments " + path("outside.json"));
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("no frame 5"), std::string::npos) << o.err;
  EXPECT_EQ(run("classify --train " + tsv).status, 2);
  EXPECT_EQ(run("classify --cv " + data.string() + " --segments " + path("segs.json")).status, 2);
  EXPECT_EQ(run("classify --help").status, 0);
}

TEST_F(CliTest, ClassifyCrossValidationTable) {
  // The shipped run twice (two "subjects" doing the same): with one example
  // per class to train on, the other copy is always its nearest neighbour.
  const fs::path data = copyShippedRun("a");
  (void)copyShippedRun("b");
  const auto r = run("classify --cv " + data.string() + " --repetitions 10 --max-k 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["examples"], 12);
  ASSERT_EQ(j["table"].size(), 3U);
  EXPECT_EQ(j["table"][0]["k"], 1);
  EXPECT_EQ(j["table"][0]["classes"], 6);  // the six whole movements of the run
  EXPECT_EQ(j["table"][0]["tested_per_repetition"], 6);
  EXPECT_DOUBLE_EQ(j["table"][0]["accuracy"].get<double>(), 1.0);
  EXPECT_EQ(j["table"][1]["classes"], 0);  // two examples per class: none left at k = 2
  EXPECT_TRUE(j["table"][1]["accuracy"].is_null());
  EXPECT_NE(r.err.find("3/3"), std::string::npos);  // progress
}

}  // namespace
