#include "loopscope/widgets/export/ExportMenu.hpp"

#include <QDesktopServices>
#include <QDir>
#include <QFileDialog>
#include <QMenu>
#include <QProgressDialog>
#include <QStatusBar>
#include <QUrl>

#include "loopscope/widgets/categorise/CategorisationController.hpp"
#include "loopscope/widgets/categorise/CategoryPanel.hpp"
#include "loopscope/widgets/export/ReportExporter.hpp"
#include "loopscope/widgets/export/ScreenshotDialog.hpp"
#include "loopscope/widgets/export/ViewExporter.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"
#include "loopscope/widgets/window/StudyDialog.hpp"
#include "loopscope/widgets/workers/StudyLauncher.hpp"

namespace loopscope::widgets {

ExportMenu::ExportMenu(MainWindow* window)
    : QObject(window),
      window_(window),
      menu_(new QMenu("E&xport", window)),
      reports_(new ReportExporter(window, this)),
      studies_(new StudyLauncher(this)) {
  openWhenDone_ = !qEnvironmentVariableIsSet("LOOPSCOPE_NO_DIALOGS");
  menu_->addAction("&Screenshot...", this, &ExportMenu::screenshotDialog, QKeySequence("Ctrl+Shift+S"))
      ->setObjectName("actionScreenshot");
  menu_->addAction("&Copy view to clipboard", this, &ExportMenu::copyToClipboard, QKeySequence("Ctrl+Shift+C"))
      ->setObjectName("actionCopyView");
  menu_->addSeparator();
  menu_
      ->addAction("Loop-closure &report (PDF, HTML, CSV, JSON)...", this, &ExportMenu::reportDialog,
                  QKeySequence("Ctrl+Shift+R"))
      ->setObjectName("actionReport");
  menu_->addAction("Run the s&tudy on this dataset...", this, &ExportMenu::studyDialog, QKeySequence("Ctrl+Shift+T"))
      ->setObjectName("actionRunStudy");
  connect(studies_, &StudyLauncher::finished, this, [this](const QString& report, const QString& summary) {
    window_->statusBar()->showMessage("Study done: " + summary + "; report " + report);
    if (openWhenDone_ && !QDesktopServices::openUrl(QUrl::fromLocalFile(report)))
      window_->statusBar()->showMessage("Study done: " + summary + "; report " + report +
                                        " (no program here opens it: open the file from there)");
  });
  connect(studies_, &StudyLauncher::cancelled, this,
          [this](const QString& s) { window_->statusBar()->showMessage("Study " + s); });
  connect(studies_, &StudyLauncher::failed, this,
          [this](const QString& m) { window_->statusBar()->showMessage("Study failed: " + m); });
  connect(reports_, &ReportExporter::progress, this, [this](double f, const QString& m) {
    window_->statusBar()->showMessage(QString("Report: %1 (%2 %)").arg(m).arg(int(100 * f)));
  });
  connect(reports_, &ReportExporter::failed, this,
          [this](const QString& m) { window_->statusBar()->showMessage("Report failed: " + m); });
  connect(reports_, &ReportExporter::finished, this, [this](const QString& html, const QString& pdf) {
    window_->statusBar()->showMessage(QString("Wrote %1 and %2").arg(pdf, html));
    if (openWhenDone_ && !QDesktopServices::openUrl(QUrl::fromLocalFile(pdf)))
      window_->statusBar()->showMessage(
          QString("Wrote %1 and %2 (no program here opens PDFs: open it from there)").arg(pdf, html));
  });
}

bool ExportMenu::exportReport(const QString& outDir) {
  const QString dir = window_->categories()->controller()->datasetDir();
  const QString lc = window_->loopClosures()->current();
  if (dir.isEmpty() || lc.isEmpty()) {
    window_->statusBar()->showMessage("Open a dataset and pick a loop closure for its report.");
    return false;
  }
  if (!reports_->start(outDir)) {
    window_->statusBar()->showMessage(reports_->isRunning() ? "A report is being written already."
                                                            : "Wait for the run to end, then export the report.");
    return false;
  }
  window_->statusBar()->showMessage("Report of " + lc + ": from the stages on screen...");
  return true;
}

bool ExportMenu::runStudy(const StudyRequest& request) {
  if (!studies_->start(request)) {
    window_->statusBar()->showMessage("A study is running already.");
    return false;
  }
  // Non-modal: the window stays usable while the study runs; Cancel stops it (resumable).
  auto* dialog = new QProgressDialog("Running the study...", "Cancel", 0, 1000, window_);
  dialog->setObjectName("studyProgress");
  dialog->setWindowTitle("loopscope study");
  dialog->setMinimumDuration(0);
  dialog->setAutoClose(false);
  dialog->setAutoReset(false);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  connect(dialog, &QProgressDialog::canceled, studies_, &StudyLauncher::cancel);
  connect(studies_, &StudyLauncher::progress, dialog, [dialog](double f, const QString& m) {
    dialog->setValue(int(1000 * f));
    dialog->setLabelText(m);
  });
  connect(studies_, &StudyLauncher::finished, dialog, &QWidget::close);
  connect(studies_, &StudyLauncher::cancelled, dialog, &QWidget::close);
  connect(studies_, &StudyLauncher::failed, dialog, &QWidget::close);
  if (!qEnvironmentVariableIsSet("LOOPSCOPE_NO_DIALOGS")) dialog->show();
  window_->statusBar()->showMessage("Study running in " + request.outDir);
  return true;
}

void ExportMenu::studyDialog() {
  const auto* controller = window_->categories()->controller();
  if (!controller->manifest()) {
    window_->statusBar()->showMessage("Open a dataset first: the study runs over its loop closures.");
    return;
  }
  const auto s = window_->methods()->settings();
  StudyDialog dialog(controller->datasetDir(), *controller->manifest(), window_->loopClosures()->current(),
                     QString::fromStdString(s.detector), QString::fromStdString(s.descriptor), window_);
  if (dialog.exec() == QDialog::Accepted) runStudy(dialog.request());
}

void ExportMenu::reportDialog() {
  const QString dataset = window_->categories()->controller()->datasetDir();
  // The proposed folder exists, so the dialog opens in it (not in its parent).
  if (!dataset.isEmpty()) QDir(dataset).mkpath("reports");
  const QString out =
      QFileDialog::getExistingDirectory(window_, "Folder for the loop-closure report",
                                        dataset.isEmpty() ? QDir::currentPath() : QDir(dataset).filePath("reports"));
  if (!out.isEmpty()) exportReport(out);
}

QString ExportMenu::suggestedName(const QString& suffix) const {
  const QString lc = window_->loopClosures()->current();
  return QDir::current().filePath((lc.isEmpty() ? QString("view") : lc) + suffix);
}

QStringList ExportMenu::legendLines() const {
  QStringList lines;
  const QString lc = window_->loopClosures()->current();
  QString title = lc.isEmpty() ? QString("loopscope") : lc;
  if (const auto* m = window_->categories()->controller()->manifest()) {
    if (const auto* l = m->findLoopClosure(lc.toStdString())) {
      if (!l->section.empty()) title += " (" + QString::fromStdString(l->section) + ")";
    }
  }
  lines << title;
  const auto s = window_->methods()->settings();
  lines << QString("%1 + %2").arg(QString::fromStdString(s.detector), QString::fromStdString(s.descriptor));
  for (const char* row : {"keypoints", "matches", "inliers", "fine"}) {
    const QString t = window_->results()->text(row);
    if (!t.isEmpty() && t != "-") lines << QString("%1: %2").arg(row, t);
  }
  lines << "red: keypoints; green / red lines: coarse inliers / outliers";
  return lines;
}

bool ExportMenu::saveScreenshot(const QString& path, ScreenshotOptions options) {
  options.legendLines = legendLines();
  QString error;
  const bool ok = ViewExporter::save(window_->inspection(), path, options, &error);
  window_->statusBar()->showMessage(ok ? QString("Wrote %1 (%2 x %3)").arg(path).arg(options.width).arg(options.height)
                                       : error);
  return ok;
}

void ExportMenu::screenshotDialog() {
  ScreenshotDialog dialog(suggestedName(".png"), window_->inspection()->isSplit(), window_);
  if (dialog.exec() == QDialog::Accepted) saveScreenshot(dialog.path(), dialog.options());
}

void ExportMenu::copyToClipboard() {
  ScreenshotOptions o;
  const QSize s = window_->inspection()->cloudView()->size();
  o.width = std::max(s.width(), 64) * 2;
  o.height = std::max(s.height(), 64) * 2;
  o.allViews = window_->inspection()->isSplit();
  o.legendLines = legendLines();
  ViewExporter::copyToClipboard(window_->inspection(), o);
  window_->statusBar()->showMessage(QString("Copied the view (%1 x %2) to the clipboard").arg(o.width).arg(o.height));
}

}  // namespace loopscope::widgets
