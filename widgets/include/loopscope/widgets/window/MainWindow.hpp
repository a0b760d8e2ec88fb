#pragma once
// The loopscope main window: loop-closure list, method panel, 3D inspection view, results and
// plots, and the pipeline worker on its own thread.
#include <QMainWindow>
#include <QStringList>
#include <optional>

#include "loopscope/core/base/FileLock.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/widgets/workers/PipelineWorker.hpp"

class QAction;
class QMenu;
class QProgressBar;
class QThread;

namespace loopscope::widgets {

class CategoryPanel;
class CloudView;
class ExportMenu;
class InspectionView;
class LoopClosurePanel;
class MethodPanel;
class RecentFilesMenu;
class ResultsPanel;
class TrajectoryView;

/// File-dialog filter for the cloud files loopscope reads.
inline const char* const kCloudFileFilter = "Point clouds (*.pcd *.ply *.xyz *.txt *.csv *.asc *.pts)";

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens a dataset folder (or its manifest.json) and lists its loop closures. The manifest is
  /// read on the worker: the list fills (or the error shows) when it is done.
  bool openDataset(const QString& path);
  /// True while a dataset's manifest is being read.
  bool isOpeningDataset() const { return !openingDataset_.isEmpty(); }
  /// Opens one or two cloud files (source, target); one file is shown as both. Loading runs on
  /// the worker: errors arrive later in the status bar and lastError().
  bool openClouds(const QStringList& paths);
  /// Opens a dataset or cloud files as given on the command line.
  bool openPaths(const QStringList& paths);
  /// Makes a dataset in `dir` from cloud files (each the next one's source: see
  /// core::createDatasetFromFiles) and opens it. False, with the error shown, when it cannot.
  bool newDatasetFromFiles(const QString& dir, const QStringList& files);
  /// The pair opened with openClouds, kept as a dataset in `dir` (so categories, notes and
  /// reports have a home), then opened.
  bool saveAsDataset(const QString& dir);
  /// The cloud files open without a dataset (empty when a dataset is open).
  const QStringList& openFiles() const { return openFiles_; }
  /// Loads a loop closure on the worker; while the dataset is still opening, it is selected
  /// once the manifest is read.
  bool selectLoopClosure(const QString& lcId);

  void runStage(Stage stage);
  /// Brings every stage of the loop closure on screen up to date and sends the session's
  /// results for its report (PipelineWorker::reportReady); false when no loop closure is loaded
  /// or a run is under way.
  bool runForReport();
  void runAll();
  void step();
  void resume();
  void pause();
  void cancel();
  bool isRunning() const { return running_; }

  CloudView* view() const;
  InspectionView* inspection() const { return inspection_; }
  MethodPanel* methods() const { return methods_; }
  ResultsPanel* results() const { return results_; }
  LoopClosurePanel* loopClosures() const { return loopClosures_; }
  CategoryPanel* categories() const { return categories_; }
  TrajectoryView* trajectory() const { return trajectory_; }
  ExportMenu* exports() const { return exports_; }
  /// The worker (lives on its own thread; only cancel() / pause() may be called from here).
  PipelineWorker* worker() const { return worker_; }
  QString lastError() const { return lastError_; }
  /// The last thing the worker did was a load (a dataset, a loop closure, files) and it failed.
  bool lastLoadFailed() const { return !running_ && lastBusy_ == Stage::Load && !lastError_.isEmpty(); }
  /// The settings the last run used.
  const core::PipelineSettings& lastRunSettings() const { return lastRunSettings_; }
  /// Scripted (command-line) use: never a modal dialog; errors and warnings go out through
  /// failed() / warned() for the caller to print, and a long run is not asked about.
  void setScripted(bool scripted) { scripted_ = scripted; }
  bool dialogsAllowed() const;

 signals:
  /// The worker is idle again (after a load or a run).
  void workerIdle();
  /// The worker began a stage.
  void stageStarted(loopscope::widgets::Stage stage);
  /// Every error shown to the user (status bar, or a dialog when not scripted).
  void failed(const QString& message);
  /// A warning before a run (a radius that finds nothing, or one that takes minutes).
  void warned(const QString& message);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void onStagesChanged(const QVector<int>& states, Stage next);
  void clearFrom(Stage stage);
  void buildMenus();
  void buildRunToolbar();
  void connectWorker();
  void onDatasetOpened(const QString& dir, const core::Manifest& manifest);
  void showAbout();
  void openDatasetDialog();
  void openCloudsDialog();
  void newDatasetDialog();
  void saveAsDatasetDialog();
  void setRunning(bool running, Stage stage = Stage::Done);
  void fail(const QString& message);
  bool startRun(const std::function<void(PipelineWorker*, core::PipelineSettings)>& job);
  /// The cost warnings for a run from `from` (core::featureCostWarnings); false when the user
  /// chose not to run.
  bool confirmCost(Stage from);
  void applyPendingOpen();
  void restoreAfterFailedLoad();

  InspectionView* inspection_ = nullptr;
  MethodPanel* methods_ = nullptr;
  ResultsPanel* results_ = nullptr;
  LoopClosurePanel* loopClosures_ = nullptr;
  CategoryPanel* categories_ = nullptr;
  TrajectoryView* trajectory_ = nullptr;
  ExportMenu* exports_ = nullptr;
  QThread* thread_ = nullptr;
  PipelineWorker* worker_ = nullptr;
  RecentFilesMenu* recentMenu_ = nullptr;
  QList<QAction*> idleOnly_;  ///< enabled only while the worker is idle
  QList<QAction*> busyOnly_;  ///< enabled only while it runs
  std::optional<core::Dataset> dataset_;
  core::FileLock datasetLock_;  ///< shared while dataset_ is open: `build --force` will not replace it meanwhile
  QString currentLc_;
  QString settingsKey_;    ///< dataset path or the two file names, for per-dataset settings
  QStringList openFiles_;  ///< openClouds' files, for Save as dataset
  Stage next_ = Stage::Detect;
  std::optional<Stage> staleFrom_;     ///< first stale stage, as the worker's session last said
  QList<QAction*> stageActions_;       ///< Run > Detect .. Fine
  class QTimer* icpRedraw_ = nullptr;  ///< coalesces ICP iterations' 3D redraws
  Eigen::Isometry3d icpPose_ = Eigen::Isometry3d::Identity();
  Stage lastBusy_ = Stage::Done;
  bool running_ = false;
  bool inputsReady_ = false;
  core::PipelineSettings lastRunSettings_;
  QString lastError_;
  QString openingDataset_;  ///< the path being opened on the worker
  QString pendingLc_;       ///< selected while the dataset was opening
  QProgressBar* progress_ = nullptr;
  bool scripted_ = false;
  double loadedResolutionM_ = 0.0;
  std::size_t loadedPoints_ = 0;
  /// A load under way changes nothing until it succeeds; on failure the window goes back to this.
  struct PendingOpen {
    QStringList files;  ///< openClouds' paths (empty for a loop closure)
    QString previousLc;
    bool previousInputsReady = false;
  };
  std::optional<PendingOpen> pendingOpen_;
};

}  // namespace loopscope::widgets
