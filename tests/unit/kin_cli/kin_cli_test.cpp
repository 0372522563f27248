// `skillsynth ik` and `skillsynth calibrate` run as processes: the exit codes
// (0 ok, 1 unreachable, 2 bad input), the messages naming the argument, file or
// line, the JSON on standard output and the files written.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/kinematics/pose.hpp"
#include "skillsynth/host/kinematics/robot_ik.hpp"
#include "test_dirs.hpp"

namespace kin = skillsynth::host::kinematics;
namespace fs = std::filesystem;

namespace {

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class KinCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("kin_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs `skillsynth <args>` with a time bound (a hung command fails the test
  /// instead of the suite's timeout); arguments are passed to the shell as is.
  CliRun run(const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    const std::string command = "timeout 120 " + std::string(skillsynth::test::hostProgram()) +
                                " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }

  fs::path dir_;
};

std::string joined(const std::vector<double>& v) {
  std::ostringstream s;
  s << std::setprecision(17);
  for (std::size_t i = 0; i < v.size(); ++i) {
    s << (i ? "," : "") << v[i];
  }
  return s.str();
}

/// x,y,z,rx,ry,rz of a pose, full precision.
std::vector<double> poseValues(const kin::Pose& pose) {
  const Eigen::Vector3d p = pose.translation();
  const Eigen::Vector3d r = kin::rotationVector(pose.linear());
  return {p.x(), p.y(), p.z(), r.x(), r.y(), r.z()};
}

Eigen::VectorXd toEigen(const nlohmann::json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

TEST_F(KinCliTest, Ur5EverySolutionReproducesTheTarget) {
  const kin::RobotKinematics robot = kin::loadRobotKinematics("config/ur5.yaml");
  kin::JointVector q(6);
  q << 0.3, -1.2, 1.4, -1.7, -1.5, 0.4;
  const kin::Pose target = robot.chain.forward(q);
  const CliRun r =
      run("ik --robot config/ur5.yaml --target " + joined(poseValues(target)) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("reachable").get<bool>());
  ASSERT_EQ(j.at("joints").size(), 6U);
  // A generic UR5 pose has 8 solutions; limits of +-2 pi keep all of them.
  ASSERT_EQ(j.at("solutions_rad").size(), 8U);
  std::vector<nlohmann::json> all = j.at("solutions_rad").get<std::vector<nlohmann::json>>();
  all.push_back(j.at("q_rad"));
  for (const auto& s : all) {
    const kin::Pose reached = robot.chain.forward(kin::JointVector(toEigen(s)));
    // Printed with default JSON precision (17 significant digits): near-exact.
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-9) << s.dump();
    EXPECT_LT(kin::rotationDistance(reached.linear(), target.linear()), 1e-9) << s.dump();
  }
}

TEST_F(KinCliTest, Ur5UnreachableTargetExitsOne) {
  const CliRun r = run("ik --robot config/ur5.yaml --target 3,0,0.3,3.1416,0,0 --json");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("reachable").get<bool>());
  EXPECT_GT(j.at("position_error_m").get<double>(), 1.0);  // UR5 reach is 0.85 m
}

TEST_F(KinCliTest, MalformedTargetExitsTwoNamingTheArgument) {
  const CliRun r = run("ik --robot config/ur5.yaml --target 0.4,abc,0.3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--target"), std::string::npos) << r.err;
  const CliRun short_target = run("ik --robot config/ur5.yaml --target 0.4,0.1");
  EXPECT_EQ(short_target.exit_code, 2);
  EXPECT_NE(short_target.err.find("--target"), std::string::npos) << short_target.err;
}

