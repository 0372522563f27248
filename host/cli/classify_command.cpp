// `skillsynth classify`: labels movements by their nearest labelled example
// (1-NN, issue 14; host/learn/nearest_neighbour.hpp).
//   classify --train DIR_OR_FILES... --segments segments.json   labels the
//     segments that `skillsynth segment -o` wrote;
//   classify --cv DIR   the paper's evaluation: accuracy against the number
//     k of training examples per class, over repeated stratified splits.
// Training labels come from `<run>_manually_segmented.json` beside each
// recording; `_part` pieces are left out unless --parts.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "progress_bar.hpp"
#include "skillsynth/base/atomic_file.hpp"
#include "skillsynth/host/gnuplot_png.hpp"
#include "skillsynth/host/input_error.hpp"
#include "skillsynth/host/learn/nearest_neighbour.hpp"

namespace skillsynth::cli {
namespace {

using skillsynth::host::InputError;
namespace learn = skillsynth::host::learn;

struct ClassifyCliOptions {
  std::vector<std::string> train;
  std::string segments;
  std::string cv;
  std::string output;
  std::string plot;
  std::string marker = "Hand top";
  int samples = learn::kDefaultFeatureSamples;
  int max_gap = 0;
  int repetitions = learn::kDefaultCvRepetitions;
  int max_k = learn::kDefaultCvMaxExamplesPerClass;
  unsigned seed = 0;
  bool parts = false;
  bool json = false;
  bool quiet = false;
};

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError(host::locate(path, 0, "cannot open"));
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(host::locate(path, 0, e.what()));
  }
}

void plotCv(const std::vector<learn::CrossValidationRow>& rows, const std::string& title,
            const std::string& png_path) {
  host::drawGnuplotPng(
      [&](const std::string& dir, const std::string& png_output) {
        std::ostringstream data;
        for (const auto& r : rows) {
          if (r.classes > 0) {
            data << r.k << ' ' << 100.0 * r.mean_accuracy << ' ' << 100.0 * r.std_accuracy << ' '
                 << r.classes << '\n';
          }
        }
        base::writeFileAtomically(dir + "/cv.dat", data.str());
        std::ostringstream s;
        s << "set terminal pngcairo size 900,550 noenhanced font 'sans,10'\n"
          << "set output " << host::gnuplotQuoted(png_output) << "\n"
          << "set title " << host::gnuplotQuoted(title) << "\n"
          << "set grid\nset key bottom right\nset xlabel 'training examples per class (k)'\n"
          << "set ylabel 'accuracy [%]'\nset yrange [0:100]\nset xrange [0:*]\n"
          << "plot " << host::gnuplotQuoted(dir + "/cv.dat")
          << " using 1:2:3 with yerrorlines lw 2 pt 7 title '1-NN, mean +- std over the "
             "repetitions'\n"
          << "set output\n";
        base::writeFileAtomically(dir + "/cv.gp", s.str());
        return dir + "/cv.gp";
      },
      png_path);
}

