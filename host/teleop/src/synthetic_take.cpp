#include "skillsynth/host/teleop/synthetic_take.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include "skillsynth/host/kinematics/robot_ik.hpp"

namespace skillsynth::host::teleop {
namespace {

std::string capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') {
    s[0] = static_cast<char>(s[0] - 'a' + 'A');
  }
  return s;
}

/// Joint k of a finger at time t: a slow sine inside the middle half of its
/// range, each joint at its own frequency and phase.
double jointAt(double lo, double hi, std::size_t finger, std::size_t k, double t) {
  const double mid = 0.5 * (lo + hi);
  const double amp = 0.25 * (hi - lo);
  const double hz = 0.15 + 0.05 * static_cast<double>(k) + 0.03 * static_cast<double>(finger);
  return mid + amp * std::sin(2.0 * M_PI * hz * t + 0.7 * static_cast<double>(finger + k));
}

}  // namespace

SyntheticTake makeSyntheticTake(const kinematics::RobotKinematics& robot,
                                const SyntheticTakeOptions& options) {
  std::vector<std::unique_ptr<kinematics::RobotIk>> parts;
  SyntheticTake take;
  take.markers = {"Hand top", "Hand right", "Hand left"};
  take.truth.comments.push_back(
      "synthetic: the joint motion behind skillsynth mocap-synth's fingertip markers");
  for (const std::string& f : options.fingers) {
    parts.push_back(std::make_unique<kinematics::RobotIk>(robot, f));
    take.markers.push_back(capitalised(f));
    for (const std::string& j : parts.back()->jointNames()) {
      take.truth.columns.push_back(columnName(j, AngleUnit::kRad));
    }
  }
  const auto n = static_cast<Eigen::Index>(std::llround(options.duration_s * options.rate_hz)) + 1;
  take.truth.values.resize(n, static_cast<Eigen::Index>(take.truth.columns.size()));

  std::ostringstream out;
  out << "NO_OF_FRAMES\t" << n << "\nNO_OF_CAMERAS\t0\nNO_OF_MARKERS\t" << take.markers.size()
      << "\nFREQUENCY\t" << options.rate_hz << "\nNO_OF_ANALOG\t0\nANALOG_FREQUENCY\t0\n"
      << "DESCRIPTION\tsynthetic (skillsynth mocap-synth): fingertips from the robot's forward "
         "kinematics, identity calibration\nDATA_INCLUDED\t3D\nMARKER_NAMES";
  for (const auto& m : take.markers) {
    out << "\t" << m;
  }
  out << "\nFrame\tTime";
  for (const auto& m : take.markers) {
    out << "\t" << m << " X\t" << m << " Y\t" << m << " Z";
  }
  out << "\n" << std::fixed;
  std::ostringstream csv;
  csv << "# synthetic (skillsynth mocap-synth): fingertips in the hand frame, mm\nt";
  for (std::size_t m = 3; m < take.markers.size(); ++m) {
    csv << "," << take.markers[m] << "_x_mm," << take.markers[m] << "_y_mm," << take.markers[m]
        << "_z_mm";
  }
  csv << "\n" << std::fixed;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / options.rate_hz;
    take.truth.t_s.push_back(t);
    // The hand: drifting in a 60 x 40 mm ellipse, turning +-0.3 rad about
    // the vertical and tilted 0.2 rad about x.
    const Eigen::Vector3d origin(300.0 + 60.0 * std::sin(2 * M_PI * 0.1 * t),
                                 200.0 + 40.0 * std::cos(2 * M_PI * 0.1 * t),
                                 100.0 + 10.0 * std::sin(2 * M_PI * 0.07 * t));
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(0.3 * std::sin(2 * M_PI * 0.05 * t), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const auto world = [&](const Eigen::Vector3d& h_mm) {
      return Eigen::Vector3d(origin + r * h_mm);
    };
    std::vector<Eigen::Vector3d> points{world({0, 0, 0}), world({80.0, 0, 0}),
                                        world({20.0, 60.0, 0})};
    Eigen::Index col = 0;
    for (std::size_t p = 0; p < parts.size(); ++p) {
      const kinematics::RobotIk& ik = *parts[p];
      Eigen::VectorXd q(ik.dof());
      // Inside the IK's own joint ranges (the description's kinematics).
      const bool thumb = options.fingers[p] == "thumb";
      const Eigen::VectorXd lo = thumb ? Eigen::VectorXd(robot.hand.thumb.lower())
                                       : Eigen::VectorXd(robot.hand.finger.lower_rad);
      const Eigen::VectorXd hi = thumb ? Eigen::VectorXd(robot.hand.thumb.upper())
                                       : Eigen::VectorXd(robot.hand.finger.upper_rad);
      for (int k = 0; k < ik.dof(); ++k) {
        q[k] = jointAt(lo[k], hi[k], p, static_cast<std::size_t>(k), t);
      }
      take.truth.values.row(i).segment(col, ik.dof()) = q.transpose();
      col += ik.dof();
      const Eigen::Vector3d tip_mm = ik.forward(q).translation() * 1e3;
      points.push_back(world(tip_mm));
      if (p == 0) {
        csv << std::setprecision(9) << t;
      }
      csv << std::setprecision(3) << "," << tip_mm.x() << "," << tip_mm.y() << "," << tip_mm.z();
    }
    csv << "\n";
    out << std::setprecision(0) << i + 1 << "\t" << std::setprecision(5) << t;
    out << std::setprecision(3);
    for (const auto& pt : points) {
      out << "\t" << pt.x() << "\t" << pt.y() << "\t" << pt.z();
    }
    out << "\n";
  }
  take.tsv = out.str();
  take.fingertips_csv = csv.str();
  return take;
}

}  // namespace skillsynth::host::teleop
