#include "loopscope/core/pipeline/PipelineSession.hpp"

#include <chrono>

#include "cloud/CancelScope.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"

namespace loopscope::core {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}
Status cancelledStatus() {
  return makeError(ErrorCode::Cancelled, "cancelled");
}

Eigen::Isometry3d translation(const Eigen::Vector3d& v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = v;
  return T;
}

/// Where a far cloud is solved: its mean rounded to a multiple of 1024 m (subtracting such a
/// power-of-two multiple from a float coordinate is exact), or zero within 512 m of its frame's
/// origin, so data near the origin are solved exactly as given.
Eigen::Vector3d localOrigin(const Cloud& c) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const auto& p : c.points)
    if (p.allFinite()) sum += p.cast<double>(), ++n;
  if (n == 0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d mean = sum / double(n);
  if (mean.cwiseAbs().maxCoeff() < 512.0) return Eigen::Vector3d::Zero();
  return ((mean / 1024.0).array().round() * 1024.0).matrix();
}

Cloud shifted(const Cloud& c, const Eigen::Vector3d& d) {
  Cloud out = c;
  for (auto& p : out.points) p = (p.cast<double>() - d).cast<float>();
  return out;
}

std::string canonicalOr(const Result<std::string>& r, const std::string& given) {
  return r ? *r : given;
}

}  // namespace

/// The inputs as given and, for clouds far from their frame's origin, the shifted copies the
/// stages run on (see runAlignmentPipeline).
struct PipelineSession::Inputs {
  Cloud source, target;
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> truth;
  Eigen::Vector3d ds = Eigen::Vector3d::Zero(), dt = Eigen::Vector3d::Zero();
  std::optional<Cloud> localSource, localTarget;
  Eigen::Isometry3d localPrior = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> localTruth;

  const Cloud& src() const { return localSource ? *localSource : source; }
  const Cloud& tgt() const { return localTarget ? *localTarget : target; }
  Eigen::Isometry3d toLocal(const Eigen::Isometry3d& T) const { return translation(-dt) * T * translation(ds); }
  Eigen::Isometry3d fromLocal(const Eigen::Isometry3d& T) const { return translation(dt) * T * translation(-ds); }
  void cellsFromLocal(SelfConsistencyResult& c) const {
    for (auto& cell : c.cells) cell.center += dt.head<2>();
  }
};

PipelineSession::PipelineSession() = default;
PipelineSession::~PipelineSession() = default;

const Cloud& PipelineSession::source() const {
  static const Cloud empty;
  return inputs_ ? inputs_->source : empty;
}
const Cloud& PipelineSession::target() const {
  static const Cloud empty;
  return inputs_ ? inputs_->target : empty;
}

Status PipelineSession::setInputs(Cloud source, Cloud target, const Eigen::Isometry3d& prior,
                                  const std::optional<Eigen::Isometry3d>& truth) {
  if (countFinite(source) == 0) return makeError(ErrorCode::Empty, "the source cloud has no valid points");
  if (countFinite(target) == 0) return makeError(ErrorCode::Empty, "the target cloud has no valid points");
  if (!prior.matrix().allFinite()) return makeError(ErrorCode::InvalidInput, "the prior pose is not finite");
  auto in = std::make_unique<Inputs>();
  in->ds = localOrigin(source);
  in->dt = localOrigin(target);
  in->source = std::move(source);
  in->target = std::move(target);
  in->prior = prior;
  in->truth = truth;
  if (!in->ds.isZero() || !in->dt.isZero()) {
    // Far from their frames' origin (survey coordinates): solve about a local origin, so that
    // rotations are not estimated about a point kilometres away, then map the poses back.
    in->localSource = shifted(in->source, in->ds);
    in->localTarget = shifted(in->target, in->dt);
  }
  in->localPrior = in->toLocal(prior);
  if (truth) in->localTruth = in->toLocal(*truth);
  inputs_ = std::move(in);
  cache_.reset();
  clearFrom(SessionStage::Detect);
  return Status::ok();
}

void PipelineSession::setSettings(const PipelineSettings& settings) {
  const auto first = firstAffectedStage(settings_, settings);
  settings_ = settings;
  if (first) markStaleFrom(*first);
}

void PipelineSession::markStaleFrom(SessionStage stage) {
  for (int s = static_cast<int>(stage); s < kSessionStageCount; ++s)
    if (state_[s] == StageState::Done) state_[s] = StageState::Stale;
}

