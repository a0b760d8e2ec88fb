#pragma once
// Writes a loop closure's report folder from a ReportData (GUI thread: renders pictures with
// VTK offscreen): <lc>-report.html and .pdf, <lc>-prior.png and <lc>-final.png (source over
// target before and after alignment), <lc>-correspondences.csv and <lc>-result.json (every
// transform, error and count).
#include <QString>
#include <QStringList>

#include "loopscope/widgets/workers/ReportData.hpp"

namespace loopscope::widgets {

class LoopClosureReportWriter {
 public:
  struct Written {
    QString html, pdf;
    QStringList all;  ///< every file written
  };
  /// False with `error` (naming the file) on failure.
  static bool write(const ReportData& data, const QString& outDir, Written* written, QString* error);
};

}  // namespace loopscope::widgets
