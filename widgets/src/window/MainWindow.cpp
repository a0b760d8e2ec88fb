#include "loopscope/widgets/window/MainWindow.hpp"

#include <vtkVersion.h>

#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QThread>
#include <QTimer>
#include <QToolBar>
#include <algorithm>
#include <utility>

#include "loopscope/core/base/Version.hpp"
#include "loopscope/widgets/categorise/AlignmentTracker.hpp"
#include "loopscope/widgets/categorise/CategorisationController.hpp"
#include "loopscope/widgets/categorise/CategoryPanel.hpp"
#include "loopscope/widgets/export/ExportMenu.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/views/TrajectoryView.hpp"
#include "loopscope/widgets/window/FileDropFilter.hpp"
#include "loopscope/widgets/window/RecentFilesMenu.hpp"

namespace loopscope::widgets {
namespace {
QDockWidget* dock(QMainWindow* w, const QString& title, const char* name, QWidget* content, Qt::DockWidgetArea area) {
  auto* d = new QDockWidget(title, w);
  d->setObjectName(name);
  d->setWidget(content);
  w->addDockWidget(area, d);
  return d;
}
QString statusKey(const QString& dataset, const QString& lc) {
  return "datasets/" + QString(dataset.toUtf8().toBase64()) + "/status/" + lc;
}
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  registerPipelineMetaTypes();
  setWindowTitle("loopscope");
  inspection_ = new InspectionView(this);
  setCentralWidget(inspection_);
  loopClosures_ = new LoopClosurePanel(this);
  methods_ = new MethodPanel(this);
  results_ = new ResultsPanel(this);
  dock(this, "Loop closures", "loopClosuresDock", loopClosures_, Qt::LeftDockWidgetArea);
  dock(this, "Methods", "methodsDock", methods_, Qt::LeftDockWidgetArea);
  // Scrolled, so four plots do not force a window taller than a laptop screen.
  auto* resultsScroll = new QScrollArea(this);
  resultsScroll->setWidget(results_);
  resultsScroll->setWidgetResizable(true);
  resultsScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);  // rows wrap to the dock's width
  resultsScroll->setFrameShape(QFrame::NoFrame);
  dock(this, "Results", "resultsDock", resultsScroll, Qt::RightDockWidgetArea);
  resultsScroll->setMinimumWidth(340);
  categories_ = new CategoryPanel(loopClosures_, this);
  // A tab beside Methods, so the loop-closure list keeps its height.
  tabifyDockWidget(findChild<QDockWidget*>("methodsDock"),
                   dock(this, "Categories", "categoriesDock", categories_, Qt::LeftDockWidgetArea));
  findChild<QDockWidget*>("methodsDock")->raise();
  trajectory_ = new TrajectoryView(this);
  tabifyDockWidget(findChild<QDockWidget*>("resultsDock"),
                   dock(this, "Trajectory", "trajectoryDock", trajectory_, Qt::RightDockWidgetArea));
  findChild<QDockWidget*>("resultsDock")->raise();
  loopClosures_->setMinimumWidth(300);

  thread_ = new QThread(this);
  worker_ = new PipelineWorker;
  worker_->moveToThread(thread_);
  connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_->start();
  connectWorker();
  auto* tracker = new AlignmentTracker(
      worker_, [this] { return lastRunSettings_; }, this);
  categories_->setAlignmentProvider([tracker] { return tracker->current(); });
  auto* controller = categories_->controller();
  connect(controller, &CategorisationController::reloaded, this, [this, controller] {
    // With the drift model of the dataset's last `optimise` run, else the dataset's own
    // navigation record (read once per open, not per verdict).
    auto s = core::readCorrectionSettings(controller->datasetDir().toStdString() + "/trajectory-optimised.json");
    const auto* m = controller->manifest();
    trajectory_->setSettings(s ? *s : m ? core::poseGraphSettingsFor(*m) : core::PoseGraphSettings{});
    trajectory_->setManifest(controller->manifest());
  });
  connect(controller, &CategorisationController::verdictChanged, this,
          [this, controller] { trajectory_->setManifest(controller->manifest()); });
  buildMenus();
  buildRunToolbar();
  exports_ = new ExportMenu(this);
  menuBar()->insertMenu(menuBar()->actions().last(), categories_->menu());  // before Help
  menuBar()->insertMenu(menuBar()->actions().last(), exports_->menu());
  connect(categories_, &CategoryPanel::message, this, [this](const QString& t) { statusBar()->showMessage(t); });
  setRunning(false);
  connect(loopClosures_, &LoopClosurePanel::selected, this, &MainWindow::selectLoopClosure);
  connect(loopClosures_, &LoopClosurePanel::selected, trajectory_, &TrajectoryView::focusOn);
  connect(inspection_, &InspectionView::pointPicked, this, [this](const QString& t) { statusBar()->showMessage(t); });
  connect(methods_, &MethodPanel::changed, this, [this] {
    if (!settingsKey_.isEmpty()) methods_->saveFor(settingsKey_);
    // The worker's session decides which results the change makes stale (stagesChanged).
    if (inputsReady_ && !running_) {
      QMetaObject::invokeMethod(
          worker_, [w = worker_, s = methods_->settings()] { w->updateSettings(s); }, Qt::QueuedConnection);
    }
  });

