#include "skillsynth/host/traj/csv_figure.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "skillsynth/host/calib/numeric_csv.hpp"
#include "skillsynth/host/gnuplot_png.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/recording.hpp"
#include "skillsynth/host/traj/kicks.hpp"
#include "skillsynth/host/traj/trajectory_plot.hpp"

namespace skillsynth::host::traj {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The header's column names (first line that is neither blank nor a comment).
std::vector<std::string> headerOf(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(path + ": cannot open");
  }
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') {
      continue;
    }
    std::vector<std::string> names;
    std::stringstream fields(line);
    std::string name;
    while (std::getline(fields, name, ',')) {
      const auto nb = name.find_first_not_of(" \t\r");
      const auto ne = name.find_last_not_of(" \t\r");
      names.push_back(nb == std::string::npos ? "" : name.substr(nb, ne - nb + 1));
    }
    return names;
  }
  throw InputError(path + ": no header row (an empty file?)");
}

bool isMonitorHeader(const std::vector<std::string>& header) {
  const bool has_state = std::find(header.begin(), header.end(), "state") != header.end();
  return has_state && std::any_of(header.begin(), header.end(),
                                  [](const std::string& c) { return endsWith(c, "_pos_rad"); });
}

CsvFigureData readRecordingFigure(const std::string& path) {
  const Recording rec = readRecording(path);
  CsvFigureData d;
  d.kind = CsvFigureKind::kRecording;
  for (const std::string& c : rec.columns) {
    d.joints.push_back(jointName(c));
  }
  d.t_s = rec.t_s;
  d.desired_deg = valuesRad(rec) * kDegPerRad;
  return d;
}

CsvFigureData readMonitorFigure(const std::string& path) {
  const calib::NumericCsv csv = calib::readNumericCsv(path);
  CsvFigureData d;
  d.kind = CsvFigureKind::kMonitor;
  for (const std::string& c : csv.columns) {
    if (endsWith(c, "_pos_rad")) {
      d.joints.push_back(c.substr(0, c.size() - 8));
    }
  }
  const int t_col = csv.require("t");
  const int state_col = csv.require("state");
  const Eigen::Index rows = csv.values.rows();
  const auto n = static_cast<Eigen::Index>(d.joints.size());
  d.desired_deg.resize(rows, n);
  d.measured_deg.resize(rows, n);
  d.command_a.resize(rows, n);
  d.current_a.resize(rows, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const std::string& name = d.joints[static_cast<std::size_t>(j)];
    d.measured_deg.col(j) = csv.values.col(csv.require(name + "_pos_rad")) * kDegPerRad;
    d.desired_deg.col(j) = csv.values.col(csv.require(name + "_ref_rad")) * kDegPerRad;
    d.command_a.col(j) = csv.values.col(csv.require(name + "_cmd_a"));
    d.current_a.col(j) = csv.values.col(csv.require(name + "_cur_a"));
  }
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double t = csv.values(r, t_col);
    if (!d.t_s.empty() && !(t > d.t_s.back())) {
      throw InputError(locate(path, csv.lines[static_cast<std::size_t>(r)],
                              "t must increase from one sample to the next"));
    }
    d.t_s.push_back(t);
    d.state.push_back(static_cast<int>(csv.values(r, state_col)));
  }
  return d;
}

/// Keeps rows [first, last) of every series.
void keepRows(CsvFigureData& d, Eigen::Index first, Eigen::Index last) {
  const Eigen::Index count = last - first;
  const auto cut = [&](Eigen::MatrixXd& m) {
    if (m.size() > 0) {
      m = m.middleRows(first, count).eval();
    }
  };
  cut(d.desired_deg);
  cut(d.measured_deg);
  cut(d.command_a);
  cut(d.current_a);
  d.t_s = std::vector<double>(d.t_s.begin() + first, d.t_s.begin() + last);
  if (!d.state.empty()) {
    d.state = std::vector<int>(d.state.begin() + first, d.state.begin() + last);
  }
}

double medianInterval(const std::vector<double>& t) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < t.size(); ++i) {
    dt.push_back(t[i] - t[i - 1]);
  }
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

