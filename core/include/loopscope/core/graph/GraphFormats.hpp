#pragma once
// A pose graph as text for back ends: g2o (VERTEX_SE3:QUAT / EDGE_SE3:QUAT, what g2o, GTSAM's
// readG2o, Ceres' pose_graph_3d example and most SLAM back ends read) and JSON.
//
// g2o's EDGE_SE3:QUAT error is [t; q.xyz] of T_ij^-1 T_i^-1 T_j, so its information is
// P^-T I P^-1 of ours ([phi; rho], PoseGraph.hpp) with [t; q.xyz] = P [phi; rho] to first order,
// P = [[0, I], [I/2, 0]]. Submap ids, loop-closure ids and the aided-navigation position priors
// (which EDGE_SE3:QUAT cannot express) are written as `#` comment lines that g2o skips:
//   # LOOPSCOPE_VERTEX <index> <submap id> <timestamp>
//   # LOOPSCOPE_EDGE <edge number> <odometry|loop-closure> <label>
//   # LOOPSCOPE_PRIOR <index> x y z  sxx sxy sxz syy syz szz   (covariance, m^2)
#include <string>

#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/graph/PoseGraph.hpp"

namespace loopscope::core {

std::string writeG2o(const PoseGraph& graph);
/// Reads a g2o file (VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX and the comments above; other
/// records are an error naming the line). `origin` names the file in messages.
Result<PoseGraph> parseG2o(const std::string& text, const std::string& origin);

/// {"vertices": [{id, timestamp, T_world, T_world_true?, position_prior?}], "edges": [{kind,
/// from, to, label, T_from_to, information (6x6, [phi; rho])}]}
std::string graphToJson(const PoseGraph& graph);

}  // namespace loopscope::core