  connect(new FileDropFilter(this), &FileDropFilter::dropped, this, &MainWindow::openPaths);
  progress_ = new QProgressBar(this);
  progress_->setObjectName("progress");
  progress_->setMaximumWidth(160);
  progress_->setVisible(false);
  statusBar()->addPermanentWidget(progress_);

  statusBar()->showMessage("Open a dataset (Ctrl+D) or two cloud files (Ctrl+O), or drop them here");
  QSettings settings;
  if (!restoreGeometry(settings.value("window/geometry").toByteArray())) resize(1400, 900);
  restoreState(settings.value("window/state").toByteArray());
}

MainWindow::~MainWindow() {
  worker_->cancel();
  thread_->quit();
  thread_->wait();
}

void MainWindow::connectWorker() {
  auto* w = worker_;
  connect(w, &PipelineWorker::busy, this, [this](Stage s) {
    if (s >= Stage::Detect && s <= Stage::Fine) clearFrom(s);  // each stage of a run, plots too
    setRunning(true, s);
    lastBusy_ = s;
    statusBar()->showMessage(stageName(s) + "...");
    progress_->setRange(0, 0);  // busy until the worker says how far it is
    progress_->setVisible(true);
    emit stageStarted(s);
  });
  connect(w, &PipelineWorker::progress, this, [this](const QString& message, double fraction) {
    statusBar()->showMessage(stageName(lastBusy_) + ": " + message + "...");
    if (fraction >= 0.0)
      progress_->setRange(0, 100), progress_->setValue(static_cast<int>(100 * fraction));
    else
      progress_->setRange(0, 0);
  });
  connect(w, &PipelineWorker::stagesChanged, this, &MainWindow::onStagesChanged);
  connect(w, &PipelineWorker::datasetOpened, this, &MainWindow::onDatasetOpened);
  connect(w, &PipelineWorker::inputsLoaded, this, [this](const PipelineInputs& in) {
    applyPendingOpen();
    inputsReady_ = true;
    loadedResolutionM_ = in.resolutionM;
    loadedPoints_ = std::max(in.source.size(), in.target.size());
    staleFrom_.reset();
    results_->setStaleFrom(std::nullopt);
    results_->clear();
    results_->setSourcePoints(in.source.size());
    inspection_->setInputs(in);
    methods_->setResolution(in.resolutionM);
    lastError_.clear();
    statusBar()->showMessage(QString("Loaded %1: %2 / %3 points, resolution %4 m")
                                 .arg(in.label)
                                 .arg(in.source.size())
                                 .arg(in.target.size())
                                 .arg(in.resolutionM, 0, 'g', 3));
  });
  connect(w, &PipelineWorker::keypointsReady, this, [this](const KeypointPair& k) {
    results_->setKeypoints(k);
    inspection_->setKeypoints(k);
  });
  connect(w, &PipelineWorker::descriptorsReady, results_, &ResultsPanel::setDescriptors);
  connect(w, &PipelineWorker::matchesReady, this, [this](const std::vector<core::Correspondence>& m, double ms) {
    results_->setMatches(static_cast<int>(m.size()), ms);
    inspection_->setMatches(m);
  });
  connect(w, &PipelineWorker::coarseReady, this,
          [this](const core::CoarseResult& c, double recall, const std::optional<core::PoseError>& p,
                 const std::optional<core::PoseError>& t) {
            results_->setCoarse(c, recall, p, t);
            inspection_->setCoarse(c);
            if (!currentLc_.isEmpty()) {
              const auto st = c.matchingFailed ? LoopClosurePanel::Status::Failure : LoopClosurePanel::Status::Success;
              loopClosures_->setStatus(currentLc_, st);
              // Remembered per dataset, so the list shows last results in the next session too.
              QSettings().setValue(statusKey(settingsKey_, currentLc_), static_cast<int>(st));
            }
          });
  // ICP iterations can arrive faster than the views render (llvmpipe): the plot takes every one,
  // the 3D view the latest at most every 40 ms, so queued redraws never delay the user's Esc.
  icpRedraw_ = new QTimer(this);
  icpRedraw_->setSingleShot(true);
  icpRedraw_->setInterval(40);
  connect(icpRedraw_, &QTimer::timeout, this, [this] { inspection_->setEstimate(icpPose_); });
  connect(w, &PipelineWorker::icpIteration, this, [this](int i, double rms, int inliers, const Eigen::Isometry3d& T) {
    results_->addIcpIteration(i, rms, inliers);
    icpPose_ = T;
    if (!icpRedraw_->isActive()) icpRedraw_->start();
  });
  connect(w, &PipelineWorker::fineReady, this,
          [this](const core::FineResult& f, const std::optional<core::PoseError>& p,
                 const std::optional<core::PoseError>& t) {
            icpRedraw_->stop();
            results_->setFine(f, p, t);
            if (f.valid) inspection_->setEstimate(f.T_target_source);
          });
  connect(w, &PipelineWorker::consistencyReady, this,
          [this](PoseKind pose, const core::SelfConsistencyResult& r, double cell) {
            results_->setConsistency(pose, r);
            inspection_->setConsistency(pose, r, cell);
          });
  connect(w, &PipelineWorker::stageFailed, this,
          [this](Stage s, const QString& why) { fail(stageName(s) + ": " + why); });
  connect(w, &PipelineWorker::idle, this, [this](Stage next, bool cancelled) {
    next_ = next;
    openingDataset_.clear();
    setRunning(false);
    progress_->setVisible(false);
    if (cancelled) {
      // A cancelled stage shows nothing of what it had started (ICP's interim poses included).
      icpRedraw_->stop();
      if (lastBusy_ >= Stage::Detect && lastBusy_ <= Stage::Fine) clearFrom(lastBusy_);
      statusBar()->showMessage("Cancelled; next stage: " + stageName(next));
    } else if (lastError_.isEmpty() && lastBusy_ != Stage::Load)
      statusBar()->showMessage("Ready; next stage: " + stageName(next));
    else if (lastError_.isEmpty() && statusBar()->currentMessage().startsWith("Cancelling"))
      statusBar()->showMessage("Ready");
    else if (!lastError_.isEmpty()) {
      // A stage that failed earlier in the run (e.g. matching, with Fine run from the prior)
      // stays the message, not the last stage's "Fine...".
      statusBar()->showMessage(lastBusy_ == Stage::Load ? lastError_ : lastError_ + "; next stage: " + stageName(next));
    }
    // A loop closure picked while its dataset was opening loads now (and the window stays busy).
    const QString lc = std::exchange(pendingLc_, QString());
    if (!lc.isEmpty() && !cancelled && dataset_ && selectLoopClosure(lc) && running_) return;
    if (lastBusy_ == Stage::Load && (cancelled || !lastError_.isEmpty())) restoreAfterFailedLoad();
    // A failed load is one message for one user action (a run's failures stay in the status bar).
    if (lastBusy_ == Stage::Load && !cancelled && !lastError_.isEmpty() && dialogsAllowed()) {
      QMessageBox::warning(this, "loopscope", lastError_);
    }
    emit workerIdle();
  });
}

