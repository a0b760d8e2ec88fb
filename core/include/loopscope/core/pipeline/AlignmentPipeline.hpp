#pragma once
// One loop closure through the whole study pipeline: features (keypoints, descriptors, mutual
// matching) -> coarse alignment (TEASER-style or RANSAC) -> fine alignment (ICP / GICP) ->
// metrics (se(3) error vs the navigation prior and vs truth, recall, self-consistency error).
// The batch commands, the study and the GUI all run this.
#include <optional>
#include <string>

#include "loopscope/core/alignment/CoarseAligner.hpp"
#include "loopscope/core/alignment/FineAligner.hpp"
#include "loopscope/core/alignment/FineCovariance.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/metrics/SelfConsistency.hpp"
#include "loopscope/core/pipeline/SuccessCriterion.hpp"

namespace loopscope::core {

struct PipelineSettings {
  std::string detector = "ISS";
  std::string descriptor = "USC";
  FeatureSettings features = FeatureSettings::pclDefaults();
  CoarseSettings coarse;  ///< the solver; its minInliers is replaced by success.minInliers
  SuccessCriterion success;
  bool runFine = true;
  FineSettings fine;
  bool computeConsistency = true;
  SelfConsistencySettings consistency;
  /// The fine alignment's 6x6 covariance (FineCovariance.hpp); off in the study, which does
  /// not use it, on for `align`, verdicts and the GUI.
  bool computeCovariance = false;
};

struct PipelineTimings {
  double extractionMs = 0.0;  ///< normals + detection + description (see StageTimings::detectionShared)
  double matchingMs = 0.0;
  double coarseMs = 0.0;
  double fineMs = 0.0;
  double totalMs = 0.0;
};

struct PipelineResult {
  FeatureMatchResult features;
  CoarseResult coarse;
  std::optional<FineResult> fine;
  std::optional<FineCovariance> fineCovariance;  ///< when settings.computeCovariance and fine is valid
  bool fineFromPrior = false;                    ///< coarse failed, so ICP started from the navigation prior
  /// "feature matching failed": no features / matches, no coarse estimate, or one the success
  /// criterion (PipelineSettings::success) does not accept.
  bool matchingFailed = true;
  std::string failure;  ///< why, when matchingFailed
  double recall = 0.0;  ///< #final coarse inliers / #correspondences (the study's)
  /// dxi = log(T_est^-1 T_ref)^vee, split: coarse / fine result vs the prior and vs truth. The
  /// coarse ones are set whenever the solver produced an estimate (coarse.valid), accepted or not.
  PoseError coarseVsPrior, fineVsPrior;
  std::optional<PoseError> coarseVsTruth, fineVsTruth, priorVsTruth;
  SelfConsistencyResult consistencyInitial, consistencyCoarse, consistencyFine;
  PipelineTimings timings;
  /// The final estimate: fine if it ran and is valid, else coarse if valid, else the prior.
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
};

/// Runs the pipeline on one loop closure. Only bad input (empty clouds, unknown method names,
/// colour missing for a colour method, cancellation) is an error; a failed match is a result.
/// Clouds whose mean lies 512 m or more from their frame's origin (survey coordinates) are
/// solved about a local origin (the mean rounded to a multiple of 1024 m) and the poses mapped
/// back, so a pose means the same whatever the frame's offset; the se(3) errors of such a run
/// are those of the local frames (the rotation part is the same in any frame).
Result<PipelineResult> runAlignmentPipeline(const Cloud& source, const Cloud& target,
                                            const Eigen::Isometry3d& T_target_source_prior,
                                            const std::optional<Eigen::Isometry3d>& T_target_source_true,
                                            const PipelineSettings& settings, const ProgressFn& progress = {},
                                            const CancelToken& cancel = {}, const FineIterationFn& onIcpIteration = {});

/// The pipeline after feature matching: coarse, fine, metrics on `features` (from
/// matchFeatures or a FeatureCache on the same clouds). timings.totalMs = features' total +
/// alignment time.
Result<PipelineResult> alignMatchedFeatures(const Cloud& source, const Cloud& target, FeatureMatchResult features,
                                            const Eigen::Isometry3d& T_target_source_prior,
                                            const std::optional<Eigen::Isometry3d>& T_target_source_true,
                                            const PipelineSettings& settings, const ProgressFn& progress = {},
                                            const CancelToken& cancel = {}, const FineIterationFn& onIcpIteration = {});

/// Sets the resolution-dependent alignment settings for submaps of resolution `resolutionM`
/// (metres): the coarse noise bound to kNoiseBoundResolutions x resolution (why: see
/// AlignmentParameters.hpp), ICP's correspondence distance to at least 10 voxels, consistency
/// cells to at least 10 voxels (and 0.25 m). The GUI, `align` and the study all start from this;
/// what the user set (AlignmentOverrides) is applied after it.
void applyResolutionDefaults(PipelineSettings& settings, double resolutionM);

/// The fine settings for `target`: ICP's correspondence distance at most a tenth of the
/// target's bounding-box diagonal (a wider one is no local refinement; submaps over 5 m across
/// keep theirs). The pipeline and the GUI's Fine stage both use this.
FineSettings fineSettingsFor(const FineSettings& fine, const Cloud& target);
/// The feature correspondences as point pairs for the coarse aligner.
Correspondences toPointCorrespondences(const FeatureMatchResult& features, const Cloud& source, const Cloud& target);

}  // namespace loopscope::core
