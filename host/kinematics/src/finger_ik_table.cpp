#include "skillsynth/host/kinematics/finger_ik_table.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <nanoflann.hpp>
#include <stdexcept>
#include <vector>

namespace skillsynth::host::kinematics {
namespace {

/// nanoflann's dataset interface over the packed float xyz array. The
/// method names are the ones nanoflann's adaptor calls.
// NOLINTBEGIN(readability-identifier-naming)
struct PointCloud {
  std::vector<float> xyz;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return xyz.size() / 3; }
  [[nodiscard]] float kdtree_get_pt(std::size_t index, std::size_t dim) const {
    return xyz[3 * index + dim];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};
// NOLINTEND(readability-identifier-naming)

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>,
                                                   PointCloud, 3, std::uint32_t>;

// Leaves of 16 points keep the node pool small (the 13 MB budget) at little
// query cost.
constexpr std::size_t kLeafSize = 16;

}  // namespace

FingerIkResult solveFingerIterative(const FingerGeometry& geometry, const Eigen::Vector3d& tip_m,
                                    const Eigen::Vector3d& seed_rad,
                                    const FingerRefineOptions& options) {
  FingerIkResult result;
  Eigen::Vector3d q = seed_rad.cwiseMax(geometry.lower_rad).cwiseMin(geometry.upper_rad);
  Eigen::Vector3d tip;
  Eigen::Matrix3d jacobian;
  fingerTipJacobian(geometry, q, tip, jacobian);
  Eigen::Vector3d e = tip_m - tip;
  double error = e.norm();
  int iteration = 0;
  for (; iteration < options.max_iterations && error > options.tolerance_m; ++iteration) {
    // Damping shrinks with the error: full DLS far from the target (and near
    // the straight-finger singularity), plain Gauss-Newton close to it, so the
    // last micrometres converge quadratically.
    const double lambda = std::min(options.damping_m, 0.1 * error);
    const double lambda2 = lambda * lambda;
    // Active set: a joint on a limit whose step pushes it further out is held,
    // and the step is recomputed for the others.
    Eigen::Vector3d free = Eigen::Vector3d::Ones();
    Eigen::Vector3d dq = Eigen::Vector3d::Zero();
    for (int pass = 0; pass < 3; ++pass) {
      const Eigen::Matrix3d jf = jacobian * free.asDiagonal();
      const Eigen::Matrix3d a = jf * jf.transpose() + lambda2 * Eigen::Matrix3d::Identity();
      dq = jf.transpose() * a.inverse() * e;
      bool changed = false;
      for (int i = 0; i < 3; ++i) {
        if (free[i] == 0.0) {
          continue;
        }
        const bool at_low = q[i] <= geometry.lower_rad[i] + 1e-12 && dq[i] < 0.0;
        const bool at_high = q[i] >= geometry.upper_rad[i] - 1e-12 && dq[i] > 0.0;
        if (at_low || at_high) {
          free[i] = 0.0;
          changed = true;
        }
      }
      if (!changed) {
        break;
      }
    }
    // Halve the step until the error falls: the DLS step overshoots far from
    // the solution, when a limit cuts it, and for an unreachable target near
    // the straight-finger singularity, where the linear model asks for
    // radians; 20 halvings bring such a step down to micro-radians.
    bool improved = false;
    for (int halving = 0; halving < 20; ++halving) {
      const Eigen::Vector3d candidate =
          (q + dq).cwiseMax(geometry.lower_rad).cwiseMin(geometry.upper_rad);
      Eigen::Vector3d next_tip;
      Eigen::Matrix3d next_jacobian;
      fingerTipJacobian(geometry, candidate, next_tip, next_jacobian);
      const Eigen::Vector3d next_e = tip_m - next_tip;
      const double next_error = next_e.norm();
      if (next_error < error) {
        q = candidate;
        e = next_e;
        error = next_error;
        jacobian = next_jacobian;
        improved = true;
        break;
      }
      dq *= 0.5;
    }
    if (!improved) {
      break;  // closest reachable point (to the solver's resolution)
    }
  }
  result.q_rad = q;
  result.error_m = error;
  result.reachable = error <= options.reachable_tolerance_m;
  result.iterations = iteration;
  return result;
}

struct FingerIkTable::Impl {
  FingerGeometry geometry;
  FingerTableResolution resolution;
  FingerRefineOptions refine;
  Eigen::Vector3d step_rad = Eigen::Vector3d::Zero();
  PointCloud cloud;
  std::unique_ptr<KdTree> tree;
  double build_s = 0.0;
};

FingerIkTable::FingerIkTable(const FingerGeometry& geometry,
                             const FingerTableResolution& resolution,
                             const FingerRefineOptions& refine)
    : impl_(std::make_unique<Impl>()) {
  const auto start = std::chrono::steady_clock::now();
  if (resolution.abduction_bins < 2 || resolution.flexion_bins < 2) {
    throw std::invalid_argument("finger table: at least 2 bins per joint");
  }
  impl_->geometry = geometry;
  impl_->resolution = resolution;
  impl_->refine = refine;
  const int na = resolution.abduction_bins;
  const int nf = resolution.flexion_bins;
  const Eigen::Vector3d bins(na - 1, nf - 1, nf - 1);
  impl_->step_rad = (geometry.upper_rad - geometry.lower_rad).cwiseQuotient(bins);

  // The flexion plane does not depend on abduction: compute the planar reach
  // and height once per (prox, mid) and rotate them for each abduction bin.
  const auto flex_bins = static_cast<std::size_t>(nf);
  std::vector<float> reach(flex_bins * flex_bins);
  std::vector<float> height(reach.size());
  for (int ip = 0; ip < nf; ++ip) {
    for (int im = 0; im < nf; ++im) {
      const Eigen::Vector3d q(0.0, geometry.lower_rad[1] + ip * impl_->step_rad[1],
                              geometry.lower_rad[2] + im * impl_->step_rad[2]);
      const Eigen::Vector3d tip = fingerTip(geometry, q);
      const std::size_t cell =
          static_cast<std::size_t>(ip) * flex_bins + static_cast<std::size_t>(im);
      reach[cell] = static_cast<float>(tip.x());
      height[cell] = static_cast<float>(tip.z());
    }
  }
  auto& xyz = impl_->cloud.xyz;
  xyz.resize(static_cast<std::size_t>(na) * reach.size() * 3);
  std::size_t k = 0;
  for (int ia = 0; ia < na; ++ia) {
    const double a = geometry.lower_rad[0] + ia * impl_->step_rad[0];
    const auto ca = static_cast<float>(std::cos(a));
    const auto sa = static_cast<float>(std::sin(a));
    for (std::size_t j = 0; j < reach.size(); ++j) {
      xyz[k++] = reach[j] * ca;
      xyz[k++] = reach[j] * sa;
      xyz[k++] = height[j];
    }
  }
  impl_->tree = std::make_unique<KdTree>(3, impl_->cloud,
                                         nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  impl_->build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

FingerIkTable::~FingerIkTable() = default;

std::size_t FingerIkTable::size() const {
  return impl_->cloud.kdtree_get_point_count();
}

std::size_t FingerIkTable::memoryBytes() const {
  return impl_->cloud.xyz.capacity() * sizeof(float) + impl_->tree->usedMemory(*impl_->tree);
}

double FingerIkTable::buildSeconds() const {
  return impl_->build_s;
}
const FingerGeometry& FingerIkTable::geometry() const {
  return impl_->geometry;
}
const FingerTableResolution& FingerIkTable::resolution() const {
  return impl_->resolution;
}

Eigen::Vector3d FingerIkTable::anglesOf(std::size_t index) const {
  const auto nf = static_cast<std::size_t>(impl_->resolution.flexion_bins);
  const std::size_t im = index % nf;
  const std::size_t ip = (index / nf) % nf;
  const std::size_t ia = index / (nf * nf);
  return impl_->geometry.lower_rad +
         Eigen::Vector3d(static_cast<double>(ia), static_cast<double>(ip), static_cast<double>(im))
             .cwiseProduct(impl_->step_rad);
}

Eigen::Vector3f FingerIkTable::positionOf(std::size_t index) const {
  const float* p = &impl_->cloud.xyz[3 * index];
  return {p[0], p[1], p[2]};
}

std::size_t FingerIkTable::nearest(const Eigen::Vector3d& tip_m, double* distance_m) const {
  const Eigen::Vector3f query = tip_m.cast<float>();
  std::uint32_t index = 0;
  float distance2 = 0.0F;
  nanoflann::KNNResultSet<float, std::uint32_t> result(1);
  result.init(&index, &distance2);
  impl_->tree->findNeighbors(result, query.data(), nanoflann::SearchParams());
  if (distance_m != nullptr) {
    *distance_m = std::sqrt(static_cast<double>(distance2));
  }
  return index;
}

FingerIkResult FingerIkTable::refine(const Eigen::Vector3d& tip_m,
                                     const Eigen::Vector3d& q0) const {
  return solveFingerIterative(impl_->geometry, tip_m, q0, impl_->refine);
}

FingerIkResult FingerIkTable::solve(const Eigen::Vector3d& tip_m) const {
  FingerIkResult best = refine(tip_m, anglesOf(nearest(tip_m)));
  best.table_index = nearest(tip_m);
  if (best.reachable) {
    return best;  // the usual case: one query, one refinement
  }
  // Unreachable from the nearest entry: either the target is outside the
  // workspace, or the descent ended on a joint limit while the solution lies
  // on the other posture branch. The two flexion branches meet where the
  // middle joint is straight (mid = 0, a singularity), so near a limit the
  // nearest entry can sit on the wrong side. Refine from further neighbours
  // on a different branch (more than kBranchBins bins away in joint space),
  // then from a fixed spread of flexion postures; keep the closest result.
  constexpr std::size_t kCandidates = 32;
  constexpr std::size_t kMaxNeighbourStarts = 4;
  constexpr double kBranchBins = 3.0;
  std::array<std::uint32_t, kCandidates> indices{};
  std::array<float, kCandidates> distances2{};
  std::array<Eigen::Vector3d, kMaxNeighbourStarts> starts{};
  const Eigen::Vector3f query = tip_m.cast<float>();
  nanoflann::KNNResultSet<float, std::uint32_t> knn(kCandidates);
  knn.init(indices.data(), distances2.data());
  impl_->tree->findNeighbors(knn, query.data(), nanoflann::SearchParams());
  std::size_t tried = 1;
  starts[0] = anglesOf(best.table_index);
  const auto consider = [&](const Eigen::Vector3d& start, std::size_t index) {
    FingerIkResult r = refine(tip_m, start);
    r.table_index = index;
    if (r.error_m < best.error_m) {
      best = r;
    }
    return best.reachable;
  };
  for (std::size_t k = 1; k < knn.size() && tried < kMaxNeighbourStarts; ++k) {
    const Eigen::Vector3d start = anglesOf(indices[k]);
    bool distinct = true;
    for (std::size_t t = 0; t < tried; ++t) {
      distinct =
          distinct &&
          ((start - starts[t]).cwiseQuotient(impl_->step_rad)).cwiseAbs().maxCoeff() > kBranchBins;
    }
    if (!distinct) {
      continue;
    }
    starts[tried++] = start;
    if (consider(start, indices[k])) {
      return best;
    }
  }
  const FingerGeometry& g = impl_->geometry;
  for (const double fp : {0.1, 0.5, 0.9}) {
    for (const double fm : {0.05, 0.3, 0.6, 0.9}) {
      const Eigen::Vector3d start(starts[0][0],
                                  g.lower_rad[1] + fp * (g.upper_rad[1] - g.lower_rad[1]),
                                  g.lower_rad[2] + fm * (g.upper_rad[2] - g.lower_rad[2]));
      if (consider(start, best.table_index)) {
        return best;
      }
    }
  }
  return best;
}

FingerIkResult FingerIkTable::solveFrom(const Eigen::Vector3d& tip_m,
                                        const Eigen::Vector3d& q0) const {
  FingerIkResult warm = refine(tip_m, q0);
  if (warm.reachable) {
    return warm;
  }
  FingerIkResult cold = solve(tip_m);
  return cold.error_m < warm.error_m ? cold : warm;
}

}  // namespace skillsynth::host::kinematics
