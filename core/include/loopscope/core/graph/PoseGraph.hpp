#pragma once
// The survey as a pose graph: one vertex per submap (its navigation pose T_world_submap_est),
// odometry edges between submaps consecutive in time (the navigation's relative pose, with a
// drift model for its uncertainty), absolute position priors when the navigation is aided,
// and loop-closure edges from the accepted verdicts (docs/pose-graph.md).
//
// Edge convention: T_from_to maps `to`-submap points into the `from` submap (T_i^-1 T_j), and
// `information` is that of a right perturbation [phi; rho] (rotation first):
// T_i^-1 T_j = T_from_to exp(xi), xi ~ N(0, information^-1). A loop closure's edge runs from its
// target submap to its source submap, so T_from_to = the verdict's T_target_source.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "loopscope/core/alignment/FineCovariance.hpp"
#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/dataset/Dataset.hpp"

namespace loopscope::core {

/// How uncertain the navigation's relative pose between two submaps is. Per axis (1 sigma):
/// translation^2 = floor^2 + (perMetre d)^2 + 2 aided^2 (1 - exp(-dt / tau)), heading^2 =
/// floor^2 + (driftRate dt)^2, roll and pitch constant (an INS observes them from gravity);
/// d = distance travelled, dt = time between them. Defaults: dead-reckoned DVL-INS, 0.5 % of
/// distance travelled and 2 deg/h gyro drift (the simulator's DvlInsErrorModel draws a
/// 0.15 % scale error, 1 mm/s bias and 2 mm/s wander at 0.8 m/s, and a 2 deg/h drift).
struct NavigationDriftModel {
  double translationFloorM = 0.02;
  double translationPerMetre = 0.005;
  double headingFloorDeg = 0.05;
  double headingDriftDegPerHour = 2.0;
  double rollPitchSigmaDeg = 0.05;
  /// > 0: aided navigation (GNSS / USBL): position error is a first-order Gauss-Markov process
  /// of this sigma per horizontal axis (metres) and time constant (s); each submap also gets an
  /// absolute horizontal position prior of this sigma. The simulator's `paper` preset: 0.3 m, 120 s.
  double aidedSigmaM = 0.0;
  double aidedTauS = 120.0;
  /// Absolute depth prior (pressure sensor), metres; <= 0: none. Only with aiding.
  double depthSigmaM = 0.05;

  /// Covariance of the relative pose [phi; rho] over `distanceM` travelled in `dtS` seconds
  /// (the heading error's lateral effect, heading sigma x distance, is added to translation).
  Matrix6d relativeCovariance(double distanceM, double dtS) const;
};

enum class EdgeKind { Odometry, LoopClosure };
std::string toString(EdgeKind k);

struct GraphVertex {
  std::string id;  ///< submap id
  double timestamp = 0.0;
  Eigen::Isometry3d T_world = Eigen::Isometry3d::Identity();  ///< estimate (navigation, or optimised)
  std::optional<Eigen::Isometry3d> T_world_true;
  /// Absolute position prior (aided navigation): position, and its 3x3 covariance (m^2).
  std::optional<Eigen::Vector3d> positionPrior;
  Eigen::Matrix3d positionPriorCovariance = Eigen::Matrix3d::Identity();
};

struct GraphEdge {
  EdgeKind kind = EdgeKind::Odometry;
  std::size_t from = 0, to = 0;  ///< vertex indices
  std::string label;             ///< loop closure id, or "odometry"
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();
  Matrix6d information = Matrix6d::Identity();
  /// Loop closures: the navigation's own uncertainty of this relative pose (drift model over
  /// the time and distance between the two submaps), for the consistency gate.
  std::optional<Matrix6d> navigationCovariance;
};

struct PoseGraph {
  std::vector<GraphVertex> vertices;  ///< in time order
  std::vector<GraphEdge> edges;
  /// Index of the vertex for submap `id`, or -1.
  int indexOf(const std::string& id) const;
};

struct PoseGraphSettings {
  NavigationDriftModel drift;
  /// Loop closures with a rule's verdict the engineer has not reviewed are included too.
  bool includeUnreviewed = true;
  /// Used for an accepted alignment without a covariance: 1 sigma, degrees and metres.
  double defaultLoopSigmaDeg = 0.5, defaultLoopSigmaM = 0.05;
  /// Added to every loop closure's covariance (1 sigma, degrees and metres): what the ICP's
  /// Hessian cannot see, chiefly the submaps' own distortion from navigation drift while they
  /// were built. Measured on the simulated `paper` survey (22 accepted ISS + USC closures,
  /// docs/pose-graph.md): against the truth the Hessian covariance alone gives a mean NEES of
  /// 10,300 (a consistent 6-dof covariance gives 6); with this floor, 6.2.
  double loopFloorSigmaDeg = 0.5, loopFloorSigmaM = 0.05;
};

/// The default settings for `manifest`: its top-level "navigation" (aided_sigma_m, aided_tau_s;
/// written by `build` from the raw survey) sets the aided drift model, else dead reckoning.
PoseGraphSettings poseGraphSettingsFor(const Manifest& manifest);

/// The graph of a dataset: all submaps, odometry in time order, accepted loop closures.
Result<PoseGraph> buildPoseGraph(const Manifest& manifest, const PoseGraphSettings& settings = {});

/// Distance travelled along the graph's time-ordered vertices from vertex a to vertex b, metres.
double distanceAlongChain(const PoseGraph& graph, std::size_t a, std::size_t b);

}  // namespace loopscope::core
