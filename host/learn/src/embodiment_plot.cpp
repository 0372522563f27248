#include "skillsynth/host/learn/embodiment_plot.hpp"

#include <filesystem>
#include <sstream>

#include "skillsynth/host/gnuplot_png.hpp"
#include "skillsynth/host/learn/capsule_model.hpp"

namespace skillsynth::host::learn {
namespace {

namespace fs = std::filesystem;

/// Rows as "x y z" lines; a block ends with two blank lines, so that gnuplot
/// draws every block as its own line and never joins two of them.
void writeBlock(std::ostringstream& s, const Eigen::MatrixXd& xyz) {
  for (Eigen::Index i = 0; i < xyz.rows(); ++i) {
    s << xyz(i, 0) << ' ' << xyz(i, 1) << ' ' << xyz(i, 2) << '\n';
  }
  s << "\n\n";
}

/// The arm at q: base, every DH frame origin, the tool point.
Eigen::MatrixXd armPolyline(const EmbodimentTarget& target, const Eigen::VectorXd& q) {
  const kinematics::JointVector qj = q;
  const auto frames = chainFrames(target.kinematics.chain, qj);
  Eigen::MatrixXd pts(static_cast<Eigen::Index>(frames.size()) + 1, 3);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    pts.row(static_cast<Eigen::Index>(i)) = frames[i].translation().transpose();
  }
  pts.row(pts.rows() - 1) = target.kinematics.chain.forward(qj).translation().transpose();
  return pts;
}

/// Equal scales on the three axes from the extent of the plotted points.
void equalRanges(std::ostringstream& s, const std::vector<const Eigen::MatrixXd*>& sets) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto* m : sets) {
    if (m->rows() > 0) {
      lo = lo.cwiseMin(m->colwise().minCoeff().transpose());
      hi = hi.cwiseMax(m->colwise().maxCoeff().transpose());
    }
  }
  if (!(hi.x() >= lo.x())) {
    lo.setConstant(-1.0);
    hi.setConstant(1.0);
  }
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  const double half = 0.55 * std::max((hi - lo).maxCoeff(), 0.1);
  const char axes[] = {'x', 'y', 'z'};
  for (int k = 0; k < 3; ++k) {
    s << "set " << axes[k] << "range [" << mid[k] - half << ":" << mid[k] + half << "]\n";
  }
}

std::string header(const std::string& png_output, const std::string& title, const fs::path& dir,
                   int rows, int cols) {
  std::ostringstream s;
  s << "set terminal pngcairo size 1500,700 noenhanced font 'sans,10'\n"
    << "set output " << gnuplotQuoted(png_output) << "\n"
    << "set multiplot layout " << rows << "," << cols << " title " << gnuplotQuoted(title) << "\n"
    << "set grid\nset ticslevel 0\nset key inside top left vertical\n"
    << "cd " << gnuplotQuoted(dir.string()) << "\n";
  return s.str();
}

}  // namespace

std::string writeEmbodimentPlotFiles(const EmbodimentResult& r, const EmbodimentTarget& target,
                                     const std::string& title, const std::string& data_dir,
                                     const std::string& png_output) {
  const fs::path dir{data_dir};
  const Eigen::MatrixXd mapped = positions(r.mapped);
  std::ostringstream paths;
  paths.precision(8);
  writeBlock(paths, mapped);
  writeBlock(paths, r.achieved_m);
  Eigen::MatrixXd arms(0, 3);
  std::ostringstream arm;
  arm.precision(8);
  if (r.q_rad.rows() > 0) {
    const Eigen::MatrixXd first = armPolyline(target, r.q_rad.row(0).transpose());
    const Eigen::MatrixXd last = armPolyline(target, r.q_rad.bottomRows(1).transpose());
    writeBlock(arm, first);
    writeBlock(arm, last);
    arms.resize(first.rows() + last.rows(), 3);
    arms << first, last;
  }
  writeGnuplotFile((dir / "paths.dat").string(), paths.str());
  writeGnuplotFile((dir / "arm.dat").string(), arm.str());
  std::ostringstream joints;
  joints.precision(8);
  for (Eigen::Index i = 0; i < r.q_rad.rows(); ++i) {
    joints << r.mapped.t_s[static_cast<std::size_t>(i)] - r.mapped.t_s.front();
    for (Eigen::Index j = 0; j < r.q_rad.cols(); ++j) {
      joints << ' ' << r.q_rad(i, j);
    }
    joints << '\n';
  }
  writeGnuplotFile((dir / "joints.dat").string(), joints.str());

  const char* tool_colour = r.ok() ? "#2ca02c" : "#d62728";
  std::ostringstream s;
  s << header(png_output, title, dir, 1, 3);
  equalRanges(s, {&mapped, &r.achieved_m, &arms});
  s << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]'\n"
    << "set view 60, 30\nset view equal xyz\nset title 'workspace'\n"
    << "splot 'paths.dat' index 0 using 1:2:3 with lines dt 2 lw 2 lc rgb '#1f77b4' title "
       "'mapped demonstration', "
    << "'' index 1 using 1:2:3 with lines lw 2 lc rgb '" << tool_colour << "' title "
    << gnuplotQuoted(r.ok() ? "tool path (transferred)" : "tool path (failed)") << ", "
    << "'arm.dat' index 0 using 1:2:3 with linespoints lw 3 pt 7 ps 0.8 lc rgb '#7f7f7f' title "
       "'arm, first sample', "
    << "'' index 1 using 1:2:3 with linespoints lw 3 pt 7 ps 0.8 lc rgb '#404040' title "
       "'arm, last sample'\n"
    << "set view map\nset title 'from above (x-y)'\nset size ratio -1\n"
    << "plot 'paths.dat' index 0 using 1:2 with lines dt 2 lw 2 lc rgb '#1f77b4' notitle, "
    << "'' index 1 using 1:2 with lines lw 2 lc rgb '" << tool_colour << "' notitle, "
    << "'arm.dat' index 0 using 1:2 with linespoints lw 3 pt 7 ps 0.8 lc rgb '#7f7f7f' notitle, "
    << "'' index 1 using 1:2 with linespoints lw 3 pt 7 ps 0.8 lc rgb '#404040' notitle\n"
    << "set size noratio\nset autoscale xy\nset title 'joints'\n"
    << "set xlabel 'time [s]'\nset ylabel 'angle [rad]'\nset key inside top right vertical\n";
  s << "plot ";
  for (int j = 0; j < target.dof(); ++j) {
    s << (j > 0 ? ", " : "") << "'joints.dat' using 1:" << j + 2 << " with lines lw 1.5 title "
      << gnuplotQuoted(target.joint_names[static_cast<std::size_t>(j)]);
  }
  s << "\nunset multiplot\nset output\n";
  writeGnuplotFile((dir / "plot.gp").string(), s.str());
  return s.str();
}

