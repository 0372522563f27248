#include "skillsynth/host/learn/nearest_neighbour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "skillsynth/host/learn/mt_uniform.hpp"

namespace skillsynth::host::learn {

NearestMatch nearestNeighbour(const std::vector<LabelledExample>& training,
                              const Eigen::VectorXd& features) {
  NearestMatch best{0, std::numeric_limits<double>::infinity()};
  for (std::size_t i = 0; i < training.size(); ++i) {
    const double d = (training[i].features - features).norm();
    if (d < best.distance) {
      best = {i, d};
    }
  }
  return best;
}

std::vector<CrossValidationRow> crossValidateNearestNeighbour(
    const std::vector<LabelledExample>& examples, const CrossValidationOptions& o) {
  const std::size_t n = examples.size();
  // Every distance once: the splits only choose among them.
  Eigen::MatrixXd dist(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      dist(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          (examples[i].features - examples[j].features).norm();
    }
  }
  std::map<std::string, std::vector<std::size_t>> by_class;
  for (std::size_t i = 0; i < n; ++i) {
    by_class[examples[i].label].push_back(i);
  }
  MtUniform uniform(o.seed);
  std::vector<CrossValidationRow> rows;
  for (int k = 1; k <= o.max_k; ++k) {
    CrossValidationRow row;
    row.k = k;
    std::vector<const std::vector<std::size_t>*> eligible;
    for (const auto& [label, members] : by_class) {
      if (static_cast<int>(members.size()) > k) {
        eligible.push_back(&members);
      }
    }
    if (eligible.size() >= 2) {
      row.classes = static_cast<int>(eligible.size());
      std::vector<double> accuracy;
      std::vector<std::size_t> train;
      std::vector<std::size_t> test;
      for (int rep = 0; rep < o.repetitions; ++rep) {
        train.clear();
        test.clear();
        for (const auto* members : eligible) {
          std::vector<std::size_t> order = *members;
          // Fisher-Yates with our own draws: the same split on every platform.
          for (std::size_t i = order.size() - 1; i > 0; --i) {
            std::swap(order[i], order[uniform.below(i + 1)]);
          }
          train.insert(train.end(), order.begin(), order.begin() + k);
          test.insert(test.end(), order.begin() + k, order.end());
        }
        int correct = 0;
        for (const std::size_t t : test) {
          std::size_t best = train.front();
          for (const std::size_t c : train) {
            if (dist(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(c)) <
                dist(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(best))) {
              best = c;
            }
          }
          correct += examples[best].label == examples[t].label ? 1 : 0;
        }
        accuracy.push_back(static_cast<double>(correct) / static_cast<double>(test.size()));
        row.tested_per_repetition = static_cast<int>(test.size());
      }
      const double mean = std::accumulate(accuracy.begin(), accuracy.end(), 0.0) /
                          static_cast<double>(accuracy.size());
      double var = 0.0;
      for (const double a : accuracy) {
        var += (a - mean) * (a - mean);
      }
      row.mean_accuracy = mean;
      row.std_accuracy = std::sqrt(var / static_cast<double>(accuracy.size()));
      row.min_accuracy = *std::min_element(accuracy.begin(), accuracy.end());
    }
    rows.push_back(row);
    if (o.progress) {
      o.progress(k, o.max_k);
    }
  }
  return rows;
}

}  // namespace skillsynth::host::learn
