#include "skillsynth/host/physics/swap_plot.hpp"

#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "skillsynth/host/gnuplot_png.hpp"

namespace skillsynth::host::physics {

namespace fs = std::filesystem;

std::string writeSpeedupPlotFiles(const std::vector<SpeedupPoint>& points, const std::string& title,
                                  const std::string& data_dir, const std::string& png_path) {
  const fs::path dir{data_dir};
  std::ostringstream data;
  data << "# alpha swaps_per_minute clean_fraction\n";
  for (const SpeedupPoint& p : points) {
    data << p.alpha << ' ' << p.swaps_per_minute << ' ' << p.clean_fraction << '\n';
  }
  const std::string data_path = (dir / "speedup.dat").string();
  writeGnuplotFile(data_path, data.str());
  std::ostringstream s;
  s << "set terminal pngcairo size 900,560 font 'sans,11'\n"
    << "set output " << gnuplotQuoted(png_path) << "\n"
    << "set title " << gnuplotQuoted(title) << " noenhanced\n"
    << "set xlabel 'speed-up alpha'\n"
    << "set ylabel 'swaps per minute (mean over the runs)'\n"
    << "set y2label 'clean runs (fraction)'\n"
    << "set yrange [0:*]\nset y2range [0:1.05]\nset ytics nomirror\nset y2tics 0,0.2,1\n"
    << "set grid\nset key top left\n"
    << "plot " << gnuplotQuoted(data_path)
    << " using 1:2 with linespoints lw 2 pt 7 title 'swaps/min', \\\n     "
    << gnuplotQuoted(data_path)
    << " using 1:3 axes x1y2 with linespoints lw 1 dt 2 pt 5 title 'clean runs'\n"
    << "set output\n";
  std::string script = s.str();  // not const: returned by move
  writeGnuplotFile((dir / "plot.gp").string(), script);
  return script;
}

void plotSpeedup(const std::vector<SpeedupPoint>& points, const std::string& title,
                 const std::string& png_path) {
  if (points.empty()) {
    throw std::invalid_argument("no speed-up conditions to plot");
  }
  drawGnuplotPng(
      [&](const std::string& data_dir, const std::string& png_output) {
        (void)writeSpeedupPlotFiles(points, title, data_dir, png_output);
        return (fs::path(data_dir) / "plot.gp").string();
      },
      png_path);
}

}  // namespace skillsynth::host::physics
