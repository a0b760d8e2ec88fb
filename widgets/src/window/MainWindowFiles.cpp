// MainWindow: opening cloud files and datasets from the File menu, and datasets made from
// cloud files (New dataset from files, Save pair as dataset), so a pair opened directly gets a
// home for categories, notes and reports.
#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QStatusBar>

#include "loopscope/core/dataset/DatasetEditor.hpp"
#include "loopscope/widgets/categorise/CategoryPanel.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"
#include "loopscope/widgets/window/RecentFilesMenu.hpp"
#include "loopscope/widgets/workers/PipelineWorker.hpp"

namespace loopscope::widgets {

bool MainWindow::selectLoopClosure(const QString& lcId) {
  if (isOpeningDataset()) {
    pendingLc_ = lcId;
    return true;
  }
  if (!dataset_ || running_) return false;
  if (loopClosures_->current() != lcId) {
    // Selecting the row comes back here through LoopClosurePanel::selected.
    if (loopClosures_->select(lcId)) return true;
    fail("No loop closure " + lcId);
    return false;
  }
  if (currentLc_ == lcId && inputsReady_) return true;
  pendingOpen_ = PendingOpen{{}, currentLc_, inputsReady_};
  currentLc_ = lcId;
  inputsReady_ = false;
  worker_->resetControls();
  setRunning(true, Stage::Load);
  QMetaObject::invokeMethod(
      worker_, [w = worker_, dir = QString::fromStdString(dataset_->dir()), lcId] { w->loadLoopClosure(dir, lcId); },
      Qt::QueuedConnection);
  return true;
}

bool MainWindow::openClouds(const QStringList& paths) {
  if (running_) return false;
  if (paths.isEmpty() || paths.size() > 2) {
    fail("Open one or two cloud files (source, then target).");
    return false;
  }
  // Nothing changes until the clouds are loaded (applyPendingOpen): a failed open leaves the
  // window, its dataset and Open recent as they were.
  pendingOpen_ = PendingOpen{paths, currentLc_, inputsReady_};
  lastError_.clear();
  worker_->resetControls();
  setRunning(true, Stage::Load);
  QMetaObject::invokeMethod(
      worker_, [w = worker_, a = paths.first(), b = paths.last()] { w->loadFiles(a, b); }, Qt::QueuedConnection);
  return true;
}

void MainWindow::applyPendingOpen() {
  if (!pendingOpen_) return;
  const QStringList files = std::exchange(pendingOpen_, std::nullopt)->files;
  if (files.isEmpty()) return;  // a loop closure of the open dataset
  dataset_.reset();
  datasetLock_ = core::FileLock();
  categories_->closeDataset();
  loopClosures_->clear();
  currentLc_.clear();
  settingsKey_ = files.join('|');
  openFiles_ = files;
  methods_->restoreFor(settingsKey_);
  recentMenu_->add(files);
}

void MainWindow::restoreAfterFailedLoad() {
  pendingLc_.clear();
  if (!pendingOpen_) return;
  const PendingOpen was = *std::exchange(pendingOpen_, std::nullopt);
  currentLc_ = was.previousLc;
  inputsReady_ = was.previousInputsReady;
  // The list follows: back on the loop closure still on screen (no reload: it is loaded).
  if (!was.previousLc.isEmpty() && loopClosures_->current() != was.previousLc) loopClosures_->select(was.previousLc);
}

bool MainWindow::openPaths(const QStringList& paths) {
  if (paths.size() == 1 && (QFileInfo(paths[0]).isDir() || paths[0].endsWith(".json"))) return openDataset(paths[0]);
  return openClouds(paths);
}

void MainWindow::openDatasetDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, "Open dataset folder");
  if (!dir.isEmpty()) openDataset(dir);
}

void MainWindow::openCloudsDialog() {
  const QStringList files =
      QFileDialog::getOpenFileNames(this, "Open source and target clouds", QString(), kCloudFileFilter);
  if (!files.isEmpty()) openClouds(files);
}

bool MainWindow::newDatasetFromFiles(const QString& dir, const QStringList& files) {
  if (running_) return false;
  std::vector<std::string> paths;
  for (const auto& f : files) paths.push_back(f.toStdString());
  QApplication::setOverrideCursor(Qt::WaitCursor);
  statusBar()->showMessage(QString("Making a dataset in %1 from %2 files...").arg(dir).arg(files.size()));
  QApplication::processEvents();
  auto ds = core::createDatasetFromFiles(dir.toStdString(), paths);
  QApplication::restoreOverrideCursor();
  if (!ds) {
    fail(QString::fromStdString(ds.status().message()));
    return false;
  }
  return openDataset(dir);
}

bool MainWindow::saveAsDataset(const QString& dir) {
  if (openFiles_.size() != 2) {
    fail("Save as dataset keeps a pair opened with File > Open clouds; open two cloud files first.");
    return false;
  }
  return newDatasetFromFiles(dir, openFiles_);
}

void MainWindow::newDatasetDialog() {
  const QStringList files = QFileDialog::getOpenFileNames(
      this, "Cloud files for the new dataset (each is aligned onto the next)", QString(), kCloudFileFilter);
  if (files.isEmpty()) return;
  if (files.size() < 2) {
    fail("A dataset needs two or more cloud files: each becomes a submap, aligned onto the next one.");
    return;
  }
  const QString dir = QFileDialog::getExistingDirectory(this, "Folder for the new dataset (an empty one)");
  if (!dir.isEmpty()) newDatasetFromFiles(dir, files);
}

void MainWindow::saveAsDatasetDialog() {
  if (openFiles_.size() != 2) {
    fail("Save as dataset keeps a pair opened with File > Open clouds; open two cloud files first.");
    return;
  }
  const QString dir = QFileDialog::getExistingDirectory(this, "Folder for the dataset (an empty one)");
  if (!dir.isEmpty()) saveAsDataset(dir);
}

}  // namespace loopscope::widgets
