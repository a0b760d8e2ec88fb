#pragma once
// Pre-filled verdicts: a rule the batch applies to a pipeline run so the engineer reviews a
// proposal instead of starting from nothing (`loopscope-batch verdicts`). A rule's verdict is
// stored with reviewed = false until the engineer confirms or changes it in the GUI.
#include <string>

#include "loopscope/core/dataset/LoopVerdict.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"

namespace loopscope::core {

struct VerdictRule {
  /// Fewest final coarse inliers (the pipeline's success criterion must also accept the match).
  std::size_t minInliers = 10;
  /// Largest self-consistency error after fine alignment, metres; <= 0: not checked.
  double maxConsistencyM = 0.05;
  /// The fine alignment must have run, started from an accepted coarse result, and be valid.
  bool requireFine = true;
  /// "rule: inliers >= 10, fine valid, consistency <= 0.05 m"
  std::string describe() const;
};

struct RuleDecision {
  VerdictDecision decision = VerdictDecision::Rejected;
  std::string why;  ///< the first test that failed, or "all tests pass"
};
RuleDecision applyRule(const VerdictRule& rule, const PipelineResult& result);

/// What a verdict stores about the run: the final pose, methods, inliers, consistency error,
/// covariance (when the run computed it), time and settings.
AlignmentRecord alignmentRecord(const PipelineResult& result, const PipelineSettings& settings);

}  // namespace loopscope::core