TEST_F(KinCliTest, MissingRobotFileExitsTwoNamingTheFile) {
  const std::string missing = (dir_ / "no_such_robot.yaml").string();
  const CliRun r = run("ik --robot " + missing + " --target 0.4,0.1,0.3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
}

TEST_F(KinCliTest, GifuIndexFingerRoundTrip) {
  const kin::RobotKinematics robot = kin::loadRobotKinematics("config/gifu_hand.yaml");
  const kin::GifuHandKinematics& hand = robot.hand;
  const Eigen::Vector3d q_true =
      hand.finger.lower_rad + 0.4 * (hand.finger.upper_rad - hand.finger.lower_rad);
  const kin::RobotIk ik(robot, "index");
  const Eigen::Vector3d tip = ik.forward(Eigen::VectorXd(q_true)).translation();
  const CliRun r = run("ik --robot config/gifu_hand.yaml --finger index --target " +
                       joined({tip.x(), tip.y(), tip.z()}) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("finger").get<std::string>(), "index");
  const Eigen::VectorXd q = toEigen(j.at("q_rad"));
  ASSERT_EQ(q.size(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(q[i], hand.finger.lower_rad[i] - 1e-9);
    EXPECT_LE(q[i], hand.finger.upper_rad[i] + 1e-9);
  }
  EXPECT_LT((ik.forward(q).translation() - tip).norm(), 1e-6);
}

TEST_F(KinCliTest, TrajectoryWritesARecordingCsv) {
  const kin::RobotKinematics robot = kin::loadRobotKinematics("config/ur5.yaml");
  std::ostringstream csv;
  csv << std::setprecision(17) << "t,x,y,z,rx,ry,rz\n";
  std::vector<kin::Pose> targets;
  for (int i = 0; i < 5; ++i) {
    kin::JointVector q(6);
    q << 0.3 + 0.02 * i, -1.2, 1.4 - 0.03 * i, -1.7, -1.5, 0.4;
    targets.push_back(robot.chain.forward(q));
    csv << 0.01 * i << "," << joined(poseValues(targets.back())) << "\n";
  }
  const fs::path in = write("targets.csv", csv.str());
  const fs::path out = dir_ / "joints.csv";
  const CliRun r =
      run("ik --robot config/ur5.yaml --targets " + in.string() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream file(out);
  ASSERT_TRUE(file.good());
  std::string line;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::stringstream s(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(s, cell, ',')) {
      cells.push_back(cell);
    }
    if (header.empty()) {
      header = cells;
    } else {
      std::vector<double> values;
      for (const auto& c : cells) {
        values.push_back(std::stod(c));
      }
      rows.push_back(values);
    }
  }
  ASSERT_EQ(header.size(), 7U);
  EXPECT_EQ(header[0], "t");
  for (std::size_t k = 1; k < header.size(); ++k) {
    EXPECT_TRUE(header[k].size() > 4 && header[k].ends_with("_rad")) << header[k];
  }
  ASSERT_EQ(rows.size(), 5U);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 7U);
    EXPECT_NEAR(rows[i][0], 0.01 * static_cast<double>(i), 1e-12);
    kin::JointVector q(6);
    for (int k = 0; k < 6; ++k) {
      q[k] = rows[i][static_cast<std::size_t>(k) + 1];
    }
    // The CSV carries fewer digits than JSON: micrometre level.
    EXPECT_LT((robot.chain.forward(q).translation() - targets[i].translation()).norm(), 1e-5);
  }
}

