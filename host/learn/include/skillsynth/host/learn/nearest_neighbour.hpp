#pragma once
// 1-NN labelling of movements (BesMan: segments labelled by the nearest
// labelled example, Euclidean distance of segment_features.hpp) and its
// evaluation as in the paper: a stratified split repeated many times, k
// training examples drawn per class, every other example of those classes
// tested. Non-RT host code.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "skillsynth/host/learn/segment_features.hpp"

namespace skillsynth::host::learn {

struct NearestMatch {
  std::size_t index = 0;  ///< into the training set
  double distance = 0.0;
};

/// The nearest training example (the first of equals). `training` not empty.
[[nodiscard]] NearestMatch nearestNeighbour(const std::vector<LabelledExample>& training,
                                            const Eigen::VectorXd& features);

/// As the paper: 100 repetitions, k = 1..20 examples per class.
inline constexpr int kDefaultCvRepetitions = 100;
inline constexpr int kDefaultCvMaxExamplesPerClass = 20;

struct CrossValidationOptions {
  int repetitions = kDefaultCvRepetitions;
  int max_k = kDefaultCvMaxExamplesPerClass;
  std::uint32_t seed = 0;
  /// Called after each k with (k done, max_k); may be empty.
  std::function<void(int, int)> progress;
};

struct CrossValidationRow {
  int k = 0;
  /// Classes with more than k examples (only they can give k to train and
  /// keep some to test); 0 when fewer than 2 classes qualify (no row).
  int classes = 0;
  int tested_per_repetition = 0;
  double mean_accuracy = 0.0;
  double std_accuracy = 0.0;  ///< over the repetitions (population)
  double min_accuracy = 0.0;
};

/// One row per k = 1..max_k.
[[nodiscard]] std::vector<CrossValidationRow> crossValidateNearestNeighbour(
    const std::vector<LabelledExample>& examples, const CrossValidationOptions& options = {});

}  // namespace skillsynth::host::learn
