#pragma once
// One loop closure through the pipeline, one stage at a time: the API behind the GUI's Step,
// the batch `align`, runAlignmentPipeline and the study.
//
//   Detect   (normals + keypoints) -> Describe -> Match -> Coarse -> Fine (+ covariance)
//
// The session owns its inputs and every stage's result. Changing a setting marks the stages
// that depend on it stale (firstAffectedStage: detector settings -> Detect, descriptor ->
// Describe, matching -> Match, solver / success criterion / consistency -> Coarse, fine /
// covariance -> Fine), and everything after a stale stage is stale too; run() recomputes from
// the first stage that is not done. A stage that is cancelled or fails with an error leaves
// its result and the later ones empty (NotRun), never a partial result.
//
// A failed match is a result, not an error, as in runAlignmentPipeline: after "0 keypoints"
// Describe, Match and Coarse are done with nothing to do, Coarse records why, and Fine still
// runs from the navigation prior.
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "loopscope/core/features/FeatureCache.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"

namespace loopscope::core {

enum class SessionStage { Detect = 0, Describe, Match, Coarse, Fine };
constexpr int kSessionStageCount = 5;
const char* toString(SessionStage stage);

enum class StageState {
  NotRun,  ///< never run for these inputs, or cancelled / failed with an error
  Done,    ///< its result is current
  Stale,   ///< it has a result, computed with settings that changed since
};

/// The first stage whose result depends on a setting that differs between `before` and
/// `after` (names compared canonically); nullopt when every result stays valid.
std::optional<SessionStage> firstAffectedStage(const PipelineSettings& before, const PipelineSettings& after);

/// Callbacks for a running stage. `progress` is the stage's own 0..1; `onIcpIteration` gets
/// poses in the inputs' frame.
struct StageCallbacks {
  ProgressFn progress;
  CancelToken cancel;
  FineIterationFn onIcpIteration;
};

class PipelineSession {
 public:
  PipelineSession();
  ~PipelineSession();
  PipelineSession(const PipelineSession&) = delete;
  PipelineSession& operator=(const PipelineSession&) = delete;

  /// New inputs: every stage becomes NotRun. Errors (nothing changes): a cloud with no finite
  /// point, a non-finite prior.
  Status setInputs(Cloud source, Cloud target, const Eigen::Isometry3d& T_target_source_prior,
                   const std::optional<Eigen::Isometry3d>& T_target_source_true = std::nullopt);
  bool hasInputs() const { return inputs_ != nullptr; }
  const Cloud& source() const;
  const Cloud& target() const;

  /// New settings: the stages they affect (and all later ones) become Stale.
  void setSettings(const PipelineSettings& settings);
  const PipelineSettings& settings() const { return settings_; }

  StageState state(SessionStage stage) const { return state_[static_cast<int>(stage)]; }
  /// The stage Step runs: the first that is not Done, within the settings' last stage
  /// (Coarse when settings.runFine is off); nullopt when all are done.
  std::optional<SessionStage> nextStage() const;
  SessionStage lastStage() const { return settings_.runFine ? SessionStage::Fine : SessionStage::Coarse; }

  /// Runs `stage`; every earlier stage must be Done (else an error naming the one to run).
  /// Errors: bad input, unknown names, missing colour, cancellation (the stage is then NotRun).
  Status run(SessionStage stage, const StageCallbacks& callbacks = {});
  /// Runs every stage from nextStage() through `last` (default: lastStage()).
  Status runThrough(std::optional<SessionStage> last = std::nullopt, const StageCallbacks& callbacks = {});

  /// Feature matching done elsewhere (a FeatureCache shared across pairs, as the study does) on
  /// these inputs and settings: Detect, Describe and Match become Done with `features`.
  void setMatchedFeatures(FeatureMatchResult features);

  /// The results so far, in the inputs' frames (stages not Done have empty fields). Stale
  /// stages keep their last result here until they are rerun.
  const PipelineResult& result() const { return result_; }
  /// Why the last run of `stage` gave no usable result ("ISS found 0 keypoints ..."), empty
  /// when it did; also set for stages skipped after a failed match.
  const std::string& stageMessage(SessionStage stage) const { return message_[static_cast<int>(stage)]; }
  /// Wall time of the stage's last run, milliseconds.
  double stageMs(SessionStage stage) const { return ms_[static_cast<int>(stage)]; }
  /// Descriptor counts after Describe.
  const std::array<Descriptors, 2>& descriptors() const { return descriptors_; }

 private:
  struct Inputs;
  Status runDetect(const StageCallbacks& cb);
  Status runDescribe(const StageCallbacks& cb);
  Status runMatch();
  Status runCoarse(const StageCallbacks& cb);
  Status runFine(const StageCallbacks& cb);
  void clearFrom(SessionStage stage);  ///< results of `stage` and later go; states NotRun
  void markStaleFrom(SessionStage stage);
  void finishTimings();

  std::unique_ptr<Inputs> inputs_;
  Eigen::Isometry3d localCoarse_ = Eigen::Isometry3d::Identity();  ///< the coarse estimate in the solving frames
  PipelineSettings settings_;
  std::unique_ptr<FeatureCache> cache_;
  std::array<Descriptors, 2> descriptors_;
  PipelineResult result_;
  std::array<StageState, kSessionStageCount> state_{};
  std::array<std::string, kSessionStageCount> message_;
  std::array<double, kSessionStageCount> ms_{};
};

}  // namespace loopscope::core
