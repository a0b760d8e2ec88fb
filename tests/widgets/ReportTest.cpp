// The per-loop-closure report from the GUI: the pipeline on the report worker, then HTML, PDF
// (pages and text checked with poppler's pdfinfo / pdftotext), pictures, CSV and JSON.
#include <gtest/gtest.h>

#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <nlohmann/json.hpp>

#include "GuiTestApp.hpp"
#include "SeabedDataset.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "loopscope/report/HtmlToPdf.hpp"
#include "loopscope/widgets/export/ExportMenu.hpp"
#include "loopscope/widgets/export/ReportExporter.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"
#include "support/KillAndDiskFull.hpp"
#include "support/SyntheticSeabed.hpp"

using namespace loopscope;

namespace {
QString run(const QString& exe, const QStringList& args, int* rc = nullptr) {
  QProcess p;
  p.start(exe, args);
  p.waitForFinished(60000);
  if (rc) *rc = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  return QString::fromUtf8(p.readAllStandardOutput());
}
int pdfPages(const QString& pdf) {
  const QString info = run("pdfinfo", {pdf});
  for (const QString& line : info.split('\n')) {
    if (line.startsWith("Pages:")) return line.mid(6).trimmed().toInt();
  }
  return -1;
}
QString pageText(const QString& pdf, int page) {
  // NFKC: the PDF's fonts set "fi" as a ligature, which pdftotext returns as one character.
  return run("pdftotext", {"-layout", "-f", QString::number(page), "-l", QString::number(page), pdf, "-"})
      .normalized(QString::NormalizationForm_KC);
}

}  // namespace

TEST(Report, PerLoopClosurePdfHasThreePagesWithTheRunsNumbers) {
  test::guiApp();
  test::TempDir tmp;
  test::makeSeabedDataset(tmp);
  widgets::MainWindow window;
  window.show();
  ASSERT_TRUE(window.openDataset(QString::fromStdString(tmp.path().string())));
  ASSERT_TRUE(window.selectLoopClosure("lc7"));
  ASSERT_TRUE(test::waitFor([&] { return !window.isRunning(); }));
  window.methods()->setDetector("ISS");
  window.methods()->setDescriptor("FPFH");
  window.methods()->setProfile("scaled");
  window.exports()->setOpenWhenDone(false);
  const QString out = QString::fromStdString(tmp.file("reports"));
  QSignalSpy done(window.exports()->reports(), &widgets::ReportExporter::finished);
  QSignalSpy failed(window.exports()->reports(), &widgets::ReportExporter::failed);
  ASSERT_TRUE(window.exports()->exportReport(out));
  EXPECT_FALSE(window.exports()->exportReport(out)) << "one report at a time";
  ASSERT_TRUE(test::waitFor([&] { return done.count() + failed.count() > 0; }, 300000));
  ASSERT_EQ(failed.count(), 0) << failed.first().first().toString().toStdString();
  const QString pdf = done.first().at(1).toString();
  EXPECT_EQ(pdf, out + "/lc7-report.pdf");

  // The numbers the report must show, from the JSON written beside it.
  QFile jf(out + "/lc7-result.json");
  ASSERT_TRUE(jf.open(QIODevice::ReadOnly));
  const auto j = nlohmann::json::parse(jf.readAll().toStdString());
  const int kpSource = j["keypoints"]["source"], kpTarget = j["keypoints"]["target"];
  const int matches = j["correspondences"];
  ASSERT_GT(matches, 0);
  EXPECT_EQ(j["detector"], "ISS");

  ASSERT_EQ(pdfPages(pdf), 3);
  const QString p1 = pageText(pdf, 1), p2 = pageText(pdf, 2), p3 = pageText(pdf, 3);
  EXPECT_TRUE(p1.contains("Loop closure lc7")) << p1.toStdString();
  EXPECT_TRUE(p1.contains("Results: ISS + FPFH"));
  EXPECT_TRUE(p1.contains(QString("%1 / %2").arg(kpSource).arg(kpTarget))) << p1.toStdString();
  EXPECT_TRUE(p1.contains("rocks <large>")) << "notes, escaped in HTML, read back as written";
  for (const char* s : {"se(3) errors", "fine vs truth", "Self-consistency errors", "Timings", "recall"}) {
    EXPECT_TRUE(p1.contains(s)) << s;
  }
  EXPECT_TRUE(p2.contains("Pictures"));
  EXPECT_TRUE(p2.contains("navigation prior"));
  EXPECT_TRUE(p3.contains("Parameters"));
  for (const char* s : {"coarse.noiseBoundM", "fine.maxIterations", "consistency.cell_size_m", "features."}) {
    EXPECT_TRUE(p3.contains(s)) << s;
  }
  // CSV: the noise bound line, a header and one row per correspondence.
  QFile csv(out + "/lc7-correspondences.csv");
  ASSERT_TRUE(csv.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(csv.readAll()).trimmed().split('\n');
  EXPECT_EQ(lines.size(), matches + 2);
  EXPECT_TRUE(lines.value(0).startsWith("# noise_bound_m=")) << lines.value(0).toStdString();
  EXPECT_TRUE(QFile::exists(out + "/lc7-final.png"));
  EXPECT_TRUE(QFile::exists(out + "/lc7-report.html"));

  // On a full disk: the failure names the file and the cause, and no file of the report is left.
  test::SmallDisk disk(tmp.path() / "disk", "8m");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const QString full = QString::fromStdString((disk.path() / "reports").string());
  std::filesystem::create_directories(full.toStdString());
  disk.fill();
  ASSERT_TRUE(window.exports()->exportReport(full));
  ASSERT_TRUE(test::waitFor([&] { return done.count() + failed.count() > 1; }, 300000));
  ASSERT_EQ(failed.count(), 1) << "a report was written onto a full disk";
  const std::string why = failed.first().first().toString().toStdString();
  EXPECT_NE(why.find(full.toStdString() + "/lc7-"), std::string::npos) << why;
  EXPECT_NE(why.find("No space left on device"), std::string::npos) << why;
  EXPECT_TRUE(test::filesUnder(full.toStdString()).empty()) << test::filesUnder(full.toStdString()).begin()->first;
}

TEST(Report, PdfWriterNamesAMissingPicture) {
  test::guiApp();
  test::TempDir tmp;
  report::PdfSettings settings;
  settings.imageDir = tmp.path().string();
  const core::Status st = report::htmlToPdf("<p><img src=\"gone.png\"></p>", tmp.file("x.pdf"), settings);
  EXPECT_FALSE(st);
  EXPECT_NE(st.message().find("gone.png"), std::string::npos) << st.message();
  EXPECT_FALSE(QFile::exists(QString::fromStdString(tmp.file("x.pdf"))));
}