void MainWindow::buildMenus() {
  auto* file = menuBar()->addMenu("&File");
  idleOnly_ << file->addAction("Open &dataset...", this, &MainWindow::openDatasetDialog, QKeySequence("Ctrl+D"));
  idleOnly_ << file->addAction("&Open clouds...", this, &MainWindow::openCloudsDialog, QKeySequence::Open);
  idleOnly_ << file->addAction("&New dataset from files...", this, &MainWindow::newDatasetDialog);
  auto* saveAs = file->addAction("Save pair as &dataset...", this, &MainWindow::saveAsDatasetDialog);
  saveAs->setObjectName("actionSaveAsDataset");
  idleOnly_ << saveAs;
  recentMenu_ = new RecentFilesMenu(this);
  connect(recentMenu_, &RecentFilesMenu::openRequested, this, &MainWindow::openPaths);
  file->addMenu(recentMenu_);
  file->addSeparator();
  file->addAction("&Quit", this, &QWidget::close, QKeySequence::Quit);
  auto* view = menuBar()->addMenu("&View");
  view->addAction(
      "Camera &top", this, [this] { inspection_->setCamera(InspectionView::CameraPreset::Top); },
      QKeySequence("Ctrl+1"));
  view->addAction(
      "Camera &along track", this, [this] { inspection_->setCamera(InspectionView::CameraPreset::AlongTrack); },
      QKeySequence("Ctrl+2"));
  view->addAction(
      "Camera &iso", this, [this] { inspection_->setCamera(InspectionView::CameraPreset::Iso); },
      QKeySequence("Ctrl+3"));
  view->addAction("&Reset camera", inspection_, &InspectionView::resetCamera, QKeySequence("Ctrl+0"));
  view->addSeparator();
  view->addAction(
      "Side by side", this, [this] { inspection_->setLayout(Layout::SideBySide); }, QKeySequence("Alt+1"));
  view->addAction(
      "Overlaid", this, [this] { inspection_->setLayout(Layout::Overlaid); }, QKeySequence("Alt+2"));
  view->addAction(
      "Vertically separated", this, [this] { inspection_->setLayout(Layout::VerticallySeparated); },
      QKeySequence("Alt+3"));
  view->addAction(
      "Split, linked cameras", this, [this] { inspection_->setLayoutIndex(3); }, QKeySequence("Alt+4"));
  view->addSeparator();
  auto* cmap = view->addAction("&Consistency map", this, [this](bool on) { inspection_->setShowConsistency(on); });
  cmap->setCheckable(true);
  cmap->setShortcut(QKeySequence("Ctrl+K"));
  auto* help = menuBar()->addMenu("&Help");
  help->addAction("&About loopscope", this, &MainWindow::showAbout)->setObjectName("actionAbout");
}

