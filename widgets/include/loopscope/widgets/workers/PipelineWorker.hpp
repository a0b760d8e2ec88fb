#pragma once
// Runs the alignment pipeline stage by stage on its own thread (move it to a QThread).
// The stages, their order, what a settings change makes stale and every result come from
// core::PipelineSession; the worker only moves values and signals.
//
// Inputs arrive by value through queued slot calls, results leave by queued signals, and
// cancellation is a CancelToken the GUI thread sets (cancel() is the one method safe to call
// from another thread). The worker never touches widgets or VTK objects.
#include <QMetaType>
#include <QObject>
#include <QString>
#include <QVector>
#include <atomic>
#include <optional>

#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"
#include "loopscope/core/pipeline/PipelineSession.hpp"
#include "loopscope/widgets/workers/ReportData.hpp"

namespace loopscope::widgets {

enum class Stage { Load = 0, Detect, Describe, Match, Coarse, Fine, Done };
QString stageName(Stage stage);
/// Which estimate a self-consistency map belongs to: the prior, after Coarse, after Fine.
enum class PoseKind { Initial = 0, Coarse, Fine };

/// Two clouds to align, with the prior (and truth when known).
struct PipelineInputs {
  core::Cloud source, target;
  Eigen::Isometry3d T_target_source_prior = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> T_target_source_true;
  double resolutionM = 0.0;  ///< source resolution (mean nearest-neighbour distance)
  QString label;             ///< "lc3 (Shipwreck B)" or "a.pcd -> b.pcd"
  /// Original point = stored point + offset (a dataset's point_offset_m: survey coordinates).
  Eigen::Vector3d sourceOffset = Eigen::Vector3d::Zero(), targetOffset = Eigen::Vector3d::Zero();
};

/// Keypoints of both sides after Detect (submap indices).
struct KeypointPair {
  core::Keypoints source, target;
  double ms = 0.0;
};

class PipelineWorker : public QObject {
  Q_OBJECT
 public:
  explicit PipelineWorker(QObject* parent = nullptr);
  /// Thread-safe: stops the running stage at its next check.
  void cancel() { cancel_.cancel(); }
  /// Thread-safe: Run all stops after the current stage.
  void pause() { paused_ = true; }
  /// Thread-safe: clears cancel and pause before a new run (called by the GUI when it queues one).
  void resetControls() {
    cancel_.reset();
    paused_ = false;
  }

 public slots:
  /// Loads a dataset's loop closure (or, with an empty lcId, two cloud files `a`, `b`).
  void loadLoopClosure(const QString& datasetDir, const QString& lcId);
  void loadFiles(const QString& source, const QString& target);
  /// Reads a dataset's manifest (a folder or its manifest.json) off the GUI thread.
  void openDataset(const QString& path);
  /// Runs one stage on the cached results of the previous ones.
  void runStage(loopscope::widgets::Stage stage, const loopscope::core::PipelineSettings& settings);
  /// Step: the first stage that is not current under `settings` (the session decides, so a
  /// settings change the GUI has not heard back about yet cannot make it run the wrong one).
  void runNext(const loopscope::core::PipelineSettings& settings);
  /// Runs from `first` to the end (Fine, or Coarse when fine is off), stopping on pause,
  /// failure or cancel.
  void runFrom(loopscope::widgets::Stage first, const loopscope::core::PipelineSettings& settings);
  /// New settings from the panel: the stages they affect become stale (stagesChanged).
  void updateSettings(const loopscope::core::PipelineSettings& settings);
  /// The loaded loop closure's report: runs the stages not yet current (signalling each, as a
  /// run does), then sends the session's inputs and results (reportReady) or why not.
  void collectReport(const loopscope::core::PipelineSettings& settings);

