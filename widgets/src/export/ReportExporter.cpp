#include "loopscope/widgets/export/ReportExporter.hpp"

#include "loopscope/widgets/window/MainWindow.hpp"
#include "loopscope/widgets/workers/PipelineWorker.hpp"

namespace loopscope::widgets {

ReportExporter::ReportExporter(MainWindow* window, QObject* parent) : QObject(parent), window_(window) {
  PipelineWorker* worker = window_->worker();
  connect(worker, &PipelineWorker::progress, this, [this](const QString& m, double f) {
    if (running_) emit progress(f < 0.0 ? 0.0 : f, m);
  });
  connect(worker, &PipelineWorker::reportFailed, this, [this](const QString& m) {
    if (!std::exchange(running_, false)) return;
    emit failed(m);
  });
  connect(worker, &PipelineWorker::reportReady, this, [this](const ReportData& d) {
    if (!std::exchange(running_, false)) return;
    QString error;
    if (!LoopClosureReportWriter::write(d, outDir_, &written_, &error)) return emit failed(error);
    emit finished(written_.html, written_.pdf);
  });
}

bool ReportExporter::start(const QString& outDir) {
  if (running_) return false;
  outDir_ = outDir;
  running_ = window_->runForReport();
  return running_;
}

void ReportExporter::cancel() {
  window_->cancel();
}

}  // namespace loopscope::widgets
