#include "loopscope/widgets/categorise/AlignmentTracker.hpp"

#include "loopscope/core/alignment/AlignmentParameters.hpp"
#include "loopscope/widgets/workers/PipelineWorker.hpp"

namespace loopscope::widgets {

AlignmentTracker::AlignmentTracker(PipelineWorker* w, std::function<core::PipelineSettings()> settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)) {
  connect(w, &PipelineWorker::inputsLoaded, this, [this] { reset(); });
  connect(w, &PipelineWorker::busy, this, [this](Stage s) {
    if (s <= Stage::Coarse) coarseOk_ = false;
    if (s <= Stage::Fine) fineOk_ = fineRan_ = false, record_.covariance.reset(), record_.consistencyErrorM = -1.0;
  });
  connect(w, &PipelineWorker::coarseReady, this, [this](const core::CoarseResult& c, double, const auto&, const auto&) {
    coarseOk_ = c.valid && !c.matchingFailed;
    const core::PipelineSettings s = settings_();
    record_.detector = s.detector;
    record_.descriptor = s.descriptor;
    record_.profile = core::toString(s.features.profile);
    record_.coarseMethod = core::toString(s.coarse.method);
    record_.fineMethod = s.runFine ? core::toString(s.fine.method) : "none";
    record_.coarseInliers = c.valid ? c.finalInliers.size() : 0;
    record_.alignmentMs = c.totalMs;
    if (coarseOk_) record_.T_target_source = c.T_target_source;
  });
  connect(w, &PipelineWorker::fineReady, this, [this](const core::FineResult& f, const auto&, const auto&) {
    fineRan_ = true;
    fineOk_ = f.valid;
    record_.fineValid = f.valid;
    record_.fineRmsM = f.rmsM;
    record_.alignmentMs += f.elapsedMs;
    if (f.valid) record_.T_target_source = f.T_target_source;
  });
  connect(w, &PipelineWorker::covarianceReady, this, [this](const core::FineCovariance& c) {
    if (c.valid) record_.covariance = c.covariance;
  });
  connect(w, &PipelineWorker::consistencyReady, this,
          [this](PoseKind pose, const core::SelfConsistencyResult& r, double) {
            if ((pose == PoseKind::Fine || (pose == PoseKind::Coarse && !fineRan_)) && r.valid)
              record_.consistencyErrorM = r.meanM;
          });
}

void AlignmentTracker::reset() {
  record_ = {};
  coarseOk_ = fineOk_ = fineRan_ = false;
}

std::optional<core::AlignmentRecord> AlignmentTracker::current() const {
  // A fine result started from the prior (coarse failed) is still an alignment the engineer may judge.
  if (fineOk_ || (coarseOk_ && !fineRan_)) return record_;
  return std::nullopt;
}

}  // namespace loopscope::widgets