void PipelineSession::clearFrom(SessionStage stage) {
  const int first = static_cast<int>(stage);
  for (int s = first; s < kSessionStageCount; ++s) {
    state_[s] = StageState::NotRun;
    message_[s].clear();
    ms_[s] = 0.0;
  }
  PipelineResult& r = result_;
  if (first <= static_cast<int>(SessionStage::Detect)) r.features = FeatureMatchResult{};
  const auto reopen = [&](std::initializer_list<FeatureOutcome> outcomes) {
    for (FeatureOutcome o : outcomes)
      if (r.features.outcome == o) r.features.outcome = FeatureOutcome::Ok, r.features.message.clear();
  };
  if (first <= static_cast<int>(SessionStage::Describe)) {
    reopen({FeatureOutcome::NoValidDescriptors, FeatureOutcome::NoMatches});
    descriptors_ = {};
    r.features.source.validDescriptors = r.features.source.invalidDescriptors = 0;
    r.features.target.validDescriptors = r.features.target.invalidDescriptors = 0;
    r.features.timings.descriptionMs = r.features.timings.descriptionWorkMs = 0.0;
    r.features.timings.descriptionShared = false;
  }
  if (first <= static_cast<int>(SessionStage::Match)) {
    reopen({FeatureOutcome::NoMatches});
    r.features.correspondences.clear();
    r.features.timings.matchingMs = 0.0;
  }
  if (first <= static_cast<int>(SessionStage::Coarse)) {
    r.coarse = CoarseResult{};
    r.matchingFailed = true;
    r.failure.clear();
    r.recall = 0.0;
    r.coarseVsPrior = PoseError{};
    r.coarseVsTruth.reset();
    r.priorVsTruth.reset();
    r.consistencyInitial = r.consistencyCoarse = SelfConsistencyResult{};
    if (inputs_) r.T_target_source = inputs_->prior;
  }
  r.fine.reset();
  r.fineCovariance.reset();
  r.fineFromPrior = false;
  r.fineVsPrior = PoseError{};
  r.fineVsTruth.reset();
  r.consistencyFine = SelfConsistencyResult{};
  if (first > static_cast<int>(SessionStage::Coarse) && inputs_) {
    const bool coarseOk = !r.matchingFailed && r.coarse.valid;
    r.T_target_source = coarseOk ? r.coarse.T_target_source : inputs_->prior;
  }
  finishTimings();
}

std::optional<SessionStage> PipelineSession::nextStage() const {
  for (int s = 0; s <= static_cast<int>(lastStage()); ++s)
    if (state_[s] != StageState::Done) return static_cast<SessionStage>(s);
  return std::nullopt;
}

Status PipelineSession::run(SessionStage stage, const StageCallbacks& cb) {
  if (!inputs_) return makeError(ErrorCode::InvalidInput, "open a loop closure or two clouds first");
  for (int s = 0; s < static_cast<int>(stage); ++s) {
    if (state_[s] != StageState::Done)
      return makeError(ErrorCode::InvalidInput, std::string("run ") + toString(static_cast<SessionStage>(s)) +
                                                    " first" +
                                                    (state_[s] == StageState::Stale ? " (its settings changed)" : ""));
  }
  if (cb.cancel.cancelled()) return cancelledStatus();
  clearFrom(stage);
  const auto t0 = Clock::now();
  Status st;
  switch (stage) {
    case SessionStage::Detect:
      st = runDetect(cb);
      break;
    case SessionStage::Describe:
      st = runDescribe(cb);
      break;
    case SessionStage::Match:
      st = runMatch();
      break;
    case SessionStage::Coarse:
      st = runCoarse(cb);
      break;
    case SessionStage::Fine:
      st = runFine(cb);
      break;
  }
  if (!st || cb.cancel.cancelled()) {
    clearFrom(stage);  // never a cancelled or broken stage's partial result
    return st ? cancelledStatus() : st;
  }
  ms_[static_cast<int>(stage)] = msSince(t0);
  state_[static_cast<int>(stage)] = StageState::Done;
  finishTimings();
  return Status::ok();
}

Status PipelineSession::runThrough(std::optional<SessionStage> last, const StageCallbacks& cb) {
  const SessionStage end = last.value_or(lastStage());
  while (auto next = nextStage()) {
    if (*next > end) break;
    if (Status st = run(*next, cb); !st) return st;
  }
  return Status::ok();
}

