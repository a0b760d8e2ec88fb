#include "loopscope/core/pipeline/AlignmentPipeline.hpp"

#include <algorithm>
#include <chrono>

#include "loopscope/core/alignment/AlignmentParameters.hpp"
#include "loopscope/core/pipeline/PipelineSession.hpp"

namespace loopscope::core {

Correspondences toPointCorrespondences(const FeatureMatchResult& f, const Cloud& source, const Cloud& target) {
  Correspondences c;
  c.src.reserve(f.correspondences.size());
  c.tgt.reserve(f.correspondences.size());
  c.descriptorDistance.reserve(f.correspondences.size());
  for (const auto& m : f.correspondences) {
    c.src.push_back(source.points[static_cast<std::size_t>(m.sourceIndex)].cast<double>());
    c.tgt.push_back(target.points[static_cast<std::size_t>(m.targetIndex)].cast<double>());
    c.descriptorDistance.push_back(m.distance);
  }
  return c;
}

FineSettings fineSettingsFor(const FineSettings& fine, const Cloud& target) {
  // On the bunny scans (0.15 m across) the 0.5 m default pulled a 0.75 deg coarse result to
  // 5.1 deg; 0.025 m kept it at 0.16 deg.
  FineSettings out = fine;
  const double diagonal = double(computeBounds(target).extent().norm());
  if (diagonal > 0.0) out.maxCorrespondenceDistanceM = std::min(out.maxCorrespondenceDistanceM, 0.1 * diagonal);
  return out;
}

void applyResolutionDefaults(PipelineSettings& s, double resolutionM) {
  s.coarse.noiseBoundM = kNoiseBoundResolutions * resolutionM;
  s.fine.maxCorrespondenceDistanceM = std::max(s.fine.maxCorrespondenceDistanceM, 10.0 * resolutionM);
  s.consistency.cellSizeM = std::max(0.25, 10.0 * resolutionM);
}

namespace {

/// Each stage's share of one run's progress bar.
ProgressFn stageProgress(const ProgressFn& progress, SessionStage stage) {
  static constexpr double kStart[] = {0.0, 0.3, 0.55, 0.6, 0.8, 1.0};
  if (!progress) return {};
  const int i = static_cast<int>(stage);
  return [&progress, from = kStart[i], to = kStart[i + 1]](double f, const std::string& m) {
    progress(from + (to - from) * f, m);
  };
}

Result<PipelineResult> runSession(PipelineSession& session, const ProgressFn& progress, const CancelToken& cancel,
                                  const FineIterationFn& onIcpIteration) {
  while (auto next = session.nextStage()) {
    StageCallbacks cb{stageProgress(progress, *next), cancel, onIcpIteration};
    if (Status st = session.run(*next, cb); !st) return st;
  }
  reportProgress(progress, 1.0, "done");
  return session.result();
}

}  // namespace

Result<PipelineResult> runAlignmentPipeline(const Cloud& source, const Cloud& target,
                                            const Eigen::Isometry3d& T_target_source_prior,
                                            const std::optional<Eigen::Isometry3d>& T_target_source_true,
                                            const PipelineSettings& s, const ProgressFn& progress,
                                            const CancelToken& cancel, const FineIterationFn& onIcpIteration) {
  PipelineSession session;
  if (Status st = session.setInputs(source, target, T_target_source_prior, T_target_source_true); !st) return st;
  session.setSettings(s);
  return runSession(session, progress, cancel, onIcpIteration);
}

Result<PipelineResult> alignMatchedFeatures(const Cloud& source, const Cloud& target, FeatureMatchResult features,
                                            const Eigen::Isometry3d& T_target_source_prior,
                                            const std::optional<Eigen::Isometry3d>& T_target_source_true,
                                            const PipelineSettings& s, const ProgressFn& progress,
                                            const CancelToken& cancel, const FineIterationFn& onIcpIteration) {
  PipelineSession session;
  if (Status st = session.setInputs(source, target, T_target_source_prior, T_target_source_true); !st) return st;
  session.setSettings(s);
  session.setMatchedFeatures(std::move(features));
  return runSession(session, progress, cancel, onIcpIteration);
}

}  // namespace loopscope::core
