#pragma once
// Exports the per-loop-closure report from the GUI: the window's own pipeline session supplies
// the results (the stages not yet current run first, on the pipeline worker, shown in the
// window as any run is), and the pictures and files are written on the GUI thread.
#include <QObject>
#include <QString>

#include "loopscope/widgets/export/LoopClosureReportWriter.hpp"

namespace loopscope::widgets {

class MainWindow;

class ReportExporter : public QObject {
  Q_OBJECT
 public:
  ReportExporter(MainWindow* window, QObject* parent = nullptr);

  /// Starts the report of the loop closure on screen into `outDir`; false when one is already
  /// being written or the window cannot run now.
  bool start(const QString& outDir);
  void cancel();
  bool isRunning() const { return running_; }

 signals:
  void progress(double fraction, const QString& message);
  /// Files written; `pdf` is the report to open.
  void finished(const QString& html, const QString& pdf);
  void failed(const QString& message);

 private:
  MainWindow* window_;
  QString outDir_;
  bool running_ = false;
  LoopClosureReportWriter::Written written_;
};

}  // namespace loopscope::widgets