void PipelineSession::setMatchedFeatures(FeatureMatchResult features) {
  clearFrom(SessionStage::Detect);
  result_.features = std::move(features);
  for (auto s : {SessionStage::Detect, SessionStage::Describe, SessionStage::Match})
    state_[static_cast<int>(s)] = StageState::Done;
  ms_[0] = result_.features.timings.normalsMs + result_.features.timings.detectionMs;
  ms_[1] = result_.features.timings.descriptionMs;
  ms_[2] = result_.features.timings.matchingMs;
  if (!result_.features.ok()) message_[0] = result_.features.message;
  finishTimings();
}

Status PipelineSession::runDetect(const StageCallbacks& cb) {
  // Normals and keypoints are kept per detector while the normal and detector settings stay.
  if (!cache_ || cache_->settings().toJson() != settings_.features.toJson())
    cache_ = std::make_unique<FeatureCache>(inputs_->src(), inputs_->tgt(), settings_.features);
  reportProgress(cb.progress, 0.0, "normals and keypoints");
  auto r = cache_->detect(settings_.detector, settings_.descriptor, cb.cancel, cb.progress);
  if (!r) return r.status();
  result_.features = std::move(*r);
  if (!result_.features.ok()) message_[0] = result_.features.message;
  reportProgress(cb.progress, 1.0, "keypoints detected");
  return Status::ok();
}

Status PipelineSession::runDescribe(const StageCallbacks& cb) {
  FeatureMatchResult& f = result_.features;
  if (f.outcome == FeatureOutcome::NoKeypoints) {
    message_[1] = "skipped: " + f.message;
    return Status::ok();
  }
  if (!cache_) return makeError(ErrorCode::InvalidInput, "run Detect first");
  f.descriptor = canonicalOr(canonicalDescriptorName(settings_.descriptor), settings_.descriptor);
  reportProgress(cb.progress, 0.0, "descriptors");
  auto ds = cache_->describe(f, settings_.features, cb.cancel, cb.progress);
  if (!ds) return ds.status();
  descriptors_ = std::move(*ds);
  if (f.outcome == FeatureOutcome::NoValidDescriptors) message_[1] = f.message;
  reportProgress(cb.progress, 1.0, "descriptors computed");
  return Status::ok();
}

Status PipelineSession::runMatch() {
  FeatureMatchResult& f = result_.features;
  if (f.outcome != FeatureOutcome::Ok) {
    message_[2] = "skipped: " + f.message;
    return Status::ok();
  }
  FeatureCache::matchDescribed(f, descriptors_, settings_.features.matching);
  if (!f.ok()) message_[2] = f.message;
  return Status::ok();
}

Status PipelineSession::runCoarse(const StageCallbacks& cb) {
  CancelScope scope(cb.cancel);  // the consistency maps' searches stop answering once cancelled
  PipelineResult& r = result_;
  const Inputs& in = *inputs_;
  if (in.truth) r.priorVsTruth = poseError(in.localPrior, *in.localTruth);
  if (r.features.ok()) {
    reportProgress(cb.progress, 0.0, "coarse alignment");
    // The solver estimates whenever 3 inliers fix a pose; the success criterion then decides.
    CoarseSettings solver = settings_.coarse;
    solver.minInliers = 3;
    r.coarse = alignCoarse(toPointCorrespondences(r.features, in.src(), in.tgt()), solver, cb.cancel);
    if (cb.cancel.cancelled()) return cancelledStatus();
    r.failure = r.coarse.reason;
    if (r.coarse.valid) {
      r.coarseVsPrior = poseError(r.coarse.T_target_source, in.localPrior);
      if (in.truth) r.coarseVsTruth = poseError(r.coarse.T_target_source, *in.localTruth);
      const std::string why = settings_.success.rejection(r.coarse.finalInliers.size(), r.coarseVsPrior);
      r.matchingFailed = !why.empty();
      if (r.matchingFailed) r.failure = "feature matching failed: " + why;
    }
    r.coarse.matchingFailed = r.matchingFailed;
    if (r.matchingFailed) r.coarse.reason = r.failure;
    r.recall = modifiedRecall(r.coarse.finalInliers.size(), r.features.correspondences.size());
  } else {
    r.failure = r.features.message.empty() ? toString(r.features.outcome) : r.features.message;
    r.coarse.reason = r.failure;
  }
  const bool coarseOk = !r.matchingFailed && r.coarse.valid;
  const Eigen::Isometry3d localCoarse = r.coarse.T_target_source;
  localCoarse_ = localCoarse;
  if (settings_.computeConsistency) {
    reportProgress(cb.progress, 0.8, "self-consistency error");
    r.consistencyInitial = selfConsistencyError(in.tgt(), in.src(), in.localPrior, settings_.consistency);
    in.cellsFromLocal(r.consistencyInitial);
    if (coarseOk) {
      r.consistencyCoarse = selfConsistencyError(in.tgt(), in.src(), localCoarse, settings_.consistency);
      in.cellsFromLocal(r.consistencyCoarse);
    }
    if (cb.cancel.cancelled()) return cancelledStatus();
  }
  if (r.coarse.valid) r.coarse.T_target_source = in.fromLocal(localCoarse);
  r.T_target_source = coarseOk ? r.coarse.T_target_source : in.prior;
  if (!coarseOk) message_[3] = r.failure.empty() ? "no coarse estimate" : r.failure;
  reportProgress(cb.progress, 1.0, "coarse alignment done");
  return Status::ok();
}