constexpr std::array<const char*, 6> kColors = {"#1f77b4", "#d62728", "#2ca02c",
                                                "#9467bd", "#ff7f0e", "#8c564b"};

}  // namespace

CsvFigureData readCsvFigure(const std::string& path, const CsvFigureOptions& options) {
  if (!(options.from_s >= 0.0) || !(options.to_s >= 0.0) ||
      (options.to_s > 0.0 && !(options.to_s > options.from_s))) {
    throw InputError("--from/--to: need 0 <= from < to (s), got " + std::to_string(options.from_s) +
                     " and " + std::to_string(options.to_s));
  }
  CsvFigureData d =
      isMonitorHeader(headerOf(path)) ? readMonitorFigure(path) : readRecordingFigure(path);
  d.source = path;
  if (d.joints.empty()) {
    throw InputError(path + ": no joint columns to draw");
  }
  const auto begin = std::lower_bound(d.t_s.begin(), d.t_s.end(), options.from_s);
  const auto end =
      options.to_s > 0.0 ? std::upper_bound(d.t_s.begin(), d.t_s.end(), options.to_s) : d.t_s.end();
  if (end - begin < 2) {
    throw InputError(
        path + ": fewer than two samples to draw between t = " + std::to_string(options.from_s) +
        " s and " + (options.to_s > 0.0 ? std::to_string(options.to_s) + " s" : "the end"));
  }
  keepRows(d, begin - d.t_s.begin(), end - d.t_s.begin());
  const double t0 = d.t_s.front();
  for (double& t : d.t_s) {
    t -= t0;
  }
  if (options.kick_threshold_deg > 0.0) {
    KickDetection detection;
    detection.threshold_rad = options.kick_threshold_deg / kDegPerRad;
    detection.rate_hz = 1.0 / medianInterval(d.t_s);
    detection.cycle_rate_hz = options.kick_cycle_rate_hz;
    for (const Kick& k : detectKicks(d.desired_deg / kDegPerRad, detection)) {
      d.kicks.push_back(
          {k.joint, d.t_s[static_cast<std::size_t>(k.sample)], d.desired_deg(k.sample, k.joint)});
    }
  }
  return d;
}