 signals:
  void busy(loopscope::widgets::Stage stage);
  void inputsLoaded(const loopscope::widgets::PipelineInputs& inputs);
  void keypointsReady(const loopscope::widgets::KeypointPair& keypoints);
  void descriptorsReady(int validSource, int validTarget, double ms);
  void matchesReady(const std::vector<loopscope::core::Correspondence>& matches, double ms);
  void coarseReady(const loopscope::core::CoarseResult& coarse, double recall,
                   const std::optional<loopscope::core::PoseError>& vsPrior,
                   const std::optional<loopscope::core::PoseError>& vsTruth);
  void icpIteration(int iteration, double rmsM, int inliers, const Eigen::Isometry3d& T_target_source);
  void fineReady(const loopscope::core::FineResult& fine, const std::optional<loopscope::core::PoseError>& vsPrior,
                 const std::optional<loopscope::core::PoseError>& vsTruth);
  /// The fine alignment's covariance (FineCovariance.hpp), after a valid Fine.
  void covarianceReady(const loopscope::core::FineCovariance& covariance);
  /// Self-consistency error (per plan-view cell, cells of `cellSizeM`) at one estimate: the
  /// prior once the clouds are loaded, the coarse estimate after Coarse, the final one after
  /// Fine (the last two when the settings ask for it; an invalid result carries its reason).
  void consistencyReady(loopscope::widgets::PoseKind pose, const loopscope::core::SelfConsistencyResult& result,
                        double cellSizeM);
  /// The loaded dataset's manifest (after openDataset), `dir` its folder.
  void datasetOpened(const QString& dir, const loopscope::core::Manifest& manifest);
  /// What a long step is doing, for the status bar (fraction 0..1, or < 0 when unknown).
  void progress(const QString& message, double fraction);
  /// A stage could not give a result: `reason` is for the user.
  void stageFailed(loopscope::widgets::Stage stage, const QString& reason);
  void reportReady(const loopscope::widgets::ReportData& data);
  void reportFailed(const QString& message);
  /// Each stage's core::StageState (Detect..Fine) after a load, a run or a settings change, and
  /// the stage Step runs next.
  void stagesChanged(const QVector<int>& states, loopscope::widgets::Stage next);
  /// The run ended; `next` is the stage Step / Resume would run.
  void idle(loopscope::widgets::Stage next, bool cancelled);

 private:
  bool run(Stage stage);  ///< false: stop the sequence
  void emitResult(Stage stage);
  void emitStates();
  Stage nextStage() const;
  bool finishLoad(core::Cloud source, core::Cloud target, const Eigen::Isometry3d& prior,
                  const Eigen::Vector3d& sourceOffset, const Eigen::Vector3d& targetOffset,
                  const std::optional<Eigen::Isometry3d>& truth, const QString& label);

  core::CancelToken cancel_;
  std::atomic<bool> paused_{false};
  // Owned by the worker thread.
  core::PipelineSession session_;
  /// The loaded loop closure and its dataset (none for two files), for reports.
  std::optional<core::LoopClosure> loopClosure_;
  QString datasetDir_;
  std::string datasetName_;
};

/// The core stage of a GUI stage (Detect..Fine) and back.
core::SessionStage sessionStage(Stage stage);
Stage widgetStage(core::SessionStage stage);

/// Registers the signal argument types for queued connections (once, before connecting).
void registerPipelineMetaTypes();

}  // namespace loopscope::widgets

Q_DECLARE_METATYPE(loopscope::widgets::Stage)
Q_DECLARE_METATYPE(loopscope::widgets::PoseKind)
Q_DECLARE_METATYPE(loopscope::core::Manifest)
Q_DECLARE_METATYPE(loopscope::widgets::PipelineInputs)
Q_DECLARE_METATYPE(loopscope::widgets::KeypointPair)
Q_DECLARE_METATYPE(loopscope::core::PipelineSettings)
Q_DECLARE_METATYPE(std::vector<loopscope::core::Correspondence>)
Q_DECLARE_METATYPE(loopscope::core::CoarseResult)
Q_DECLARE_METATYPE(loopscope::core::FineResult)
Q_DECLARE_METATYPE(loopscope::core::FineCovariance)
Q_DECLARE_METATYPE(loopscope::core::SelfConsistencyResult)
Q_DECLARE_METATYPE(std::optional<loopscope::core::PoseError>)
Q_DECLARE_METATYPE(Eigen::Isometry3d)
