#include "loopscope/core/pipeline/VerdictRule.hpp"

#include <sstream>

#include "base/JsonUtil.hpp"
#include "loopscope/core/alignment/AlignmentParameters.hpp"

namespace loopscope::core {

std::string VerdictRule::describe() const {
  std::ostringstream os;
  os << "rule: inliers >= " << minInliers;
  if (requireFine) os << ", fine valid";
  if (maxConsistencyM > 0.0) os << ", consistency <= " << maxConsistencyM << " m";
  return os.str();
}

RuleDecision applyRule(const VerdictRule& rule, const PipelineResult& r) {
  RuleDecision d;
  if (r.matchingFailed || !r.coarse.valid) return d.why = r.failure.empty() ? "feature matching failed" : r.failure, d;
  if (r.coarse.finalInliers.size() < rule.minInliers)
    return d.why = std::to_string(r.coarse.finalInliers.size()) + " inliers < " + std::to_string(rule.minInliers), d;
  if (rule.requireFine) {
    if (!r.fine || !r.fine->valid || r.fineFromPrior)
      return d.why = "fine alignment " + (r.fine ? r.fine->reason : std::string("did not run")), d;
  }
  if (rule.maxConsistencyM > 0.0) {
    const SelfConsistencyResult& c = r.fine && r.fine->valid ? r.consistencyFine : r.consistencyCoarse;
    if (!c.valid) return d.why = "no self-consistency error (no overlap cells)", d;
    if (c.meanM > rule.maxConsistencyM) {
      std::ostringstream os;
      os << "consistency " << c.meanM << " m > " << rule.maxConsistencyM << " m";
      return d.why = os.str(), d;
    }
  }
  d.decision = VerdictDecision::Accepted;
  d.why = "all tests pass";
  return d;
}

AlignmentRecord alignmentRecord(const PipelineResult& r, const PipelineSettings& s) {
  AlignmentRecord a;
  a.T_target_source = r.T_target_source;
  a.detector = r.features.detector.empty() ? s.detector : r.features.detector;
  a.descriptor = r.features.descriptor.empty() ? s.descriptor : r.features.descriptor;
  a.profile = r.features.profile;
  a.coarseMethod = toString(s.coarse.method);
  a.fineMethod = s.runFine ? toString(s.fine.method) : "none";
  a.coarseInliers = r.coarse.valid ? r.coarse.finalInliers.size() : 0;
  a.fineValid = r.fine && r.fine->valid;
  a.fineRmsM = a.fineValid ? r.fine->rmsM : 0.0;
  const SelfConsistencyResult& c = a.fineValid ? r.consistencyFine : r.consistencyCoarse;
  a.consistencyErrorM = c.valid ? c.meanM : -1.0;
  if (r.fineCovariance && r.fineCovariance->valid) a.covariance = r.fineCovariance->covariance;
  a.alignmentMs = r.timings.totalMs;
  json_util::json settings = {{"features", json_util::json::parse(s.features.toJson(), nullptr, false)},
                              {"noise_bound_m", s.coarse.noiseBoundM},
                              {"min_inliers", s.success.minInliers},
                              {"fine_max_correspondence_m", s.fine.maxCorrespondenceDistanceM},
                              {"fine_max_iterations", s.fine.maxIterations}};
  a.settingsJson = settings.dump();
  return a;
}

}  // namespace loopscope::core