TEST_F(KinCliTest, TrajectoryBadRowExitsTwoNamingTheLineAndWritesNothing) {
  const fs::path in = write("targets.csv",
                            "t,x,y,z,rx,ry,rz\n"
                            "0,0.4,0.1,0.3,3.1416,0,0\n"
                            "0.01,0.4,oops,0.3,3.1416,0,0\n");
  const fs::path out = dir_ / "joints.csv";
  const CliRun r =
      run("ik --robot config/ur5.yaml --targets " + in.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(in.string() + ":3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

/// [g 1] = [h 1] M with a rotation, a scale per axis (affine) and an offset, mm.
Eigen::Matrix4d knownM() {
  Eigen::Matrix3d a =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  a.col(0) *= 1.2;
  a.col(2) *= 0.9;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = a.transpose();  // row vectors: g = h A^T
  m.block<1, 3>(3, 0) = Eigen::RowVector3d(15.0, -7.5, 40.0);
  m(3, 3) = 1.0;
  return m;
}

Eigen::RowVector3d mapPoint(const Eigen::Matrix4d& m, const Eigen::RowVector3d& h) {
  Eigen::RowVector4d h1;
  h1 << h, 1.0;
  return (h1 * m).head<3>();
}

TEST_F(KinCliTest, CalibrateRecoversAKnownMap) {
  const Eigen::Matrix4d m = knownM();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-80.0, 80.0);
  std::ostringstream pairs;
  pairs << std::setprecision(17) << "hx,hy,hz,gx,gy,gz\n";
  for (int i = 0; i < 16; ++i) {
    const Eigen::RowVector3d h(coord(rng), coord(rng), coord(rng));
    const Eigen::RowVector3d g = mapPoint(m, h);
    pairs << h.x() << "," << h.y() << "," << h.z() << "," << g.x() << "," << g.y() << "," << g.z()
          << "\n";
  }
  const fs::path pairs_csv = write("pairs.csv", pairs.str());
  const fs::path yaml = dir_ / "calib.yaml";
  const CliRun fit =
      run("calibrate --pairs " + pairs_csv.string() + " -o " + yaml.string() + " --json");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_LT(nlohmann::json::parse(fit.out).at("rms_mm").get<double>(), 1e-9);
  ASSERT_TRUE(fs::exists(yaml));

  // Fresh points (not the fitted ones), mapped by the written file.
  const std::vector<Eigen::RowVector3d> probes{
      {0.0, 0.0, 0.0}, {100.0, 0.0, 0.0}, {0.0, -50.0, 25.0}, {-30.0, 60.0, 90.0}};
  std::ostringstream points;
  points << "hx,hy,hz\n";
  for (const auto& h : probes) {
    points << h.x() << "," << h.y() << "," << h.z() << "\n";
  }
  const fs::path points_csv = write("points.csv", points.str());
  const CliRun apply =
      run("calibrate --apply " + yaml.string() + " --points " + points_csv.string() + " --json");
  ASSERT_EQ(apply.exit_code, 0) << apply.err;
  const nlohmann::json g = nlohmann::json::parse(apply.out).at("g_m");
  ASSERT_EQ(g.size(), probes.size());
  for (std::size_t i = 0; i < probes.size(); ++i) {
    const Eigen::RowVector3d expected = mapPoint(m, probes[i]);
    for (int k = 0; k < 3; ++k) {
      // The YAML holds M to about 1e-9 relative: well under a micrometre.
      EXPECT_NEAR(g[i][static_cast<std::size_t>(k)].get<double>(), expected[k] * 1e-3, 1e-9) << i;
    }
  }
}

// Issue 9: the natural pipeline, mocap points (mm, with t) -> calibrate
// --apply -> ik --targets, in one unit. Before, --apply wrote mm under
// gx,gy,gz and ik read metres from x,y,z: every target was unreachable.
TEST_F(KinCliTest, CalibrateApplyFeedsIkTargetsDirectly) {
  const kin::RobotKinematics robot = kin::loadRobotKinematics("config/gifu_hand.yaml");
  const kin::GifuHandKinematics& hand = robot.hand;
  const kin::RobotIk ik(robot, "index");
  // M: a pure translation by (12, -30, 7) mm, fitted from exact pairs.
  const Eigen::RowVector3d shift(12.0, -30.0, 7.0);
  std::ostringstream pairs;
  pairs << std::setprecision(17) << "hx,hy,hz,gx,gy,gz\n";
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-80.0, 80.0);
  for (int i = 0; i < 16; ++i) {
    const Eigen::RowVector3d h(coord(rng), coord(rng), coord(rng));
    const Eigen::RowVector3d g = h + shift;
    pairs << h.x() << "," << h.y() << "," << h.z() << "," << g.x() << "," << g.y() << "," << g.z()
          << "\n";
  }
  const fs::path yaml = dir_ / "calib.yaml";
  ASSERT_EQ(
      run("calibrate --pairs " + write("pairs.csv", pairs.str()).string() + " -o " + yaml.string())
          .exit_code,
      0);
  // Three fingertip positions the index finger reaches, as mocap saw them (mm).
  std::ostringstream points;
  points << std::setprecision(17) << "t,hx,hy,hz\n";
  std::vector<Eigen::Vector3d> tips_m;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d q =
        hand.finger.lower_rad + (0.3 + 0.1 * i) * (hand.finger.upper_rad - hand.finger.lower_rad);
    tips_m.push_back(ik.forward(Eigen::VectorXd(q)).translation());
    const Eigen::RowVector3d h = tips_m.back().transpose() * 1e3 - shift;
    points << 0.1 * i << "," << h.x() << "," << h.y() << "," << h.z() << "\n";
  }
  const fs::path targets = dir_ / "targets.csv";
  ASSERT_EQ(run("calibrate --apply " + yaml.string() + " --points " +
                write("points.csv", points.str()).string() + " -o " + targets.string())
                .exit_code,
            0);
  std::ifstream in(targets);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,hx_mm,hy_mm,hz_mm,x_m,y_m,z_m");
  const fs::path joints = dir_ / "joints.csv";
  const CliRun r = run("ik --robot config/gifu_hand.yaml --finger index --targets " +
                       targets.string() + " -o " + joints.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
}

TEST_F(KinCliTest, CalibrateRefusesACoplanarSet) {
  const Eigen::Matrix4d m = knownM();
  std::ostringstream pairs;
  pairs << std::setprecision(17) << "hx,hy,hz,gx,gy,gz\n";
  for (int i = 0; i < 8; ++i) {
    const Eigen::RowVector3d h(10.0 * i, 7.0 * (i % 3), 5.0);  // all on z = 5
    const Eigen::RowVector3d g = mapPoint(m, h);
    pairs << h.x() << "," << h.y() << "," << h.z() << "," << g.x() << "," << g.y() << "," << g.z()
          << "\n";
  }
  const fs::path pairs_csv = write("pairs.csv", pairs.str());
  const fs::path yaml = dir_ / "calib.yaml";
  const CliRun r = run("calibrate --pairs " + pairs_csv.string() + " -o " + yaml.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("coplanar"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(pairs_csv.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(yaml));
}

TEST_F(KinCliTest, HelpListsTheOptions) {
  const CliRun ik = run("ik --help");
  EXPECT_EQ(ik.exit_code, 0) << ik.err;
  for (const char* option : {"--robot", "--finger", "--target", "--targets", "--seed", "--json"}) {
    EXPECT_NE(ik.out.find(option), std::string::npos) << option;
  }
  const CliRun calibrate = run("calibrate --help");
  EXPECT_EQ(calibrate.exit_code, 0) << calibrate.err;
  for (const char* option :
       {"--pairs", "--apply", "--points", "--model", "--output", "--capture", "--tip", "--base",
        "--listen", "--postures", "--pairs-out", "--auto", "--no-robot", "--still-mm",
        "--still-frames", "--timeout", "--max-residual-mm"}) {
    EXPECT_NE(calibrate.out.find(option), std::string::npos) << option;
  }
  const CliRun op = run("mocap-operator --help");
  EXPECT_EQ(op.exit_code, 0) << op.err;
  for (const char* option : {"--to", "--true-rotation-deg", "--true-offset-mm", "--true-scale",
                             "--truth-out", "--occlude", "--wander-mm", "--domain"}) {
    EXPECT_NE(op.out.find(option), std::string::npos) << option;
  }
}

TEST_F(KinCliTest, CalibrateTakesOneModeAndTipOnlyWithCapture) {
  const CliRun none = run("calibrate -o x.yaml");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("give one of --pairs FILE.csv, --capture or --apply calib.yaml"),
            std::string::npos)
      << none.err;
  const CliRun both = run("calibrate --capture --pairs p.csv -o x.yaml");
  EXPECT_EQ(both.exit_code, 2);
  const CliRun tip = run("calibrate --pairs p.csv --tip index=5 -o x.yaml");
  EXPECT_EQ(tip.exit_code, 2);
  EXPECT_NE(tip.err.find("--tip belongs to --capture"), std::string::npos) << tip.err;
}

}  // namespace

namespace {

// A target that teleports between two samples needs every joint to swing
// round: no branch follows it within --max-joint-step, so ik says where and
// exits 1; a bound that allows the swing accepts it.
TEST_F(KinCliTest, TrajectoryBranchJumpExitsOneNamingTheLine) {
  const kin::RobotKinematics robot = kin::loadRobotKinematics("config/ur5.yaml");
  std::ostringstream csv;
  csv << std::setprecision(17) << "t,x,y,z,rx,ry,rz\n";
  for (int i = 0; i < 4; ++i) {
    kin::JointVector q(6);
    const double far = i >= 2 ? 2.0 : 0.0;  // samples 3 and 4 on the other side
    q << 0.3 + 0.02 * i + far, -1.2, 1.4, -1.7, -1.5, 0.4;
    csv << 0.01 * i << "," << joined(poseValues(robot.chain.forward(q))) << "\n";
  }
  const fs::path in = write("targets.csv", csv.str());
  const fs::path out = dir_ / "joints.csv";
  const CliRun r = run("ik --robot config/ur5.yaml --targets " + in.string() + " -o " +
                       out.string() + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["branch_jumps"], 1);
  EXPECT_EQ(j["jump_lines"][0], 4);  // header is line 1, the third sample line 4
  EXPECT_NEAR(j["max_joint_step_rad"].get<double>(), 2.0 + 0.02, 1e-6);
  EXPECT_NE(r.err.find("targets.csv:4"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));  // written anyway, like unreachable samples

  const CliRun allowed = run("ik --robot config/ur5.yaml --targets " + in.string() + " -o " +
                             out.string() + " --max-joint-step 2.5");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  const CliRun bad = run("ik --robot config/ur5.yaml --targets " + in.string() + " -o " +
                         out.string() + " --max-joint-step -1");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
}

}  // namespace
