#pragma once
// Pose-graph optimisation of the submap poses (Ceres, Levenberg-Marquardt, sparse Cholesky):
// odometry edges, aided-navigation position priors and loop-closure edges (PoseGraph.hpp).
//
// One wrong accepted closure must not bend the map. Two defences, in this order:
//  1. A consistency gate (the first test of Mangelson et al.'s PCM, ICRA 2018): a closure's
//     innovation against the navigation, xi = log(T_lc^-1 T_nav), with the covariance of both,
//     d^2 = xi^T (C_lc + C_nav)^-1 xi. Above the gate (chi^2 with 6 dof at 99.9 %: 22.46) it is
//     left out and reported.
//  2. A Cauchy loss on every loop-closure edge (scale in sigmas of its own covariance).
// Why not the loss alone: an ICP closure is far more certain than the navigation, and under a
// Cauchy loss a closure wrong by e still pulls the map by about x with x (e - x) = c^2 s_nav^2
// (0.56 m for e = 2 m, c = 3, s_nav = 0.3 m); redescending losses need a start the wrong closure
// does not already satisfy. docs/pose-graph.md has the measurements.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "loopscope/core/base/Progress.hpp"
#include "loopscope/core/graph/PoseGraph.hpp"

namespace loopscope::core {

enum class RobustLoss { None, Huber, Cauchy };
std::string toString(RobustLoss l);
std::optional<RobustLoss> robustLossFromString(const std::string& s);

struct OptimiseSettings {
  RobustLoss loss = RobustLoss::Cauchy;
  double lossScale = 3.0;  ///< sigmas
  /// Chi-square gate on the innovation against the navigation; <= 0: no gate.
  double gateChi2 = 22.46;
  int maxIterations = 200;
};

struct LoopEdgeReport {
  std::string label;
  double innovationChi2 = -1.0;  ///< d^2 against the navigation (-1: no navigation covariance)
  bool gated = false;            ///< left out by the gate
  double residualSigmas = 0.0;   ///< whitened residual norm at the solution
  double weight = 1.0;           ///< the robust loss's weight at the solution (1 = fully used)
};

struct OptimiseResult {
  std::vector<Eigen::Isometry3d> T_world;  ///< per vertex, the graph's order
  double initialCost = 0.0, finalCost = 0.0;
  int iterations = 0;
  bool converged = false;
  std::string message;  ///< the solver's one-line report
  std::vector<LoopEdgeReport> loops;
  double elapsedMs = 0.0;
};

/// Optimises `graph`. Errors: an empty graph, no loop closures and no priors to act on, a
/// cancelled run, or a solver failure (with its message).
Result<OptimiseResult> optimisePoseGraph(const PoseGraph& graph, const OptimiseSettings& settings = {},
                                         const CancelToken& cancel = {});

struct TrajectoryError {
  std::size_t poses = 0;
  double meanTranslationM = 0.0, rmsTranslationM = 0.0, maxTranslationM = 0.0;
  double meanRotationDeg = 0.0, maxRotationDeg = 0.0;
};
/// Error of `estimate` against `truth` pose by pose; with `alignFirst`, after the rigid motion
/// that best fits the estimated positions onto the true ones (the absolute trajectory error).
TrajectoryError trajectoryError(const std::vector<Eigen::Isometry3d>& estimate,
                                const std::vector<Eigen::Isometry3d>& truth, bool alignFirst);

}  // namespace loopscope::core
