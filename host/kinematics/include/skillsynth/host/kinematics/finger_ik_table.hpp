#pragma once
// The Gifu study's finger IK lookup table: fingertip positions of a regular
// grid of (abduction, proximal, middle) angles, stored as float xyz and indexed
// by a KD-tree (nanoflann). A query takes the nearest entry and refines it by
// damped least squares within the joint limits, so the answer is exact to far
// below a bin; an unreachable target yields the closest reachable posture and
// its distance. One table serves the four fingers: targets are expressed in
// the finger frame first (see GifuHandKinematics).
// Build: non-RT, allocates. Queries: const, no allocation, any thread.

#include <Eigen/Core>
#include <cstddef>
#include <memory>

#include "skillsynth/host/kinematics/finger_model.hpp"

namespace skillsynth::host::kinematics {

struct FingerTableResolution {
  int abduction_bins = 70;  ///< the study's figures: 70 x 90 x 90 = 567 000 entries
  int flexion_bins = 90;    ///< for f_prox and for f_mid each
};

struct FingerRefineOptions {
  int max_iterations = 100;
  double tolerance_m = 1e-8;            ///< stop when the tip is this close
  double damping_m = 1e-4;              ///< DLS damping (m): tames the straight-finger singularity
  double reachable_tolerance_m = 1e-6;  ///< above this the target counts as unreachable
};

struct FingerIkResult {
  Eigen::Vector3d q_rad = Eigen::Vector3d::Zero();  ///< (abd, prox, mid), within limits
  double error_m = 0.0;         ///< |tip(q) - target|: the distance to the workspace if unreachable
  bool reachable = false;       ///< error_m <= reachable_tolerance_m
  int iterations = 0;           ///< refinement iterations
  std::size_t table_index = 0;  ///< nearest entry (when the table was used)
};

class FingerIkTable {
 public:
  /// Builds the grid and the KD-tree. Throws std::invalid_argument for bins < 2.
  explicit FingerIkTable(const FingerGeometry& geometry,
                         const FingerTableResolution& resolution = {},
                         const FingerRefineOptions& refine = {});
  ~FingerIkTable();
  FingerIkTable(const FingerIkTable&) = delete;
  FingerIkTable& operator=(const FingerIkTable&) = delete;

  [[nodiscard]] std::size_t size() const;
  /// Bytes held: float positions, KD-tree nodes and its index array.
  [[nodiscard]] std::size_t memoryBytes() const;
  /// Wall time the constructor took (s).
  [[nodiscard]] double buildSeconds() const;
  [[nodiscard]] const FingerGeometry& geometry() const;
  [[nodiscard]] const FingerTableResolution& resolution() const;

  /// Joint angles of entry `index` (rad).
  [[nodiscard]] Eigen::Vector3d anglesOf(std::size_t index) const;
  /// Fingertip position of entry `index` as stored (m, float).
  [[nodiscard]] Eigen::Vector3f positionOf(std::size_t index) const;

  /// Index of the nearest entry to a fingertip position in the finger frame (m);
  /// `distance_m`, when given, receives its distance.
  [[nodiscard]] std::size_t nearest(const Eigen::Vector3d& tip_m,
                                    double* distance_m = nullptr) const;

  /// Nearest entry, then refinement.
  [[nodiscard]] FingerIkResult solve(const Eigen::Vector3d& tip_m) const;

  /// Warm start (trajectories): refine from q0; fall back to the table when
  /// that does not reach the target.
  [[nodiscard]] FingerIkResult solveFrom(const Eigen::Vector3d& tip_m,
                                         const Eigen::Vector3d& q0) const;

  /// Damped least squares from q0 with the joint limits as an active set.
  [[nodiscard]] FingerIkResult refine(const Eigen::Vector3d& tip_m,
                                      const Eigen::Vector3d& q0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Iterative DLS from a fixed seed without the table: the baseline the study
/// compares against (and the thumb-style solver for a finger).
[[nodiscard]] FingerIkResult solveFingerIterative(const FingerGeometry& geometry,
                                                  const Eigen::Vector3d& tip_m,
                                                  const Eigen::Vector3d& seed_rad,
                                                  const FingerRefineOptions& options = {});

}  // namespace skillsynth::host::kinematics