std::string writeCsvFigureFiles(const CsvFigureData& d, const std::string& title,
                                const StateNamer& state_name, const std::string& data_dir,
                                const std::string& png_path) {
  const fs::path dir{data_dir};
  const bool monitor = d.kind == CsvFigureKind::kMonitor;
  const auto n = static_cast<Eigen::Index>(d.joints.size());
  // series.dat columns: t, desired(n) [, measured(n), command(n), current(n), state];
  // gnuplot computes the tracking error from the first two blocks.
  std::ostringstream series;
  series.precision(10);
  for (Eigen::Index i = 0; i < d.desired_deg.rows(); ++i) {
    series << d.t_s[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < n; ++j) {
      series << ' ' << d.desired_deg(i, j);
    }
    if (monitor) {
      for (const Eigen::MatrixXd* m : {&d.measured_deg, &d.command_a, &d.current_a}) {
        for (Eigen::Index j = 0; j < n; ++j) {
          series << ' ' << (*m)(i, j);
        }
      }
      series << ' ' << d.state[static_cast<std::size_t>(i)];
    }
    series << '\n';
  }
  writeGnuplotFile((dir / "series.dat").string(), series.str());
  std::ostringstream kicks;
  kicks.precision(10);
  for (const FigureMark& k : d.kicks) {
    kicks << k.t_s << ' ' << k.value_deg << ' ' << k.joint + 1 << '\n';
  }
  writeGnuplotFile((dir / "kicks.dat").string(),
                   kicks.str().empty() ? std::string("# none\n") : kicks.str());

  std::vector<std::vector<Eigen::Index>> panels(kPlotPanelOrder.size());
  for (Eigen::Index j = 0; j < n; ++j) {
    panels[static_cast<std::size_t>(plotPanelOf(d.joints[static_cast<std::size_t>(j)]))].push_back(
        j);
  }
  std::size_t rows = 0;
  for (const auto& p : panels) {
    rows += p.empty() ? 0U : 1U;
  }
  rows += monitor ? 3U : 0U;  // error, currents, state

  const auto column = [&](int block, Eigen::Index j) { return 2 + block * n + j; };
  std::ostringstream s;
  s << "set terminal pngcairo size 1400," << 70 + 300 * rows << " noenhanced font 'sans,10'\n"
    << "set output " << gnuplotQuoted(png_path) << "\n"
    << "set multiplot layout " << rows << ",1 title " << gnuplotQuoted(title) << "\n"
    << "set grid\nset key outside right top\nset xlabel 'time [s]'\n"
    << "cd " << gnuplotQuoted(dir.string()) << "\n";
  const bool have_kicks = !d.kicks.empty();
  for (std::size_t p = 0; p < panels.size(); ++p) {
    if (panels[p].empty()) {
      continue;
    }
    s << "set ylabel 'angle [deg]'\nset title "
      << gnuplotQuoted(std::string(plotPanelTitle(kPlotPanelOrder[p])) +
                       (monitor ? ": desired (thick) and measured (thin)" : ""))
      << "\nplot ";
    for (std::size_t c = 0; c < panels[p].size(); ++c) {
      const Eigen::Index j = panels[p][c];
      const char* color = kColors[c % kColors.size()];
      s << (c == 0 ? "" : ", \\\n     ") << "'series.dat' using 1:" << column(0, j)
        << " with lines lw 2 lc rgb '" << color << "' title "
        << gnuplotQuoted(d.joints[static_cast<std::size_t>(j)]);
      if (monitor) {
        s << ", \\\n     'series.dat' using 1:" << column(1, j) << " with lines lw 1 dt 2 lc rgb '"
          << color << "' notitle";
      }
    }
    if (have_kicks) {
      std::string test;
      for (const Eigen::Index j : panels[p]) {
        test += (test.empty() ? "" : " || ") + std::string("$3==") + std::to_string(j + 1);
      }
      s << ", \\\n     'kicks.dat' using 1:((" << test
        << ") ? $2 : 1/0) with points pt 6 ps 2.5 lw 2 lc rgb 'black' title 'kick'";
    }
    s << "\n";
  }
  if (monitor) {
    s << "set title 'tracking error, desired - measured'\nset ylabel 'error [deg]'\nplot ";
    for (Eigen::Index j = 0; j < n; ++j) {
      s << (j == 0 ? "" : ", \\\n     ") << "'series.dat' using 1:($" << column(0, j) << "-$"
        << column(1, j) << ") with lines lw 1 title "
        << gnuplotQuoted(d.joints[static_cast<std::size_t>(j)]);
    }
    s << "\nset title 'motor current: measured (thick) and commanded (thin)'\n"
      << "set ylabel 'current [A]'\nplot ";
    for (Eigen::Index j = 0; j < n; ++j) {
      s << (j == 0 ? "" : ", \\\n     ") << "'series.dat' using 1:" << column(3, j)
        << " with lines lw 2 title " << gnuplotQuoted(d.joints[static_cast<std::size_t>(j)])
        << ", \\\n     'series.dat' using 1:" << column(2, j) << " with lines lw 1 dt 2 notitle";
    }
    const std::set<int> states(d.state.begin(), d.state.end());
    s << "\nset title 'controller state'\nset ylabel ''\nset ytics (";
    bool first = true;
    for (const int v : states) {
      s << (first ? "" : ", ") << gnuplotQuoted(state_name(v)) << " " << v;
      first = false;
    }
    s << ")\nset yrange [" << *states.begin() - 0.5 << ":" << *states.rbegin() + 0.5 << "]\n"
      << "plot 'series.dat' using 1:" << 2 + 4 * n << " with steps lw 2 lc rgb 'black' notitle\n";
  }
  s << "unset multiplot\nset output\n";
  std::string script = s.str();  // not const: returned by move
  writeGnuplotFile((dir / "plot.gp").string(), script);
  return script;
}

void plotCsvFigure(const CsvFigureData& data, const std::string& title,
                   const StateNamer& state_name, const std::string& png_path) {
  drawGnuplotPng(
      [&](const std::string& data_dir, const std::string& png_output) {
        (void)writeCsvFigureFiles(data, title, state_name, data_dir, png_output);
        return (fs::path(data_dir) / "plot.gp").string();
      },
      png_path);
}

}  // namespace skillsynth::host::traj
