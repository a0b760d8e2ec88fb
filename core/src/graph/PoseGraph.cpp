#include "loopscope/core/graph/PoseGraph.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace loopscope::core {
namespace {

constexpr double kDeg = M_PI / 180.0;

Matrix6d diagonalCovariance(double rotSigmaRad, double transSigmaM) {
  Vector6d d;
  d << Eigen::Vector3d::Constant(rotSigmaRad * rotSigmaRad), Eigen::Vector3d::Constant(transSigmaM * transSigmaM);
  return d.asDiagonal();
}

}  // namespace

std::string toString(EdgeKind k) {
  return k == EdgeKind::Odometry ? "odometry" : "loop-closure";
}

Matrix6d NavigationDriftModel::relativeCovariance(double distanceM, double dtS) const {
  const double d = std::max(0.0, distanceM), dt = std::max(0.0, std::abs(dtS));
  double t2 = translationFloorM * translationFloorM + std::pow(translationPerMetre * d, 2);
  if (aidedSigmaM > 0.0 && aidedTauS > 0.0) t2 += 2.0 * aidedSigmaM * aidedSigmaM * (1.0 - std::exp(-dt / aidedTauS));
  const double heading = std::hypot(headingFloorDeg, headingDriftDegPerHour * dt / 3600.0) * kDeg;
  const double rp = rollPitchSigmaDeg * kDeg;
  t2 += std::pow(heading * d, 2);
  Vector6d v;
  v << rp * rp, rp * rp, heading * heading, t2, t2, t2;
  return v.asDiagonal();
}

int PoseGraph::indexOf(const std::string& id) const {
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (vertices[i].id == id) return int(i);
  return -1;
}

double distanceAlongChain(const PoseGraph& g, std::size_t a, std::size_t b) {
  if (a > b) std::swap(a, b);
  double d = 0.0;
  for (std::size_t i = a; i < b && i + 1 < g.vertices.size(); ++i)
    d += (g.vertices[i + 1].T_world.translation() - g.vertices[i].T_world.translation()).norm();
  return d;
}

PoseGraphSettings poseGraphSettingsFor(const Manifest& manifest) {
  PoseGraphSettings s;
  if (const auto aid = navigationAiding(manifest)) {
    s.drift.aidedSigmaM = aid->first;
    s.drift.aidedTauS = aid->second;
  }
  return s;
}

Result<PoseGraph> buildPoseGraph(const Manifest& manifest, const PoseGraphSettings& s) {
  if (manifest.submaps.empty()) return makeError(ErrorCode::InvalidInput, "the dataset has no submaps");
  PoseGraph g;
  for (const auto& sm : manifest.submaps) {
    if (!sm.T_world_submap_est.matrix().allFinite())
      return makeError(ErrorCode::InvalidInput, "submap '" + sm.id + "': its navigation pose is not finite");
    GraphVertex v;
    v.id = sm.id;
    v.timestamp = sm.timestamp;
    v.T_world = sm.T_world_submap_est;
    v.T_world_true = sm.T_world_submap_true;
    if (s.drift.aidedSigmaM > 0.0) {
      v.positionPrior = sm.T_world_submap_est.translation();
      Eigen::Vector3d var(s.drift.aidedSigmaM, s.drift.aidedSigmaM,
                          s.drift.depthSigmaM > 0.0 ? s.drift.depthSigmaM : 1e6);
      v.positionPriorCovariance = var.cwiseProduct(var).asDiagonal();
    }
    g.vertices.push_back(std::move(v));
  }
  // Time order; submaps with equal timestamps keep the manifest's order.
  std::stable_sort(g.vertices.begin(), g.vertices.end(),
                   [](const GraphVertex& a, const GraphVertex& b) { return a.timestamp < b.timestamp; });
  for (std::size_t i = 0; i + 1 < g.vertices.size(); ++i) {
    const GraphVertex &a = g.vertices[i], &b = g.vertices[i + 1];
    GraphEdge e;
    e.kind = EdgeKind::Odometry;
    e.from = i;
    e.to = i + 1;
    e.label = "odometry";
    e.T_from_to = a.T_world.inverse() * b.T_world;
    const double d = e.T_from_to.translation().norm();
    e.information = informationFromCovariance(s.drift.relativeCovariance(d, b.timestamp - a.timestamp));
    g.edges.push_back(e);
  }
  const Matrix6d floor = diagonalCovariance(s.loopFloorSigmaDeg * kDeg, s.loopFloorSigmaM);
  for (const auto& lc : manifest.loopClosures) {
    if (!lc.verdict || lc.verdict->decision != VerdictDecision::Accepted) continue;
    if (!lc.verdict->reviewed && !s.includeUnreviewed) continue;
    const int from = g.indexOf(lc.targetSubmap), to = g.indexOf(lc.sourceSubmap);
    if (from < 0 || to < 0)
      return makeError(ErrorCode::InvalidInput, "loop closure '" + lc.id + "' names a submap the dataset lacks");
    if (from == to) continue;  // a submap against itself constrains nothing
    GraphEdge e;
    e.kind = EdgeKind::LoopClosure;
    e.from = std::size_t(from);
    e.to = std::size_t(to);
    e.label = lc.id;
    e.T_from_to = lc.verdict->alignment.T_target_source;
    const Matrix6d left = lc.verdict->alignment.covariance
                              ? *lc.verdict->alignment.covariance
                              : diagonalCovariance(s.defaultLoopSigmaDeg * kDeg, s.defaultLoopSigmaM);
    e.information = informationFromCovariance(toRightPerturbation(left, e.T_from_to) + floor);
    const GraphVertex &a = g.vertices[e.from], &b = g.vertices[e.to];
    e.navigationCovariance = s.drift.relativeCovariance(distanceAlongChain(g, e.from, e.to), b.timestamp - a.timestamp);
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace loopscope::core
