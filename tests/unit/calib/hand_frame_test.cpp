#include "skillsynth/host/calib/hand_frame.hpp"

#include <gtest/gtest.h>

namespace skillsynth::host::calib {
namespace {

TEST(HandFrame, OrthonormalFrameFromThreeMarkers) {
  const Eigen::Vector3d o(100, 50, 20);
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  // Markers at 80 mm along x and at (30, 40) in the x-y plane of the true frame;
  // the second is deliberately not on the y axis.
  const Eigen::Isometry3d frame = handFrameFromMarkers(o, o + r * Eigen::Vector3d(80, 0, 0),
                                                       o + r * Eigen::Vector3d(30, 40, 0));
  EXPECT_LT((frame.linear() - r).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((frame.translation() - o).norm(), 1e-12);
  const Eigen::Vector3d tip_world = o + r * Eigen::Vector3d(150, -10, -25);
  EXPECT_LT((toHandFrame(frame, tip_world) - Eigen::Vector3d(150, -10, -25)).norm(), 1e-9);
}

TEST(HandFrame, CollinearOrRepeatedMarkersAreRefused) {
  const Eigen::Vector3d o(0, 0, 0);
  EXPECT_THROW((void)handFrameFromMarkers(o, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)),
               std::invalid_argument);
  EXPECT_THROW((void)handFrameFromMarkers(o, o, Eigen::Vector3d(0, 1, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace skillsynth::host::calib
