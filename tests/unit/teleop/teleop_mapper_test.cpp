// The teleoperation map on a synthetic take whose fingertips come from the
// robot's own forward kinematics (identity calibration): the joints it finds
// are the motion behind the markers, and each stream fault gets its defined
// reaction and counter, with a finite output throughout.

#include "skillsynth/host/teleop/teleop_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>

#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/hal/robot_config_loader.hpp"
#include "skillsynth/host/kinematics/kinematics_config.hpp"
#include "skillsynth/host/teleop/marker_take.hpp"
#include "skillsynth/host/teleop/synthetic_take.hpp"

namespace skillsynth::host::teleop {
namespace {

constexpr double kRate = 30.0;

struct Rig {
  kinematics::RobotKinematics robot = kinematics::loadRobotKinematics("config/gifu_hand.yaml");
  hal::RobotConfig hal = hal::loadRobotConfig("config/gifu_hand.yaml");
  SyntheticTake synth;
  MarkerTake take;
  std::vector<std::string> names;
  std::vector<JointLimit> limits;

  Rig() {
    SyntheticTakeOptions o;
    o.duration_s = 4.0;
    o.rate_hz = kRate;
    synth = makeSyntheticTake(robot, o);
    const std::string path =
        (std::filesystem::temp_directory_path() / "teleop_mapper_test_take.tsv").string();
    base::writeFileAtomically(path, synth.tsv);
    take = readMarkerTake(path);
    for (const auto& a : hal.actuators) {
      names.push_back(a.name);
      limits.push_back(
          {a.limits.position_min_rad, a.limits.position_max_rad, a.limits.velocity_max_rad_s});
    }
  }
  /// Column of joint `name` in the truth recording.
  [[nodiscard]] Eigen::Index truthColumn(const std::string& name) const {
    for (std::size_t c = 0; c < synth.truth.columns.size(); ++c) {
      if (synth.truth.columns[c] == name + "_rad") {
        return static_cast<Eigen::Index>(c);
      }
    }
    return -1;
  }
  [[nodiscard]] std::size_t jointIndex(const std::string& name) const {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  }
  /// A mapper starting at the truth's first posture (no ramp-in).
  [[nodiscard]] std::unique_ptr<TeleopMapper> mapper(FingerFaultPolicy policy = {}) const {
    TeleopMapConfig c;
    c.base_ids = {1, 2, 3};  // Hand top, Hand right, Hand left
    c.fingers = {{"thumb", 4}, {"index", 5}, {"middle", 6}};
    c.policy = policy;
    std::vector<double> start(names.size(), 0.0);
    for (std::size_t j = 0; j < names.size(); ++j) {
      const Eigen::Index col = truthColumn(names[j]);
      if (col >= 0) {
        start[j] = synth.truth.values(0, col);
      }
    }
    return std::make_unique<TeleopMapper>(robot, c, names, limits, start);
  }
};

const Rig& rig() {
  static const Rig r;
  return r;
}

using Edit = std::function<void(std::size_t frame, MarkerPacket&)>;

/// Runs the take through `m`, editing packets; calls `check` after each frame.
void run(TeleopMapper& m, const Edit& edit,
         const std::function<void(std::size_t, const std::vector<double>&)>& check) {
  for (std::size_t k = 0; k < rig().take.frameCount(); ++k) {
    MarkerPacket p = rig().take.packetOf(k);
    if (edit) {
      edit(k, p);
    }
    const auto& q = m.onFrame(p, 1.0 / kRate);
    for (const double v : q) {
      ASSERT_TRUE(std::isfinite(v)) << "frame " << k;
    }
    check(k, q);
  }
}

/// How far (mm) the fingertip of `finger` at the mapper's posture is from
/// where the truth puts it. Fingertips, not joints: where the tip is near the
/// abduction axis (a curled finger) a micrometre of marker rounding is
/// milliradians of abduction, and both postures are right.
double tipErrorMm(std::size_t k, const std::vector<double>& q, const std::string& finger) {
  static const kinematics::RobotIk index(rig().robot, "index");
  static const kinematics::RobotIk middle(rig().robot, "middle");
  static const kinematics::RobotIk thumb(rig().robot, "thumb");
  const kinematics::RobotIk& ik = finger == "index" ? index : finger == "middle" ? middle : thumb;
  Eigen::VectorXd qm(ik.dof());
  Eigen::VectorXd truth(ik.dof());
  for (int i = 0; i < ik.dof(); ++i) {
    const std::string& name = ik.jointNames()[static_cast<std::size_t>(i)];
    qm[i] = q[rig().jointIndex(name)];
    truth[i] = rig().synth.truth.values(static_cast<Eigen::Index>(k), rig().truthColumn(name));
  }
  return (ik.forward(qm).translation() - ik.forward(truth).translation()).norm() * 1e3;
}

TEST(TeleopMapper, RecoversTheJointMotionBehindTheMarkers) {
  auto m = rig().mapper();
  double worst_mm = 0.0;
  double worst_flexion_rad = 0.0;
  run(*m, {}, [&](std::size_t k, const std::vector<double>& q) {
    for (const char* f : {"thumb", "index", "middle"}) {
      worst_mm = std::max(worst_mm, tipErrorMm(k, q, f));
    }
    for (const char* j : {"index_prox", "index_mid", "middle_prox", "middle_mid"}) {
      worst_flexion_rad = std::max(
          worst_flexion_rad,
          std::abs(q[rig().jointIndex(j)] -
                   rig().synth.truth.values(static_cast<Eigen::Index>(k), rig().truthColumn(j))));
    }
  });
  // Markers are written to 0.001 mm and sent as float.
  EXPECT_LT(worst_mm, 0.01);
  EXPECT_LT(worst_flexion_rad, 1e-3);
  const TeleopCounters& c = m->counters();
  EXPECT_EQ(c.frames, rig().take.frameCount());
  EXPECT_EQ(c.tip_occluded + c.jumps + c.unreachable + c.held + c.extrapolated, 0U);
}

TEST(TeleopMapper, AStartPastAJointStopIsSentWithinTheLimits) {
  // A measured start with an untracked joint 0.01 rad below its stop (the
  // simulated hand's ring finger resting on it) and a tracked one above.
  TeleopMapConfig c;
  c.base_ids = {1, 2, 3};
  c.fingers = {{"index", 5}};
  std::vector<double> start(rig().names.size(), 0.0);
  const std::size_t ring = rig().jointIndex("ring_prox");
  const std::size_t index = rig().jointIndex("index_prox");
  ASSERT_LT(ring, start.size());
  start[ring] = rig().limits[ring].min_rad - 0.01;
  start[index] = rig().limits[index].max_rad + 0.01;
  TeleopMapper m(rig().robot, c, rig().names, rig().limits, start);
  const auto& q = m.onFrame(rig().take.packetOf(0), 1.0 / kRate);
  EXPECT_DOUBLE_EQ(q[ring], rig().limits[ring].min_rad);
  EXPECT_LE(q[index], rig().limits[index].max_rad);
  for (std::size_t j = 0; j < q.size(); ++j) {
    EXPECT_GE(q[j], rig().limits[j].min_rad) << rig().names[j];
    EXPECT_LE(q[j], rig().limits[j].max_rad) << rig().names[j];
  }
}

TEST(TeleopMapper, AnOccludedFingertipExtrapolatesNFramesThenHolds) {
  FingerFaultPolicy policy;
  policy.extrapolate_frames = 3;
  auto m = rig().mapper(policy);
  std::vector<double> at_hold;
  run(
      *m,
      [](std::size_t k, MarkerPacket& p) {
        if (k >= 30 && k < 40) {
          p.markers[4].x_mm = p.markers[4].y_mm = p.markers[4].z_mm = NAN;  // Index
        }
      },
      [&](std::size_t k, const std::vector<double>& q) {
        if (k == 33) {
          at_hold = q;
        }
        if (k > 33 && k < 40) {  // held: the index joints do not move
          for (const char* j : {"index_abd", "index_prox", "index_mid"}) {
            EXPECT_EQ(q[rig().jointIndex(j)], at_hold[rig().jointIndex(j)]) << k << " " << j;
          }
        }
        if (k < 30 || k >= 42) {  // tracking again within two frames
          EXPECT_LT(tipErrorMm(k, q, "index"), 0.01) << "frame " << k;
        }
        EXPECT_LT(tipErrorMm(k, q, "middle"), 0.01) << "frame " << k;  // unaffected
      });
  const TeleopCounters& c = m->counters();
  EXPECT_EQ(c.tip_occluded, 10U);
  EXPECT_EQ(c.extrapolated, 3U);
  EXPECT_EQ(c.held, 7U);
}

TEST(TeleopMapper, AJumpBeyondTheBoundIsRefusedAndAConfirmedOneRelocks) {
  FingerFaultPolicy policy;
  policy.jump_mm = 20.0;
  policy.reach_tolerance_mm = 1e6;  // this test is about the jump alone
  auto m = rig().mapper(policy);
  run(
      *m,
      [](std::size_t k, MarkerPacket& p) {
        if (k == 50) {
          p.markers[5].x_mm += 80.0F;  // Middle: one glitch (a reflection)
        }
      },
      [&](std::size_t k, const std::vector<double>& q) {
        if (k != 50) {
          EXPECT_LT(tipErrorMm(k, q, "middle"), 0.01) << "frame " << k;
        }
      });
  EXPECT_EQ(m->counters().jumps, 1U);
  EXPECT_EQ(m->counters().relocks, 0U);
  EXPECT_EQ(m->counters().extrapolated, 1U);

  // The marker really moved (re-attached 50 mm further): refused once, then
  // confirmed by the next frame and followed.
  auto moved = rig().mapper(policy);
  run(
      *moved,
      [](std::size_t k, MarkerPacket& p) {
        if (k >= 60) {
          p.markers[5].z_mm -= 50.0F;
        }
      },
      [](std::size_t, const std::vector<double>&) {});
  EXPECT_EQ(moved->counters().jumps, 1U);
  EXPECT_EQ(moved->counters().relocks, 1U);
}

TEST(TeleopMapper, AnUnreachableTargetHoldsTheFingerWithAFiniteOutput) {
  FingerFaultPolicy policy;
  policy.jump_mm = 1e6;
  auto m = rig().mapper(policy);
  run(
      *m,
      [](std::size_t k, MarkerPacket& p) {
        if (k >= 70 && k < 80) {
          p.markers[4].x_mm += 1000.0F;  // a metre beyond the finger
        }
      },
      [&](std::size_t k, const std::vector<double>& q) {
        if (k >= 80 + 2) {
          EXPECT_LT(tipErrorMm(k, q, "index"), 0.01) << "frame " << k;
        }
      });
  EXPECT_EQ(m->counters().unreachable, 10U);
  EXPECT_EQ(m->counters().extrapolated, 3U);
  EXPECT_EQ(m->counters().held, 7U);
}

TEST(TeleopMapper, LostBaseMarkersOrAllNanCoastEveryFinger) {
  auto m = rig().mapper();
  run(
      *m,
      [](std::size_t k, MarkerPacket& p) {
        if (k == 20) {
          p.markers[0].x_mm = NAN;  // Hand top: no hand frame
        }
        if (k == 21) {
          for (auto& mk : p.markers) {
            mk.x_mm = mk.y_mm = mk.z_mm = NAN;
          }
        }
        if (k == 22) {
          p.markers.clear();  // an empty frame
        }
      },
      [](std::size_t, const std::vector<double>&) {});
  const TeleopCounters& c = m->counters();
  EXPECT_EQ(c.base_occluded, 3U);
  EXPECT_EQ(c.tip_occluded, 9U);  // three fingers, three frames
  EXPECT_EQ(c.extrapolated, 9U);
  EXPECT_EQ(c.non_finite, 0U);
  // A frame that never came: the same reaction.
  const auto& q = m->onMissingFrame(1.0 / kRate);
  for (const double v : q) {
    EXPECT_TRUE(std::isfinite(v));
  }
  EXPECT_EQ(m->counters().extrapolated, 12U);
}

TEST(TeleopMapper, ACsvOfFingertipsInTheHandFrameNeedsNoBaseMarkers) {
  // The same take as fingertip positions in the hand frame (mocap-synth
  // --fingertips-csv), mapped with --base none: the same joints.
  const std::string path =
      (std::filesystem::temp_directory_path() / "teleop_mapper_test_tips.csv").string();
  base::writeFileAtomically(path, rig().synth.fingertips_csv);
  const MarkerTake tips = readMarkerTake(path);
  ASSERT_EQ(tips.names, (std::vector<std::string>{"Thumb", "Index", "Middle"}));
  ASSERT_EQ(tips.frameCount(), rig().take.frameCount());
  EXPECT_NEAR(tips.frequency_hz, kRate, 1e-6);
  TeleopMapConfig c;  // base_ids 0: none
  c.fingers = {{"thumb", 1}, {"index", 2}, {"middle", 3}};
  std::vector<double> start(rig().names.size(), 0.0);
  for (std::size_t j = 0; j < start.size(); ++j) {
    const Eigen::Index col = rig().truthColumn(rig().names[j]);
    if (col >= 0) {
      start[j] = rig().synth.truth.values(0, col);
    }
  }
  TeleopMapper m(rig().robot, c, rig().names, rig().limits, start);
  double worst_mm = 0.0;
  for (std::size_t k = 0; k < tips.frameCount(); ++k) {
    const auto& q = m.onFrame(tips.packetOf(k), 1.0 / kRate);
    for (const char* f : {"thumb", "index", "middle"}) {
      worst_mm = std::max(worst_mm, tipErrorMm(k, q, f));
    }
  }
  EXPECT_LT(worst_mm, 0.01);
  EXPECT_EQ(m.counters().base_occluded, 0U);
  EXPECT_EQ(m.counters().tip_occluded + m.counters().unreachable, 0U);
}

}  // namespace
}  // namespace skillsynth::host::teleop
