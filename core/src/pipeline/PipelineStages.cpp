// The stage names and which settings make which stages stale (PipelineSession.hpp).
#include <tuple>

#include "loopscope/core/pipeline/PipelineSession.hpp"

namespace loopscope::core {
namespace {

bool sameGroup(const FeatureSettings& a, const FeatureSettings& b, const std::string& group) {
  const auto pa = a.parameters(group), pb = b.parameters(group);
  if (pa.size() != pb.size()) return false;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (pa[i].name != pb[i].name || pa[i].value != pb[i].value) return false;
  return true;
}

std::string canonicalOr(const Result<std::string>& r, const std::string& given) {
  return r ? *r : given;
}

auto coarseTie(const CoarseSettings& c) {
  return std::tie(c.method, c.noiseBoundM, c.maxCorrespondences, c.cliqueTimeBudgetMs, c.maxRotationTims, c.gncFactor,
                  c.gncMaxIterations, c.gncCostThreshold, c.refineOnInliers, c.ransacMaxIterations,
                  c.ransacInlierThresholdM);
}
auto fineTie(const FineSettings& f) {
  return std::tie(f.method, f.maxIterations, f.transformEpsilon, f.maxCorrespondenceDistanceM, f.kernelScaleM,
                  f.kernelScaleMinM, f.kernelDecay, f.normalRadiusM);
}
auto successTie(const SuccessCriterion& s) {
  return std::tie(s.minInliers, s.maxRotationVsPriorDeg, s.maxTranslationVsPriorM);
}
auto consistencyTie(const SelfConsistencySettings& c) {
  return std::tie(c.cellSizeM, c.minPointsPerCloud, c.normalRadiusM);
}

}  // namespace

const char* toString(SessionStage stage) {
  switch (stage) {
    case SessionStage::Detect:
      return "Detect";
    case SessionStage::Describe:
      return "Describe";
    case SessionStage::Match:
      return "Match";
    case SessionStage::Coarse:
      return "Coarse";
    case SessionStage::Fine:
      return "Fine";
  }
  return "?";
}

std::optional<SessionStage> firstAffectedStage(const PipelineSettings& a, const PipelineSettings& b) {
  const std::string detA = canonicalOr(canonicalDetectorName(a.detector), a.detector);
  const std::string detB = canonicalOr(canonicalDetectorName(b.detector), b.detector);
  const std::string descA = canonicalOr(canonicalDescriptorName(a.descriptor), a.descriptor);
  const std::string descB = canonicalOr(canonicalDescriptorName(b.descriptor), b.descriptor);
  // Normals feed the detector and the descriptor; SIFT3D's colour choice is in its group.
  if (detA != detB || !sameGroup(a.features, b.features, "normals") || !sameGroup(a.features, b.features, detB))
    return SessionStage::Detect;
  if (descA != descB || !sameGroup(a.features, b.features, descB)) return SessionStage::Describe;
  if (!sameGroup(a.features, b.features, "matching")) return SessionStage::Match;
  if (coarseTie(a.coarse) != coarseTie(b.coarse) || successTie(a.success) != successTie(b.success) ||
      a.computeConsistency != b.computeConsistency || consistencyTie(a.consistency) != consistencyTie(b.consistency))
    return SessionStage::Coarse;
  if (a.runFine != b.runFine || fineTie(a.fine) != fineTie(b.fine) || a.computeCovariance != b.computeCovariance)
    return SessionStage::Fine;
  return std::nullopt;
}

}  // namespace loopscope::core