int runCrossValidation(const ClassifyCliOptions& o) {
  learn::SegmentFeatureOptions fo;
  fo.marker = o.marker;
  fo.samples = o.samples;
  fo.max_gap_samples = o.max_gap;
  const auto examples = learn::loadLabelledExamples({o.cv}, fo, o.parts);
  std::map<std::string, int> counts;
  for (const auto& e : examples) {
    ++counts[e.label];
  }
  learn::CrossValidationOptions co;
  co.repetitions = o.repetitions;
  co.max_k = o.max_k;
  co.seed = o.seed;
  if (!o.quiet) {
    std::cerr << "classify: " << examples.size() << " labelled movements in " << counts.size()
              << " classes, " << o.repetitions << " stratified splits per k\n";
    co.progress = [](int done, int total) {
      progressBar(static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    };
  }
  const auto rows = learn::crossValidateNearestNeighbour(examples, co);
  nlohmann::json j;
  j["directory"] = o.cv;
  j["marker"] = o.marker;
  j["feature_samples"] = o.samples;
  j["repetitions"] = o.repetitions;
  j["seed"] = o.seed;
  j["examples"] = examples.size();
  j["classes"] = counts;
  nlohmann::json table = nlohmann::json::array();
  for (const auto& r : rows) {
    if (r.classes == 0) {
      table.push_back({{"k", r.k}, {"classes", 0}, {"accuracy", nullptr}});
    } else {
      table.push_back({{"k", r.k},
                       {"classes", r.classes},
                       {"tested_per_repetition", r.tested_per_repetition},
                       {"accuracy", r.mean_accuracy},
                       {"accuracy_std", r.std_accuracy},
                       {"accuracy_min", r.min_accuracy}});
    }
  }
  j["table"] = table;
  if (!o.output.empty()) {
    base::writeFileAtomically(o.output, j.dump(2) + "\n");
  }
  if (!o.plot.empty()) {
    plotCv(rows, "1-NN accuracy vs training examples per class (" + o.cv + ")", o.plot);
  }
  if (o.json) {
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "1-NN, " << examples.size() << " movements, " << o.repetitions
              << " stratified splits per k\n   k  classes  tested  accuracy    std     min\n";
    for (const auto& r : rows) {
      char line[120];
      if (r.classes == 0) {
        std::snprintf(line, sizeof line,
                      "  %2d  (fewer than 2 classes with more than k examples)\n", r.k);
      } else {
        std::snprintf(line, sizeof line, "  %2d  %7d  %6d  %7.1f %%  %5.1f  %5.1f\n", r.k,
                      r.classes, r.tested_per_repetition, 100.0 * r.mean_accuracy,
                      100.0 * r.std_accuracy, 100.0 * r.min_accuracy);
      }
      std::cout << line;
    }
  }
  return kExitOk;
}

int runLabelling(const ClassifyCliOptions& o) {
  learn::SegmentFeatureOptions fo;
  fo.marker = o.marker;
  fo.samples = o.samples;
  fo.max_gap_samples = o.max_gap;
  const auto training = learn::loadLabelledExamples(o.train, fo, o.parts);
  if (training.empty()) {
    throw InputError("--train: no labelled movement found");
  }
  const nlohmann::json in = readJson(o.segments);
  // One `segment` result, or several under "runs".
  std::vector<nlohmann::json> runs;
  if (in.contains("runs")) {
    for (const auto& r : in.at("runs")) {
      runs.push_back(r);
    }
  } else {
    runs.push_back(in);
  }
  nlohmann::json out;
  out["training_examples"] = training.size();
  out["marker"] = o.marker;
  nlohmann::json labelled = nlohmann::json::array();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    std::string source;
    std::vector<std::pair<int, int>> segs;
    try {
      source = runs[r].at("source").get<std::string>();
      for (const auto& s : runs[r].at("segments")) {
        segs.emplace_back(s.at("start index").get<int>(), s.at("end index").get<int>());
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(host::locate(o.segments, 0, "run " + std::to_string(r) + ": " + e.what()));
    }
    const host::MocapRecording rec = host::readMocapTsv(source);
    const Eigen::MatrixXd track = learn::bodyFrameTrack(rec, fo);
    for (const auto& [first, last] : segs) {
      const auto m = learn::nearestNeighbour(
          training, learn::segmentFeatures(rec, track, first, last, o.samples));
      const auto& nn = training[m.index];
      labelled.push_back({{"source", source},
                          {"start index", first},
                          {"end index", last},
                          {"label", nn.label},
                          {"distance_m", m.distance},
                          {"nearest",
                           {{"source", nn.source},
                            {"start index", nn.first_frame},
                            {"end index", nn.last_frame}}}});
      if (!o.json) {
        char line[200];
        std::snprintf(line, sizeof line, "%s %d..%d: %s (distance %.3f m to %s %d..%d)\n",
                      source.c_str(), first, last, nn.label.c_str(), m.distance, nn.source.c_str(),
                      nn.first_frame, nn.last_frame);
        std::cout << line;
      }
    }
  }
  out["segments"] = labelled;
  if (!o.output.empty()) {
    base::writeFileAtomically(o.output, out.dump(2) + "\n");
  }
  if (o.json) {
    std::cout << out.dump() << "\n";
  }
  return kExitOk;
}

int run(const ClassifyCliOptions& o) {
  const bool label = !o.train.empty() || !o.segments.empty();
  if (label == !o.cv.empty()) {
    throw InputError("give either --train and --segments, or --cv DIR");
  }
  if (label && (o.train.empty() || o.segments.empty())) {
    throw InputError("labelling needs both --train and --segments");
  }
  if (label && !o.plot.empty()) {
    throw InputError("--plot goes with --cv");
  }
  return label ? runLabelling(o) : runCrossValidation(o);
}

const CommandRegistration kRegistration{
    "classify", "label movements by their nearest labelled example (1-NN); --cv: accuracy vs k",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ClassifyCliOptions>();
      sub.add_option("--train", o->train,
                     "labelled recordings: .tsv files or folders (manual segmentation beside)");
      sub.add_option("--segments", o->segments, "segments to label: JSON from `segment -o`");
      sub.add_option("--cv", o->cv, "folder of labelled recordings: repeated stratified splits");
      sub.add_option("-o,--output", o->output, "write the result as JSON");
      sub.add_option("--plot", o->plot, "--cv: PNG of accuracy against k");
      sub.add_option("--marker", o->marker,
                     "marker compared, in the body frame (default Hand top)");
      sub.add_option("--samples", o->samples,
                     "samples per segment after interpolation (default 20)")
          ->check(CLI::Range(2, 1000));
      sub.add_option("--max-gap", o->max_gap,
                     "interpolate gaps of missing samples up to this many frames (default 0: "
                     "refuse any)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--repetitions", o->repetitions, "--cv: splits per k (default 100)")
          ->check(CLI::Range(1, 100000));
      sub.add_option("--max-k", o->max_k, "--cv: largest k (default 20)")
          ->check(CLI::Range(1, 1000));
      sub.add_option("--seed", o->seed, "--cv: seed of the splits (default 0)");
      sub.add_flag("--parts", o->parts, "also use the `_part` pieces as classes");
      sub.add_flag("--json", o->json, "print one JSON object on standard output");
      sub.add_flag("-q,--quiet", o->quiet, "no progress on standard error");
      return [o]() -> int { return run(*o); };
    }};

}  // namespace
}  // namespace skillsynth::cli
