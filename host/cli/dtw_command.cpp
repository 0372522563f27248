// `skillsynth dtw A.csv B.csv [--window W] [--json]`: DTW distance between two
// series (issue 15). Each CSV has a header whose first column is `t` (time,
// not compared) and then the coordinates; both files need the same columns.

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.hpp"
#include "skillsynth/host/calib/numeric_csv.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/dtw.hpp"

namespace skillsynth::cli {
namespace {

using skillsynth::host::InputError;

struct DtwCliOptions {
  std::string a;
  std::string b;
  int window = -1;
  bool json = false;
};

/// The coordinates of a series: every column after `t`.
Eigen::MatrixXd coordinates(const host::calib::NumericCsv& csv) {
  if (csv.columns.empty() || csv.columns.front() != "t") {
    throw InputError(host::locate(csv.source, csv.header_line, "first column must be 't'"));
  }
  if (csv.columns.size() < 2) {
    throw InputError(host::locate(csv.source, csv.header_line, "no coordinate column after 't'"));
  }
  if (csv.values.rows() == 0) {
    throw InputError(host::locate(csv.source, 0, "no samples"));
  }
  return csv.values.rightCols(csv.values.cols() - 1);
}

int run(const DtwCliOptions& o) {
  const auto a = host::calib::readNumericCsv(o.a);
  const auto b = host::calib::readNumericCsv(o.b);
  const Eigen::MatrixXd xa = coordinates(a);
  const Eigen::MatrixXd xb = coordinates(b);
  if (a.columns != b.columns) {
    throw InputError(host::locate(o.b, b.header_line, "columns differ from those of " + o.a));
  }
  const auto r = host::learn::dynamicTimeWarping(xa, xb, {.window = o.window, .want_path = true});
  if (o.json) {
    nlohmann::json j;
    j["a"] = o.a;
    j["b"] = o.b;
    j["a_samples"] = xa.rows();
    j["b_samples"] = xb.rows();
    j["coordinates"] = std::vector<std::string>(a.columns.begin() + 1, a.columns.end());
    j["window"] = o.window < 0 ? nlohmann::json(nullptr) : nlohmann::json(o.window);
    j["distance"] = r.distance;
    j["average_distance"] = r.average_distance;
    j["path_length"] = r.path.size();
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "dtw: " << o.a << " (" << xa.rows() << " samples) vs " << o.b << " (" << xb.rows()
              << " samples), " << xa.cols() << " coordinates, "
              << (o.window < 0 ? std::string("no band") : "band " + std::to_string(o.window))
              << "\n  distance          " << r.distance << "\n  average distance  "
              << r.average_distance << "  (distance / max samples)\n  path length       "
              << r.path.size() << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "dtw", "dynamic time warping distance between two CSV series (t, then coordinates)",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<DtwCliOptions>();
      sub.add_option("A", o->a, "first series: CSV with header t,<coordinates...>")->required();
      sub.add_option("B", o->b, "second series, same columns")->required();
      sub.add_option("--window", o->window,
                     "Sakoe-Chiba band: largest |i - j| beyond the length difference (samples)")
          ->check(CLI::NonNegativeNumber);
      sub.add_flag("--json", o->json, "print one JSON object on standard output");
      return [o]() -> int { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