void plotEmbodiment(const EmbodimentResult& r, const EmbodimentTarget& target,
                    const std::string& title, const std::string& png_path) {
  drawGnuplotPng(
      [&](const std::string& data_dir, const std::string& png_output) {
        (void)writeEmbodimentPlotFiles(r, target, title, data_dir, png_output);
        return (fs::path(data_dir) / "plot.gp").string();
      },
      png_path);
}

std::string writeWorkspacePlotFiles(const EmbodimentTarget& target,
                                    const std::vector<WorkspacePath>& paths,
                                    const std::string& title, const std::string& data_dir,
                                    const std::string& png_output) {
  const fs::path dir{data_dir};
  std::ostringstream ok;
  std::ostringstream failed;
  ok.precision(7);
  failed.precision(7);
  int n_ok = 0;
  int n_failed = 0;
  std::vector<const Eigen::MatrixXd*> extent;
  for (const auto& p : paths) {
    writeBlock(p.transferred ? ok : failed, p.path_m);
    ++(p.transferred ? n_ok : n_failed);
    extent.push_back(&p.path_m);
  }
  const TrajectoryIk ik(target, 0);
  const Eigen::MatrixXd arm = armPolyline(target, ik.defaultSeed());
  extent.push_back(&arm);
  std::ostringstream arm_text;
  arm_text.precision(7);
  writeBlock(arm_text, arm);
  // gnuplot refuses an empty file: a lone NaN point stands in.
  writeGnuplotFile((dir / "ok.dat").string(), n_ok > 0 ? ok.str() : "NaN NaN NaN\n");
  writeGnuplotFile((dir / "failed.dat").string(), n_failed > 0 ? failed.str() : "NaN NaN NaN\n");
  writeGnuplotFile((dir / "arm.dat").string(), arm_text.str());
  const std::string ok_title = "transferred (" + std::to_string(n_ok) + ", tool path)";
  const std::string failed_title = "failed (" + std::to_string(n_failed) + ", mapped path)";
  std::ostringstream s;
  s << header(png_output, title, dir, 1, 2);
  equalRanges(s, extent);
  s << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]'\n"
    << "set view 60, 30\nset view equal xyz\nset title 'workspace'\n"
    << "splot 'failed.dat' using 1:2:3 with lines lw 1 lc rgb '#d62728' title "
    << gnuplotQuoted(failed_title)
    << ", 'ok.dat' using 1:2:3 with lines lw 1 lc rgb '#2ca02c' title " << gnuplotQuoted(ok_title)
    << ", 'arm.dat' using 1:2:3 with linespoints lw 3 pt 7 ps 0.8 lc rgb '#404040' title "
       "'arm, neutral posture'\n"
    << "set view map\nset title 'from above (x-y)'\nset size ratio -1\n"
    << "plot 'failed.dat' using 1:2 with lines lw 1 lc rgb '#d62728' notitle, "
    << "'ok.dat' using 1:2 with lines lw 1 lc rgb '#2ca02c' notitle, "
    << "'arm.dat' using 1:2 with linespoints lw 3 pt 7 ps 0.8 lc rgb '#404040' notitle\n"
    << "unset multiplot\nset output\n";
  writeGnuplotFile((dir / "plot.gp").string(), s.str());
  return s.str();
}

void plotWorkspace(const EmbodimentTarget& target, const std::vector<WorkspacePath>& paths,
                   const std::string& title, const std::string& png_path) {
  drawGnuplotPng(
      [&](const std::string& data_dir, const std::string& png_output) {
        (void)writeWorkspacePlotFiles(target, paths, title, data_dir, png_output);
        return (fs::path(data_dir) / "plot.gp").string();
      },
      png_path);
}

}  // namespace skillsynth::host::learn
