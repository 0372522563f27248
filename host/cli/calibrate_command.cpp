// `skillsynth calibrate`: fit the human-to-robot fingertip map M from point
// pairs (H M = G), capture the pairs from the live mocap stream first (the
// calibration session, calibrate_capture.cpp), or apply a fitted M to points.
//
//   skillsynth calibrate --pairs pairs.csv [--model affine|rigid] [--scale] -o calib.yaml [--json]
//   skillsynth calibrate --capture --tip index=Index ... [--auto] [--no-robot] -o calib.yaml
//   skillsynth calibrate --apply calib.yaml --points points.csv [-o out.csv] [--json]

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "calibrate_capture.hpp"
#include "calibration_fit_json.hpp"
#include "command_registry.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/calib/calibration_file.hpp"
#include "skillsynth/host/calib/numeric_csv.hpp"
#include "skillsynth/host/calib/point_fit.hpp"
#include "skillsynth/host/input_error.hpp"

namespace skillsynth::cli {
namespace {

namespace calib = skillsynth::host::calib;
using skillsynth::host::InputError;

struct CalibrateOptions {
  std::string pairs;
  std::string model = "affine";
  bool scale = false;
  std::string output;
  std::string apply;
  std::string points;
  bool json = false;
  bool capture = false;
  CaptureOptions session;
};

/// Names the offending rows by file line.
[[noreturn]] void rethrowWithLines(const calib::DegenerateSetError& e, const std::string& file,
                                   const std::vector<std::size_t>& lines) {
  std::string where = file;
  if (!e.rows().empty()) {
    where.clear();
    for (const std::size_t row : e.rows()) {
      where += (where.empty() ? "" : ", ") + file + ":" + std::to_string(lines.at(row));
    }
  }
  throw InputError(where + ": " + e.what());
}

calib::FitOptions fitOptionsOf(const CalibrateOptions& o) {
  calib::FitOptions options;
  if (o.model == "rigid") {
    options.model = calib::FitModel::kRigid;
  } else if (o.model != "affine") {
    throw InputError("--model: expected affine or rigid, got '" + o.model + "'");
  }
  if (o.scale && options.model != calib::FitModel::kRigid) {
    throw InputError("--scale applies to --model rigid");
  }
  options.with_scale = o.scale;
  return options;
}

int runFit(const CalibrateOptions& o) {
  if (o.output.empty()) {
    throw InputError("calibrate: --pairs needs -o calib.yaml");
  }
  const calib::FitOptions options = fitOptionsOf(o);
  const calib::PointPairs pairs = calib::readPointPairs(o.pairs);
  calib::FitResult fit;
  try {
    fit = calib::fitCalibration(pairs.h_mm, pairs.g_mm, options);
  } catch (const calib::DegenerateSetError& e) {
    rethrowWithLines(e, o.pairs, pairs.lines);
  }
  for (const auto& w : fit.warnings) {
    std::cerr << "skillsynth calibrate: warning: " << w << "\n";
  }
  base::writeFileAtomically(o.output, calib::formatCalibrationYaml(fit, o.pairs));
  if (o.json) {
    nlohmann::json j = calibrationFitJson(fit);
    j["condition_h"] = fit.condition_h;
    j["warnings"] = fit.warnings;
    j["output"] = o.output;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "model " << calib::modelName(fit.model) << ", " << fit.residuals_mm.size()
              << " pairs from " << o.pairs << "\n";
    std::cout << "M ([g 1] = [h 1] M, mm):\n" << fit.m << "\n";
    if (fit.model == calib::FitModel::kRigid) {
      std::cout << "scale " << fit.scale << "\n";
    }
    std::cout << "RMS " << fit.rms_mm << " mm, max " << fit.max_mm << " mm, cond(H) "
              << fit.condition_h << "\n";
    for (std::size_t i = 0; i < fit.residuals_mm.size(); ++i) {
      std::cout << "  " << o.pairs << ":" << pairs.lines[i] << "  residual " << fit.residuals_mm[i]
                << " mm\n";
    }
    std::cout << "wrote " << o.output << "\n";
  }
  return kExitOk;
}

int runApply(const CalibrateOptions& o) {
  if (o.points.empty()) {
    throw InputError("calibrate: --apply needs --points FILE.csv");
  }
  const Eigen::Matrix4d m = calib::readCalibrationYaml(o.apply);
  const calib::PointPairs points = calib::readPointPairs(o.points, false);
  const Eigen::MatrixX3d g = calib::applyCalibration(m, points.h_mm);
  // The robot-frame points in metres, the unit of `ik --targets`, with the
  // unit in every column name (issue 9: mm here and m there made every target
  // of the natural pipeline unreachable); a `t` column is carried over so the
  // output is an ik trajectory as it is.
  const calib::NumericCsv raw = calib::readNumericCsv(o.points);
  const int t_col = raw.find("t");
  std::ostringstream csv;
  csv.precision(12);
  csv << (t_col >= 0 ? "t," : "") << "hx_mm,hy_mm,hz_mm,x_m,y_m,z_m\n";
  for (Eigen::Index i = 0; i < g.rows(); ++i) {
    if (t_col >= 0) {
      csv << raw.values(i, t_col) << ",";
    }
    csv << points.h_mm(i, 0) << "," << points.h_mm(i, 1) << "," << points.h_mm(i, 2) << ","
        << g(i, 0) * 1e-3 << "," << g(i, 1) * 1e-3 << "," << g(i, 2) * 1e-3 << "\n";
  }
  if (!o.output.empty()) {
    base::writeFileAtomically(o.output, csv.str());
  }
  if (o.json) {
    nlohmann::json j;
    j["g_m"] = nlohmann::json::array();
    for (Eigen::Index i = 0; i < g.rows(); ++i) {
      j["g_m"].push_back({g(i, 0) * 1e-3, g(i, 1) * 1e-3, g(i, 2) * 1e-3});
    }
    if (!o.output.empty()) {
      j["output"] = o.output;
    }
    std::cout << j.dump() << "\n";
  } else if (o.output.empty()) {
    std::cout << csv.str();
  } else {
    std::cout << "wrote " << g.rows() << " points to " << o.output << "\n";
  }
  return kExitOk;
}

const CommandRegistration kRegistration{
    "calibrate",
    "fit the human-to-robot fingertip map M (H M = G) from pairs or from a session on the live "
    "mocap stream (--capture), or apply it",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<CalibrateOptions>();
      sub.add_option("--pairs", o->pairs, "CSV with columns hx,hy,hz,gx,gy,gz (mm)");
      sub.add_option("--model", o->model, "affine (12 parameters) or rigid (Umeyama)")
          ->check(CLI::IsMember({"affine", "rigid"}));
      sub.add_flag("--scale", o->scale, "rigid model: also fit a uniform scale");
      sub.add_option("-o,--output", o->output, "calibration YAML (--pairs) or CSV (--apply)");
      sub.add_option("--apply", o->apply, "calibration YAML to apply");
      sub.add_option("--points", o->points, "CSV with columns hx,hy,hz (mm) to map");
      sub.add_flag("--json", o->json, "print one JSON object on standard output");
      sub.add_flag("--capture", o->capture,
                   "the calibration session: capture the pairs from the live mocap stream (the "
                   "options below), fit, write -o");
      addCaptureOptions(sub, o->session);
      sub.footer(
          "The session (--capture): for each posture (--postures, or flat, spread, claw, grasp) "
          "the robot is commanded to it over DDS (unless --no-robot), the operator shapes their "
          "hand like it and holds still; each fingertip's still hold (--still-frames within "
          "--still-mm) in the hand frame of the three --base markers is h, the robot's fingertip "
          "by forward kinematics of the commanded posture is g. Press Enter to start each hold, "
          "or --auto. Exit 1 when a posture times out, no packet comes, or the fit is bad; 2 for "
          "bad input.");
      return [o]() -> int {
        const int modes =
            (o->pairs.empty() ? 0 : 1) + (o->apply.empty() ? 0 : 1) + (o->capture ? 1 : 0);
        if (modes != 1) {
          throw InputError(
              "calibrate: give one of --pairs FILE.csv, --capture or --apply calib.yaml");
        }
        if (!o->capture && !o->session.markers.tips.empty()) {
          throw InputError("calibrate: --tip belongs to --capture");
        }
        if (o->capture) {
          if (o->session.markers.tips.empty()) {
            throw InputError("calibrate --capture: --tip FINGER=MARKER for each fingertip");
          }
          return runCapture(o->session, fitOptionsOf(*o), o->output, o->json);
        }
        return o->pairs.empty() ? runApply(*o) : runFit(*o);
      };
    }};

}  // namespace
}  // namespace skillsynth::cli
