#pragma once
// From a dataset's accepted loop closures to corrected submap poses: build the pose graph,
// optimise it, measure the trajectory before and after against the truth when the dataset has
// it, and write the result (JSON, TUM, an HTML page with a top-down SVG). The batch's
// `optimise` and the GUI's trajectory view both run this.
#include <optional>
#include <string>
#include <vector>

#include "loopscope/core/graph/PoseGraphOptimiser.hpp"

namespace loopscope::core {

struct TrajectoryCorrection {
  PoseGraph graph;  ///< vertices hold the navigation poses
  OptimiseResult optimised;
  PoseGraphSettings graphSettings;
  OptimiseSettings optimiseSettings;
  /// Against the truth (every submap has T_world_submap_true): pose by pose, and after the best
  /// rigid fit (absolute trajectory error).
  std::optional<TrajectoryError> before, after, beforeAligned, afterAligned;
  std::size_t loopEdges() const;
  std::size_t gatedEdges() const;
};

Result<TrajectoryCorrection> correctTrajectory(const Manifest& manifest, const PoseGraphSettings& graphSettings = {},
                                               const OptimiseSettings& optimiseSettings = {},
                                               const CancelToken& cancel = {});

/// {"dataset", "settings", "loop_closures": [...], "error": {...}, "submaps": [{id, timestamp,
/// T_world_submap_est, T_world_submap_optimised}]}
std::string correctionToJson(const TrajectoryCorrection& c, const std::string& datasetName);
/// TUM trajectory ("timestamp x y z qx qy qz qw"), optimised poses.
std::string correctionToTum(const TrajectoryCorrection& c);
/// A self-contained HTML page: the error table and a top-down SVG of the navigation, optimised
/// and true trajectories with the loop-closure edges (gated ones dashed red).
std::string correctionToHtml(const TrajectoryCorrection& c, const std::string& datasetName);

/// The graph settings (drift model, unreviewed closures) of a file correctionToJson wrote, so
/// the GUI shows the dataset with the model its last `optimise` run used.
Result<PoseGraphSettings> readCorrectionSettings(const std::string& path);
/// Reads what correctionToJson wrote: submap id -> optimised pose.
Result<std::vector<std::pair<std::string, Eigen::Isometry3d>>> readOptimisedPoses(const std::string& path);

}  // namespace loopscope::core
