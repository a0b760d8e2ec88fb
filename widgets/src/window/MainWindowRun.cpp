// MainWindow's run control: the Run menu and toolbar, and starting, stepping, pausing and
// cancelling the pipeline worker.
#include <QAction>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QToolBar>

#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"
#include "loopscope/widgets/workers/PipelineWorker.hpp"

namespace loopscope::widgets {

void MainWindow::buildRunToolbar() {
  auto* bar = addToolBar("Pipeline");
  bar->setObjectName("pipelineToolbar");
  auto* run = menuBar()->insertMenu(menuBar()->actions().value(2), new QMenu("&Run", this))->menu();
  auto add = [&](const QString& text, const QKeySequence& key, auto fn, bool whileBusy) {
    QAction* a = run->addAction(text, this, fn, key);
    a->setObjectName("action" + QString(text).remove(' ').remove('.'));
    bar->addAction(a);
    (whileBusy ? busyOnly_ : idleOnly_) << a;
    return a;
  };
  for (Stage s : {Stage::Detect, Stage::Describe, Stage::Match, Stage::Coarse, Stage::Fine}) {
    QAction* a = add(
        stageName(s), QKeySequence(QString("Ctrl+%1").arg(static_cast<int>(s) + 4)), [this, s] { runStage(s); }, false);
    a->setData(static_cast<int>(s));
    stageActions_ << a;
  }
  bar->addSeparator();
  run->addSeparator();
  add("Run all", QKeySequence("F5"), &MainWindow::runAll, false);
  add("Step", QKeySequence("F6"), &MainWindow::step, false);
  add("Resume", QKeySequence("F8"), &MainWindow::resume, false);
  add("Pause", QKeySequence("F7"), &MainWindow::pause, true);
  add("Cancel", QKeySequence("Esc"), &MainWindow::cancel, true);
}

void MainWindow::setRunning(bool running, Stage stage) {
  running_ = running;
  for (auto* a : idleOnly_) a->setEnabled(!running);
  for (auto* a : busyOnly_) a->setEnabled(running);
  loopClosures_->setEnabled(!running);
  methods_->setEnabled(!running);
  if (running)
    setWindowTitle("loopscope - " + stageName(stage) + "...");
  else
    setWindowTitle("loopscope");
}

bool MainWindow::startRun(const std::function<void(PipelineWorker*, core::PipelineSettings)>& job) {
  if (running_) return false;
  if (!inputsReady_) {
    fail("Open a loop closure or two clouds first.");
    return false;
  }
  lastError_.clear();
  lastRunSettings_ = methods_->settings();
  worker_->resetControls();         // here, not on the worker: a Cancel pressed before it starts must count
  setRunning(true, Stage::Detect);  // before the queued call, so a second click cannot start a second run
  QMetaObject::invokeMethod(
      worker_, [w = worker_, job, s = lastRunSettings_] { job(w, s); }, Qt::QueuedConnection);
  return true;
}

bool MainWindow::confirmCost(Stage from) {
  if (from > Stage::Describe || !inputsReady_) return true;
  const core::PipelineSettings s = methods_->settings();
  QStringList warnings;
  for (const auto& w :
       core::featureCostWarnings(s.features, s.detector, s.descriptor, loadedResolutionM_, loadedPoints_)) {
    const QString text = QString::fromStdString(w);
    // From Describe on, only the descriptor's radii matter.
    if (from == Stage::Describe && !text.startsWith(QString::fromStdString(s.descriptor) + ".")) continue;
    warnings << text;
  }
  if (warnings.isEmpty()) return true;
  for (const auto& w : warnings) emit warned(w);
  statusBar()->showMessage("Warning: " + warnings.first());
  if (!dialogsAllowed()) return true;
  return QMessageBox::question(this, "loopscope",
                               warnings.join("\n\n") + "\n\nRun anyway? (Esc cancels a run at any time.)") ==
         QMessageBox::Yes;
}

void MainWindow::runStage(Stage stage) {
  if (!confirmCost(stage)) return;
  if (startRun([stage](PipelineWorker* w, core::PipelineSettings s) { w->runStage(stage, s); })) clearFrom(stage);
}
bool MainWindow::runForReport() {
  if (!dataset_ || currentLc_.isEmpty() || !confirmCost(next_)) return false;
  const Stage from = next_;
  if (!startRun([](PipelineWorker* w, core::PipelineSettings s) { w->collectReport(s); })) return false;
  if (from != Stage::Done) clearFrom(from);
  return true;
}
void MainWindow::runAll() {
  // From the first stage that is not current (stale or never run); everything when all are.
  if (!confirmCost(next_ == Stage::Done ? Stage::Detect : next_)) return;
  if (startRun([](PipelineWorker* w, core::PipelineSettings s) { w->runFrom(Stage::Done, s); }))
    clearFrom(next_ == Stage::Done ? Stage::Detect : next_);
}
void MainWindow::clearFrom(Stage stage) {
  // At once, not when the worker starts: what the window shows never outlives the request.
  results_->clearFrom(stage);
  inspection_->clearFrom(stage);
}
void MainWindow::step() {
  // The worker's session picks the stage (next_ may predate a settings change still queued).
  if (!confirmCost(next_ == Stage::Done ? Stage::Fine : next_)) return;
  startRun([](PipelineWorker* w, core::PipelineSettings s) { w->runNext(s); });
}
void MainWindow::resume() {
  if (next_ == Stage::Done || !confirmCost(next_)) return;
  // From the session's first stage that is not current (Stage::Done: the worker decides).
  if (startRun([](PipelineWorker* w, core::PipelineSettings s) { w->runFrom(Stage::Done, s); })) clearFrom(next_);
}
void MainWindow::pause() {
  worker_->pause();
  statusBar()->showMessage("Pausing after this stage...");
}
void MainWindow::onStagesChanged(const QVector<int>& states, Stage next) {
  next_ = next;
  std::optional<Stage> stale;
  for (int k = 0; k < states.size() && !stale; ++k)
    if (states[k] == static_cast<int>(core::StageState::Stale)) stale = widgetStage(static_cast<core::SessionStage>(k));
  const bool newlyStale = stale && stale != staleFrom_;
  staleFrom_ = stale;
  results_->setStaleFrom(stale);
  for (QAction* a : stageActions_) {
    const Stage s = static_cast<Stage>(a->data().toInt());
    const int k = static_cast<int>(core::SessionStage(sessionStage(s)));
    const bool isStale = k < states.size() && states[k] == static_cast<int>(core::StageState::Stale);
    a->setText(stageName(s) + (isStale ? " (stale)" : ""));
  }
  if (newlyStale && !running_) {
    statusBar()->showMessage(QString("Settings changed: %1 and later are stale; Step (F6) or Run all (F5) "
                                     "recomputes from %1")
                                 .arg(stageName(*stale)));
  }
}

void MainWindow::cancel() {
  worker_->cancel();
  statusBar()->showMessage("Cancelling...");
}

}  // namespace loopscope::widgets