Status PipelineSession::runFine(const StageCallbacks& cb) {
  CancelScope scope(cb.cancel);  // ICP's, the covariance's and the consistency map's searches too
  PipelineResult& r = result_;
  const Inputs& in = *inputs_;
  const bool coarseOk = !r.matchingFailed && r.coarse.valid;
  const Eigen::Isometry3d init = coarseOk ? localCoarse_ : in.localPrior;
  FineIterationFn icp;
  if (cb.onIcpIteration) {
    icp = [&](int it, double rms, std::size_t n, const Eigen::Isometry3d& T) {
      cb.onIcpIteration(it, rms, n, in.fromLocal(T));
    };
  }
  reportProgress(cb.progress, 0.0, "fine alignment");
  r.fineFromPrior = !coarseOk;
  const FineSettings used = fineSettingsFor(settings_.fine, in.tgt());
  FineResult f = alignFine(in.src(), in.tgt(), init, used, icp, cb.cancel);
  if (f.cancelled || cb.cancel.cancelled()) return cancelledStatus();
  Eigen::Isometry3d localFinal = init;
  if (f.valid) {
    localFinal = f.T_target_source;
    r.fineVsPrior = poseError(f.T_target_source, in.localPrior);
    if (in.truth) r.fineVsTruth = poseError(f.T_target_source, *in.localTruth);
    if (settings_.computeCovariance) {
      reportProgress(cb.progress, 0.8, "covariance");
      FineCovarianceSettings cs;
      cs.maxCorrespondenceDistanceM = used.maxCorrespondenceDistanceM;
      cs.kernelScaleM = used.kernelScaleMinM;
      cs.normalRadiusM = used.normalRadiusM;
      FineCovariance c = estimateFineCovariance(in.src(), in.tgt(), f.T_target_source, cs);
      if (cb.cancel.cancelled()) return cancelledStatus();
      // A left perturbation in the target frame moves with the target's shift: Ad(shift).
      if (c.valid && !in.dt.isZero()) c.covariance = toRightPerturbation(c.covariance, translation(in.dt).inverse());
      r.fineCovariance = c;
    }
  } else {
    message_[4] = "ICP invalid: " + f.reason;
  }
  if (settings_.computeConsistency && f.valid) {
    reportProgress(cb.progress, 0.9, "self-consistency error");
    r.consistencyFine = selfConsistencyError(in.tgt(), in.src(), localFinal, settings_.consistency);
    in.cellsFromLocal(r.consistencyFine);
  }
  if (cb.cancel.cancelled()) return cancelledStatus();
  f.T_target_source = in.fromLocal(f.T_target_source);
  if (f.valid) r.T_target_source = f.T_target_source;
  r.fine = std::move(f);
  reportProgress(cb.progress, 1.0, "fine alignment done");
  return Status::ok();
}

void PipelineSession::finishTimings() {
  PipelineTimings& t = result_.timings;
  const StageTimings& f = result_.features.timings;
  t.extractionMs = f.normalsMs + f.detectionMs + f.descriptionMs;
  t.matchingMs = f.matchingMs;
  t.coarseMs = result_.coarse.totalMs;
  t.fineMs = result_.fine ? result_.fine->elapsedMs : 0.0;
  // The features' own total (shared stages counted as if computed here) + alignment time.
  t.totalMs = f.totalMs + ms_[static_cast<int>(SessionStage::Coarse)] + ms_[static_cast<int>(SessionStage::Fine)];
}

}  // namespace loopscope::core
