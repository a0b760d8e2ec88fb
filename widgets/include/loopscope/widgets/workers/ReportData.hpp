#pragma once
// What a loop-closure report shows: the session's own inputs and results, collected by the
// pipeline worker (PipelineWorker::collectReport) so a report is what the window showed, never a
// second run. The pictures are rendered by LoopClosureReportWriter on the GUI thread.
#include <QMetaType>
#include <QString>

#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"

namespace loopscope::widgets {

struct ReportData {
  QString datasetDir;
  std::string datasetName;
  core::LoopClosure loopClosure;
  core::Cloud source, target;  ///< as aligned (non-finite points removed)
  core::PipelineSettings settings;
  core::PipelineResult result;
};

}  // namespace loopscope::widgets

Q_DECLARE_METATYPE(loopscope::widgets::ReportData)
