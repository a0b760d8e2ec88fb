#include "ScriptedRun.hpp"

#include <QApplication>
#include <QCommandLineParser>
#include <QDockWidget>
#include <QTimer>
#include <algorithm>
#include <functional>
#include <iostream>
#include <memory>
#include <utility>

#include "loopscope/widgets/categorise/CategoryPanel.hpp"
#include "loopscope/widgets/export/ExportMenu.hpp"
#include "loopscope/widgets/export/ReportExporter.hpp"
#include "loopscope/widgets/export/ViewExporter.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"

namespace loopscope::gui {
namespace {

using widgets::MainWindow;

QSize parseSize(const QString& text, QSize fallback) {
  const QStringList wh = text.split('x');
  const int w = wh.value(0).toInt(), h = wh.value(1).toInt();
  return w > 0 && h > 0 ? QSize(w, h) : fallback;
}

void printResults(MainWindow& window) {
  for (const char* row :
       {"keypoints", "descriptors", "matches", "inliers", "recall", "coarse", "fine", "consistency", "timings"}) {
    std::cout << row << ": " << window.results()->text(row).toStdString() << "\n";
  }
  if (!window.lastError().isEmpty()) std::cout << "last error: " << window.lastError().toStdString() << "\n";
  std::cout.flush();
}

/// Saves the screenshots asked for (3D view offscreen at --size, whole window) and quits with
/// 0, or 1 when one could not be written. Does nothing when none was asked for.
std::function<bool()> screenshotsStep(MainWindow& window, const QCommandLineParser& parser) {
  const QString viewShot = parser.value("view-screenshot");
  const QString windowShot = parser.isSet("grab") ? parser.value("grab") : parser.value("window-screenshot");
  const QSize size = parseSize(parser.value("size"), QSize(1200, 900));
  return [&window, viewShot, windowShot, size] {
    if (viewShot.isEmpty() && windowShot.isEmpty()) return false;
    // Let queued replots and renders land before the pictures are taken.
    QTimer::singleShot(500, &window, [&window, viewShot, windowShot, size] {
      bool ok = true;
      if (!viewShot.isEmpty()) {
        widgets::ScreenshotOptions o;
        o.width = std::max(size.width(), 64);
        o.height = std::max(size.height(), 64);
        o.allViews = window.inspection()->isSplit();
        ok = window.exports()->saveScreenshot(viewShot, o) && ok;
      }
      if (!windowShot.isEmpty()) {
        window.view()->render();
        QString why;
        const bool saved = widgets::savePngAtomically(window.grab().toImage(), windowShot, &why);
        if (!saved) std::cerr << "loopscope: error: " << why.toStdString() << "\n";
        ok = saved && ok;
      }
      if (ok) std::cout << "wrote " << (viewShot + " " + windowShot).trimmed().toStdString() << std::endl;
      QApplication::exit(ok ? 0 : 1);
    });
    return true;
  };
}

/// The view after a scripted run: error map and camera preset.
void applyViewAfterRun(MainWindow& window, const QString& errorMap, const QString& camera) {
  auto* view = window.inspection();
  if (errorMap == "latest")
    view->setShowConsistency(true);
  else if (errorMap == "prior")
    view->setErrorMap(widgets::PoseKind::Initial);
  else if (errorMap == "coarse")
    view->setErrorMap(widgets::PoseKind::Coarse);
  else if (errorMap == "fine")
    view->setErrorMap(widgets::PoseKind::Fine);
  using Preset = widgets::InspectionView::CameraPreset;
  if (camera == "top")
    view->setCamera(Preset::Top);
  else if (camera == "along-track")
    view->setCamera(Preset::AlongTrack);
  else if (camera == "iso")
    view->setCamera(Preset::Iso);
}

/// --report DIR: once the loop closure is loaded, write its report and quit.
void wireReport(MainWindow& window, const QString& dir) {
  auto* reports = window.exports()->reports();
  window.exports()->setOpenWhenDone(false);
  QObject::connect(reports, &widgets::ReportExporter::finished, &window, [](const QString& html, const QString& pdf) {
    std::cout << "wrote " << pdf.toStdString() << " " << html.toStdString() << "\n";
    QCoreApplication::exit(0);
  });
  QObject::connect(reports, &widgets::ReportExporter::failed, &window, [](const QString& m) {
    std::cerr << "loopscope: error: " << m.toStdString() << "\n";
    QCoreApplication::exit(1);
  });
  auto started = std::make_shared<bool>(false);
  auto startReport = [&window, started, dir] {
    if (std::exchange(*started, true)) return;
    if (!window.exports()->exportReport(dir)) {
      std::cerr << "loopscope: error: --report needs a dataset and --lc\n";
      QCoreApplication::exit(2);
    }
  };
  if (window.isRunning())
    QObject::connect(&window, &MainWindow::workerIdle, &window, startReport);
  else
    QTimer::singleShot(0, &window, startReport);
}

/// --run / --stage: step through the stages up to `last`, print what the results panel shows,
/// then take the screenshots asked for, or quit with --quit.
void wireRun(MainWindow& window, const QCommandLineParser& parser, int last, std::function<bool()> screenshots) {
  auto done = std::make_shared<int>(-1);  // stages run so far; -1: still loading
  const QString errorMap = parser.isSet("show-consistency") ? "latest" : parser.value("error-map");
  const QString camera = parser.value("camera");
  const bool quit = parser.isSet("quit"), lcGiven = parser.isSet("lc");
  QObject::connect(
      &window, &MainWindow::workerIdle, &window, [&window, done, last, errorMap, camera, quit, lcGiven, screenshots] {
        if (*done < 0 && !window.lastError().isEmpty()) return QApplication::exit(1);  // printed by scriptWindow
        if (*done >= last + 1) return;  // finished; idle again after a later user action
        if (*done < last && (*done < 0 || window.lastError().isEmpty() || *done >= 3)) {
          ++*done;
          window.step();
          // A step that could not start (no pair open, e.g. a dataset without --lc)
          // brings no idle signal: end here instead of waiting for one.
          if (!window.isRunning()) {
            if (!lcGiven && window.loopClosures()->visibleCount() > 0)
              std::cerr << "loopscope: error: --run / --stage on a dataset needs --lc ID (one of the "
                        << window.loopClosures()->visibleCount() << " in its Loop closures panel)" << std::endl;
            QTimer::singleShot(0, [] { QApplication::exit(1); });
          }
          return;
        }
        *done = last + 1;
        applyViewAfterRun(window, errorMap, camera);
        printResults(window);
        if (!screenshots() && quit) QTimer::singleShot(0, [] { QApplication::exit(0); });
      });
}

}  // namespace

int scriptWindow(MainWindow& window, const QCommandLineParser& parser) {
  if (parser.isSet("grab") || parser.isSet("window-screenshot")) {  // a known size, whatever the last session left
    window.resize(parseSize(parser.value("size"), QSize(1400, 900)));
  }
  window.show();
  // Scripted: no modal dialog may wait for a user who is not there; errors go to stderr and a
  // failed load ends the program with 1.
  bool scripted = false;
  for (const char* o : {"run", "stage", "quit", "grab", "window-screenshot", "view-screenshot", "report"})
    scripted = scripted || parser.isSet(o);
  if (scripted) {
    window.setScripted(true);
    QObject::connect(&window, &MainWindow::failed, &window,
                     [](const QString& m) { std::cerr << "loopscope: error: " << m.toStdString() << std::endl; });
    QObject::connect(&window, &MainWindow::warned, &window,
                     [](const QString& m) { std::cerr << "loopscope: warning: " << m.toStdString() << std::endl; });
    QObject::connect(&window, &MainWindow::workerIdle, &window, [&window] {
      if (window.lastLoadFailed()) QApplication::exit(1);
    });
  }
  // Methods given on the command line win over those remembered for the dataset, which are
  // restored when it opens: apply them again at the first idle after loading, before any run.
  auto applyMethods = [&window, &parser] {
    auto* methods = window.methods();
    if (parser.isSet("detector")) methods->setDetector(parser.value("detector"));
    if (parser.isSet("descriptor")) methods->setDescriptor(parser.value("descriptor"));
    if (parser.isSet("profile")) methods->setProfile(parser.value("profile"));
  };
  applyMethods();
  auto applied = std::make_shared<bool>(false);
  QObject::connect(&window, &MainWindow::workerIdle, &window, [applyMethods, applied] {
    if (!std::exchange(*applied, true)) applyMethods();
  });
  if (parser.isSet("layout")) {
    const int layout = QStringList{"side-by-side", "overlaid", "vertical", "split"}.indexOf(parser.value("layout"));
    if (layout < 0) {
      std::cerr << "loopscope: error: --layout must be side-by-side, overlaid, vertical or split\n";
      return 2;
    }
    window.inspection()->setLayoutIndex(layout);
  }
  if (parser.isSet("lines")) {
    const int lines =
        QStringList{"none", "all", "inliers-outliers", "inliers", "outliers", "clique"}.indexOf(parser.value("lines"));
    if (lines < 0) {
      std::cerr << "loopscope: error: --lines must be none, all, inliers-outliers, inliers, outliers or clique\n";
      return 2;
    }
    window.inspection()->setLines(static_cast<widgets::InspectionView::Lines>(lines));
  }
  const QStringList stages = {"detect", "describe", "match", "coarse", "fine"};
  const int last = parser.isSet("stage") ? static_cast<int>(stages.indexOf(parser.value("stage").toLower())) : 4;
  if (last < 0) {
    std::cerr << "loopscope: error: --stage must be one of " << stages.join(", ").toStdString() << "\n";
    return 2;
  }

  const QStringList files = parser.positionalArguments();
  if (!files.isEmpty() && window.openPaths(files) && parser.isSet("lc")) window.selectLoopClosure(parser.value("lc"));
  if (parser.isSet("show-agreement")) window.categories()->setAgreementVisible(true);
  if (parser.isSet("show-trajectory")) {
    if (auto* d = window.findChild<QDockWidget*>("trajectoryDock")) d->raise();
  }
  auto screenshots = screenshotsStep(window, parser);
  if (parser.isSet("report")) wireReport(window, parser.value("report"));
  if (parser.isSet("run") || parser.isSet("stage")) {
    wireRun(window, parser, last, screenshots);
  } else if (parser.isSet("view-screenshot") || parser.isSet("window-screenshot") || parser.isSet("grab")) {
    // No run: the pictures once everything asked for has loaded.
    auto taken = std::make_shared<bool>(false);
    auto once = [screenshots, taken] {
      if (!std::exchange(*taken, true)) screenshots();
    };
    if (window.isRunning())
      QObject::connect(&window, &MainWindow::workerIdle, &window, once);
    else
      QTimer::singleShot(300, &window, once);
  }
  return 0;
}

}  // namespace loopscope::gui
