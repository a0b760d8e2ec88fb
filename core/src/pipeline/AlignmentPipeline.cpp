#include "loopscope/core/pipeline/AlignmentPipeline.hpp"

#include <algorithm>
#include <chrono>

#include "loopscope/core/alignment/AlignmentParameters.hpp"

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

namespace {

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

}  // namespace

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

Result<PipelineResult> runAlignmentPipeline(const Cloud& source, const Cloud& target,
                                            const Eigen::Isometry3d& T_target_source_prior,
                                            const std::optional<Eigen::Isometry3d>& T_target_source_true,
                                            const PipelineSettings& s, const ProgressFn& progress,
                                            const CancelToken& cancel, const FineIterationFn& onIcpIteration) {
  const Eigen::Vector3d ds = localOrigin(source), dt = localOrigin(target);
  if (!ds.isZero() || !dt.isZero()) {
    // Far from their frames' origin (survey coordinates): solve about a local origin, so that
    // rotations are not estimated about a point kilometres away, then map the poses back.
    const auto toLocal = [&](const Eigen::Isometry3d& T) { return translation(-dt) * T * translation(ds); };
    const auto fromLocal = [&](const Eigen::Isometry3d& T) { return translation(dt) * T * translation(-ds); };
    FineIterationFn icp;
    if (onIcpIteration) {
      icp = [&](int it, double rms, std::size_t n, const Eigen::Isometry3d& T) {
        onIcpIteration(it, rms, n, fromLocal(T));
      };
    }
    std::optional<Eigen::Isometry3d> truth;
    if (T_target_source_true) truth = toLocal(*T_target_source_true);
    auto r = runAlignmentPipeline(shifted(source, ds), shifted(target, dt), toLocal(T_target_source_prior), truth, s,
                                  progress, cancel, icp);
    if (!r) return r;
    r->T_target_source = fromLocal(r->T_target_source);
    if (r->coarse.valid) r->coarse.T_target_source = fromLocal(r->coarse.T_target_source);
    if (r->fine) r->fine->T_target_source = fromLocal(r->fine->T_target_source);
    // A left perturbation in the target frame moves with the target's shift: Ad(shift).
    if (r->fineCovariance && r->fineCovariance->valid) {
      Eigen::Isometry3d shift = translation(dt);
      r->fineCovariance->covariance = toRightPerturbation(r->fineCovariance->covariance, shift.inverse());
    }
    for (auto* c : {&r->consistencyInitial, &r->consistencyCoarse, &r->consistencyFine})
      for (auto& cell : c->cells) cell.center += dt.head<2>();
    return r;
  }
  const auto start = std::chrono::steady_clock::now();
  // Features take the first 60 % of the progress bar, alignment the rest.
  ProgressFn featureProgress;
  if (progress) featureProgress = [&](double f, const std::string& m) { progress(0.6 * f, m); };
  auto features = matchFeatures(source, target, s.detector, s.descriptor, s.features, featureProgress, cancel);
  if (!features) return features.status();
  auto r = alignMatchedFeatures(source, target, std::move(features).value(), T_target_source_prior,
                                T_target_source_true, s, progress, cancel, onIcpIteration);
  if (r)
    r->timings.totalMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return r;
}

Result<PipelineResult> alignMatchedFeatures(const Cloud& source, const Cloud& target, FeatureMatchResult features,
                                            const Eigen::Isometry3d& T_target_source_prior,
                                            const std::optional<Eigen::Isometry3d>& T_target_source_true,
                                            const PipelineSettings& s, const ProgressFn& progress,
                                            const CancelToken& cancel, const FineIterationFn& onIcpIteration) {
  const auto start = std::chrono::steady_clock::now();
  PipelineResult r;
  r.features = std::move(features);
  r.timings.extractionMs =
      r.features.timings.normalsMs + r.features.timings.detectionMs + r.features.timings.descriptionMs;
  r.timings.matchingMs = r.features.timings.matchingMs;
  if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "cancelled");

  r.T_target_source = T_target_source_prior;
  if (T_target_source_true) r.priorVsTruth = poseError(T_target_source_prior, *T_target_source_true);
  if (r.features.ok()) {
    reportProgress(progress, 0.6, "coarse alignment");
    // The solver estimates whenever 3 inliers fix a pose; the success criterion then decides.
    CoarseSettings solver = s.coarse;
    solver.minInliers = 3;
    r.coarse = alignCoarse(toPointCorrespondences(r.features, source, target), solver, cancel);
    r.timings.coarseMs = r.coarse.totalMs;
    r.failure = r.coarse.reason;
    if (r.coarse.valid) {
      r.coarseVsPrior = poseError(r.coarse.T_target_source, T_target_source_prior);
      if (T_target_source_true) r.coarseVsTruth = poseError(r.coarse.T_target_source, *T_target_source_true);
      const std::string why = s.success.rejection(r.coarse.finalInliers.size(), r.coarseVsPrior);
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
  if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "cancelled");
  const bool coarseOk = !r.matchingFailed && r.coarse.valid;
  if (coarseOk) r.T_target_source = r.coarse.T_target_source;
  if (s.runFine) {
    reportProgress(progress, 0.8, "fine alignment");
    r.fineFromPrior = !coarseOk;
    r.fine = alignFine(source, target, coarseOk ? r.coarse.T_target_source : T_target_source_prior,
                       fineSettingsFor(s.fine, target), onIcpIteration, cancel);
    r.timings.fineMs = r.fine->elapsedMs;
    if (r.fine->cancelled) return makeError(ErrorCode::Cancelled, "cancelled");
    if (r.fine->valid) {
      r.T_target_source = r.fine->T_target_source;
      r.fineVsPrior = poseError(r.fine->T_target_source, T_target_source_prior);
      if (T_target_source_true) r.fineVsTruth = poseError(r.fine->T_target_source, *T_target_source_true);
      if (s.computeCovariance) {
        const FineSettings used = fineSettingsFor(s.fine, target);
        FineCovarianceSettings cs;
        cs.maxCorrespondenceDistanceM = used.maxCorrespondenceDistanceM;
        cs.kernelScaleM = used.kernelScaleMinM;
        cs.normalRadiusM = used.normalRadiusM;
        r.fineCovariance = estimateFineCovariance(source, target, r.fine->T_target_source, cs);
      }
    }
  }
  if (s.computeConsistency) {
    reportProgress(progress, 0.95, "self-consistency error");
    r.consistencyInitial = selfConsistencyError(target, source, T_target_source_prior, s.consistency);
    if (coarseOk) r.consistencyCoarse = selfConsistencyError(target, source, r.coarse.T_target_source, s.consistency);
    if (r.fine && r.fine->valid)
      r.consistencyFine = selfConsistencyError(target, source, r.fine->T_target_source, s.consistency);
  }
  // The features' own total (shared stages counted as if computed here) + alignment time.
  r.timings.totalMs = r.features.timings.totalMs +
                      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  reportProgress(progress, 1.0, "done");
  return r;
}

}  // namespace loopscope::core
