#include "loopscope/core/graph/TrajectoryCorrection.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "base/JsonUtil.hpp"
#include "loopscope/core/base/AtomicFile.hpp"

namespace loopscope::core {
using json_util::json;

std::size_t TrajectoryCorrection::loopEdges() const {
  return optimised.loops.size();
}
std::size_t TrajectoryCorrection::gatedEdges() const {
  return std::size_t(
      std::count_if(optimised.loops.begin(), optimised.loops.end(), [](const auto& l) { return l.gated; }));
}

Result<TrajectoryCorrection> correctTrajectory(const Manifest& manifest, const PoseGraphSettings& gs,
                                               const OptimiseSettings& os, const CancelToken& cancel) {
  auto graph = buildPoseGraph(manifest, gs);
  if (!graph) return graph.status();
  TrajectoryCorrection c;
  c.graph = std::move(graph).value();
  c.graphSettings = gs;
  c.optimiseSettings = os;
  auto r = optimisePoseGraph(c.graph, os, cancel);
  if (!r) return r.status();
  c.optimised = std::move(r).value();
  std::vector<Eigen::Isometry3d> nav, truth;
  bool allTrue = true;
  for (const auto& v : c.graph.vertices) {
    nav.push_back(v.T_world);
    if (v.T_world_true)
      truth.push_back(*v.T_world_true);
    else
      allTrue = false;
  }
  if (allTrue) {
    c.before = trajectoryError(nav, truth, false);
    c.after = trajectoryError(c.optimised.T_world, truth, false);
    c.beforeAligned = trajectoryError(nav, truth, true);
    c.afterAligned = trajectoryError(c.optimised.T_world, truth, true);
  }
  return c;
}

namespace {
json errorJson(const std::optional<TrajectoryError>& e) {
  if (!e) return nullptr;
  return {{"poses", e->poses},
          {"mean_translation_m", e->meanTranslationM},
          {"rms_translation_m", e->rmsTranslationM},
          {"max_translation_m", e->maxTranslationM},
          {"mean_rotation_deg", e->meanRotationDeg},
          {"max_rotation_deg", e->maxRotationDeg}};
}
}  // namespace

std::string correctionToJson(const TrajectoryCorrection& c, const std::string& name) {
  const NavigationDriftModel& d = c.graphSettings.drift;
  json loops = json::array();
  for (const auto& l : c.optimised.loops)
    loops.push_back({{"id", l.label},
                     {"innovation_chi2", l.innovationChi2},
                     {"gated", l.gated},
                     {"residual_sigmas", l.residualSigmas},
                     {"weight", l.weight}});
  json submaps = json::array();
  for (std::size_t i = 0; i < c.graph.vertices.size(); ++i) {
    const auto& v = c.graph.vertices[i];
    submaps.push_back({{"id", v.id},
                       {"timestamp", v.timestamp},
                       {"T_world_submap_est", json_util::poseToJson(v.T_world)},
                       {"T_world_submap_optimised", json_util::poseToJson(c.optimised.T_world[i])}});
  }
  json j = {{"format", "loopscope-optimised-trajectory"},
            {"version", 1},
            {"dataset", name},
            {"settings",
             {{"drift",
               {{"translation_floor_m", d.translationFloorM},
                {"translation_per_metre", d.translationPerMetre},
                {"heading_floor_deg", d.headingFloorDeg},
                {"heading_drift_deg_per_h", d.headingDriftDegPerHour},
                {"roll_pitch_sigma_deg", d.rollPitchSigmaDeg},
                {"aided_sigma_m", d.aidedSigmaM},
                {"aided_tau_s", d.aidedTauS},
                {"depth_sigma_m", d.depthSigmaM}}},
              {"include_unreviewed", c.graphSettings.includeUnreviewed},
              {"loss", toString(c.optimiseSettings.loss)},
              {"loss_scale_sigmas", c.optimiseSettings.lossScale},
              {"gate_chi2", c.optimiseSettings.gateChi2}}},
            {"solver",
             {{"initial_cost", c.optimised.initialCost},
              {"final_cost", c.optimised.finalCost},
              {"iterations", c.optimised.iterations},
              {"converged", c.optimised.converged},
              {"message", c.optimised.message},
              {"elapsed_ms", c.optimised.elapsedMs}}},
            {"loop_closures", loops},
            {"error_vs_truth",
             {{"navigation", errorJson(c.before)},
              {"optimised", errorJson(c.after)},
              {"navigation_aligned", errorJson(c.beforeAligned)},
              {"optimised_aligned", errorJson(c.afterAligned)}}},
            {"submaps", submaps}};
  return j.dump(2) + "\n";
}

std::string correctionToTum(const TrajectoryCorrection& c) {
  std::ostringstream os;
  os << std::setprecision(12);
  os << "# timestamp x y z qx qy qz qw (loopscope optimised submap poses, T_world_submap)\n";
  for (std::size_t i = 0; i < c.graph.vertices.size(); ++i) {
    const Eigen::Isometry3d& T = c.optimised.T_world[i];
    Eigen::Quaterniond q(T.rotation());
    q.normalize();
    const Eigen::Vector3d t = T.translation();
    os << c.graph.vertices[i].timestamp << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y()
       << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  return os.str();
}

Result<PoseGraphSettings> readCorrectionSettings(const std::string& path) {
  return json_util::guardJson(path, [&]() -> Result<PoseGraphSettings> {
    auto text = readWholeFile(path);
    if (!text) return text.status();
    const json j = json::parse(*text, nullptr, false);
    if (!j.is_object() || !j.contains("settings") || !j["settings"].is_object() || !j["settings"].contains("drift"))
      return makeError(ErrorCode::InvalidInput, path + ": not a loopscope optimised trajectory");
    PoseGraphSettings s;
    const json& d = j["settings"]["drift"];
    NavigationDriftModel& m = s.drift;
    try {
      m.translationFloorM = d.value("translation_floor_m", m.translationFloorM);
      m.translationPerMetre = d.value("translation_per_metre", m.translationPerMetre);
      m.headingFloorDeg = d.value("heading_floor_deg", m.headingFloorDeg);
      m.headingDriftDegPerHour = d.value("heading_drift_deg_per_h", m.headingDriftDegPerHour);
      m.rollPitchSigmaDeg = d.value("roll_pitch_sigma_deg", m.rollPitchSigmaDeg);
      m.aidedSigmaM = d.value("aided_sigma_m", m.aidedSigmaM);
      m.aidedTauS = d.value("aided_tau_s", m.aidedTauS);
      m.depthSigmaM = d.value("depth_sigma_m", m.depthSigmaM);
      s.includeUnreviewed = j["settings"].value("include_unreviewed", true);
    } catch (const json::exception&) {
      return makeError(ErrorCode::InvalidInput, path + ": a drift setting is not a number");
    }
    for (double v : {m.translationFloorM, m.translationPerMetre, m.headingFloorDeg, m.headingDriftDegPerHour,
                     m.rollPitchSigmaDeg, m.aidedSigmaM, m.aidedTauS, m.depthSigmaM})
      if (!std::isfinite(v) || v < 0)
        return makeError(ErrorCode::InvalidInput, path + ": drift settings must be finite and >= 0");
    return s;
  });
}

Result<std::vector<std::pair<std::string, Eigen::Isometry3d>>> readOptimisedPoses(const std::string& path) {
  return json_util::guardJson(path, [&]() -> Result<std::vector<std::pair<std::string, Eigen::Isometry3d>>> {
    auto text = readWholeFile(path);
    if (!text) return text.status();
    const json j = json::parse(*text, nullptr, false);
    if (!j.is_object() || j.value("format", "") != "loopscope-optimised-trajectory" || !j.contains("submaps") ||
        !j["submaps"].is_array())
      return makeError(ErrorCode::InvalidInput, path +
                                                    ": not a loopscope optimised trajectory (write one with "
                                                    "'loopscope-batch optimise')");
    std::vector<std::pair<std::string, Eigen::Isometry3d>> out;
    std::string why;
    for (const auto& s : j["submaps"]) {
      if (!s.is_object() || !s.contains("id") || !s["id"].is_string() || !s.contains("T_world_submap_optimised"))
        return makeError(ErrorCode::InvalidInput, path + ": a submap entry lacks id or T_world_submap_optimised");
      auto T = json_util::poseFromJson(s["T_world_submap_optimised"], why);
      if (!T) return makeError(ErrorCode::InvalidInput, path + ": submap " + s["id"].get<std::string>() + ": " + why);
      out.emplace_back(s["id"].get<std::string>(), *T);
    }
    return out;
  });
}

}  // namespace loopscope::core
