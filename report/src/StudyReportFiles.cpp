#include "loopscope/report/StudyReportFiles.hpp"

#include <filesystem>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/report/StudyReport.hpp"
#include "loopscope/report/HtmlToPdf.hpp"
#include "loopscope/report/PlotRenderer.hpp"

namespace loopscope::report {

core::Result<StudyReportFiles> writeStudyReportFiles(const std::string& resultsDir, const std::string& htmlPath) {
  core::removeStaleTempFiles(resultsDir);  // a report a kill cut short
  auto html = core::report::renderStudyReport(resultsDir, renderPlotPng);
  if (!html) return html.status();
  StudyReportFiles files;
  const std::filesystem::path htmlFile =
      htmlPath.empty() ? std::filesystem::path(resultsDir) / "report.html" : std::filesystem::path(htmlPath);
  files.html = htmlFile.string();
  if (auto st = core::writeFileAtomically(files.html, *html); !st) return st;
  files.pdf = std::filesystem::path(htmlFile).replace_extension(".pdf").string();
  PdfSettings pdf;
  pdf.title = "loopscope study report";
  if (auto st = htmlToPdf(*html, files.pdf, pdf); !st) {
    // A new page beside an old PDF (or none) would disagree: neither is left.
    std::error_code ec;
    std::filesystem::remove(files.html, ec);
    std::filesystem::remove(files.pdf, ec);
    return core::makeError(st.code(), st.message() + "; removed " + files.html + " too, so no report is half new");
  }
  return files;
}

}  // namespace loopscope::report