bool MainWindow::openDataset(const QString& path) {
  if (running_) return false;
  // The open dataset, its list and the clouds on screen stay until the manifest is read
  // (onDatasetOpened): a failed open changes nothing.
  pendingLc_.clear();
  lastError_.clear();
  openingDataset_ = path;
  worker_->resetControls();
  setRunning(true, Stage::Load);
  QMetaObject::invokeMethod(
      worker_, [w = worker_, path] { w->openDataset(path); }, Qt::QueuedConnection);
  return true;
}

void MainWindow::onDatasetOpened(const QString& dir, const core::Manifest& manifest) {
  const QString path = openingDataset_;
  loopClosures_->clear();
  currentLc_.clear();
  inputsReady_ = false;
  openFiles_.clear();
  dataset_ = core::Dataset::create(dir.toStdString(), manifest.name);
  // Held shared (other windows may open it too); a build replacing the dataset holds it exclusively.
  auto lock = core::FileLock::acquire(core::datasetLockPath(dir.toStdString()), "dataset " + dir.toStdString(),
                                      core::FileLock::Mode::Shared);
  datasetLock_ = lock ? std::move(*lock) : core::FileLock();
  const bool beingReplaced = !lock && lock.status().code() == core::ErrorCode::InvalidInput;
  dataset_->manifest() = manifest;
  loopClosures_->setManifest(manifest);
  settingsKey_ = dir;
  for (const auto& lc : manifest.loopClosures) {
    const QVariant v = QSettings().value(statusKey(settingsKey_, QString::fromStdString(lc.id)));
    if (v.isValid())
      loopClosures_->setStatus(QString::fromStdString(lc.id), static_cast<LoopClosurePanel::Status>(v.toInt()));
  }
  methods_->restoreFor(settingsKey_);
  categories_->openDataset(settingsKey_);
  recentMenu_->add({path});
  statusBar()->showMessage(
      QString("Dataset %1: %2 loop closures; pick one").arg(path).arg(manifest.loopClosures.size()));
  if (beingReplaced) {
    const QString w = QString(
                          "%1 is being rebuilt by `loopscope-batch build --force`: it will be replaced when the "
                          "build finishes, and edits made here meanwhile may be lost. Reopen it then.")
                          .arg(path);
    emit warned(w);
    statusBar()->showMessage("Warning: " + w);
  }
}

void MainWindow::fail(const QString& message) {
  lastError_ = message;
  statusBar()->showMessage(message);
  emit failed(message);
  // Failures during a run go to the status bar only: a modal box per stage would be a storm.
  if (!running_ && dialogsAllowed()) QMessageBox::warning(this, "loopscope", message);
}

bool MainWindow::dialogsAllowed() const {
  return !scripted_ && !qEnvironmentVariableIsSet("LOOPSCOPE_NO_DIALOGS");
}

CloudView* MainWindow::view() const {
  return inspection_->cloudView();
}

void MainWindow::showAbout() {
  QString text = QString("<b>loopscope %1</b><br>Loop-closure inspection for subsea point-cloud submaps.<br><br>")
                     .arg(QString::fromStdString(core::version()));
  for (const auto& [name, ver] : core::libraryVersions()) {
    text += QString("%1 %2<br>").arg(QString::fromStdString(name), QString::fromStdString(ver));
  }
  text += QString("VTK %1<br>Qt %2").arg(vtkVersion::GetVTKVersion(), qVersion());
  QMessageBox::about(this, "About loopscope", text);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  event->accept();
}

}  // namespace loopscope::widgets
