#include "skillsynth/host/learn/segmentation_plot.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "skillsynth/host/gnuplot_png.hpp"

namespace skillsynth::host::learn {
namespace {

namespace fs = std::filesystem;

void writeOrThrow(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) {
    throw std::runtime_error(path.string() + ": cannot write plot data");
  }
}

/// One vertical line per border, in both panels (graph coordinates in y).
void borders(std::ostringstream& s, const Demonstration& d, const std::vector<int>& samples,
             const char* style, int& tag) {
  for (const int i : samples) {
    const double t = d.t_s[static_cast<std::size_t>(i)] - d.t_s.front();
    s << "set arrow " << ++tag << " from " << t << ", graph 0 to " << t << ", graph 1 nohead "
      << style << "\n";
  }
}

}  // namespace

std::string writeSegmentationPlotFiles(const Demonstration& d, const Segmentation& seg,
                                       const std::vector<int>& manual_samples,
                                       const std::string& title, const std::string& data_dir,
                                       const std::string& png_output) {
  const fs::path dir{data_dir};
  std::ostringstream data;
  data.precision(10);
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    data << d.t_s[static_cast<std::size_t>(i)] - d.t_s.front() << ' ' << d.speed_m_s(i) << ' '
         << d.position_m(i, 0) << ' ' << d.position_m(i, 1) << ' ' << d.position_m(i, 2) << '\n';
  }
  writeOrThrow(dir / "demo.dat", data.str());
  std::ostringstream s;
  s << "set terminal pngcairo size 1400,800 noenhanced font 'sans,10'\n"
    << "set output " << gnuplotQuoted(png_output) << "\n"
    << "set multiplot layout 2,1 title " << gnuplotQuoted(title) << "\n"
    << "set grid\nset key outside right top\nset xlabel 'time [s]'\n"
    << "cd " << gnuplotQuoted(dir.string()) << "\n";
  int tag = 0;
  borders(s, d, seg.change_samples, "lw 2 lc rgb '#d62728'", tag);
  borders(s, d, manual_samples, "dt 2 lw 2 lc rgb '#2ca02c'", tag);
  // Keys for the two kinds of border (lines with no data inside the range).
  const std::string keys =
      ", NaN with lines lw 2 lc rgb '#d62728' title " +
      gnuplotQuoted(std::string(segmentationMethodName(seg.method)) + " borders") +
      (manual_samples.empty()
           ? std::string()
           : ", NaN with lines dt 2 lw 2 lc rgb '#2ca02c' title 'manual borders'");
  s << "set title " << gnuplotQuoted(d.marker + ": speed") << "\nset ylabel 'speed [m/s]'\n"
    << "plot 'demo.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'speed'" << keys << "\n"
    << "set title " << gnuplotQuoted(d.marker + ": position") << "\nset ylabel 'position [m]'\n"
    << "plot 'demo.dat' using 1:3 with lines lw 1.5 title 'x', "
    << "'demo.dat' using 1:4 with lines lw 1.5 title 'y', "
    << "'demo.dat' using 1:5 with lines lw 1.5 title 'z'" << keys << "\n"
    << "unset multiplot\nset output\n";
  writeOrThrow(dir / "plot.gp", s.str());
  return s.str();
}

void plotSegmentation(const Demonstration& d, const Segmentation& seg,
                      const std::vector<int>& manual_samples, const std::string& title,
                      const std::string& png_path) {
  drawGnuplotPng(
      [&](const std::string& data_dir, const std::string& png_output) {
        (void)writeSegmentationPlotFiles(d, seg, manual_samples, title, data_dir, png_output);
        return (fs::path(data_dir) / "plot.gp").string();
      },
      png_path);
}

}  // namespace skillsynth::host::learn
