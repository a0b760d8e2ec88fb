// The study report as HTML with QCustomPlot figures and as PDF, headless: every table title
// and figure caption of the page is in the PDF's text (pdftotext), the page count is
// plausible, and incomplete results say what is missing in both.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "loopscope/core/report/StudyReport.hpp"
#include "loopscope/core/study/StudyRunner.hpp"
#include "loopscope/report/HtmlToPdf.hpp"
#include "loopscope/report/PlotRenderer.hpp"
#include "support/StudyFixtures.hpp"

using namespace loopscope;
using loopscope::test::TempDir;
namespace fs = std::filesystem;

namespace {

/// pdftotext of `pdf` (poppler-utils), pages separated by form feeds.
std::string pdfText(const std::string& pdf) {
  const std::string txt = pdf + ".txt";
  const std::string cmd = "pdftotext -enc UTF-8 '" + pdf + "' '" + txt + "'";
  if (std::system(cmd.c_str()) != 0) return {};
  return test::readText(txt);
}

/// Letters and digits only: pdftotext wraps lines and spaces differently from the HTML, and
/// gives typographic ligatures (U+FB01 "fi", U+FB02 "fl") as one character.
std::string squeeze(std::string s) {
  for (const auto& [lig, plain] : {std::pair{"\xef\xac\x81", "fi"}, {"\xef\xac\x82", "fl"}}) {
    for (auto p = s.find(lig); p != std::string::npos; p = s.find(lig)) s.replace(p, 3, plain);
  }
  std::string out;
  for (unsigned char c : s)
    if (std::isalnum(c)) out += static_cast<char>(c);
  return out;
}

std::string unescape(std::string s) {
  for (const auto& [from, to] : {std::pair{"&amp;", "&"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}}) {
    for (auto p = s.find(from); p != std::string::npos; p = s.find(from)) s.replace(p, std::string(from).size(), to);
  }
  return s;
}

/// Section titles (<h2>) and figure captions ("Figure N: ...") of the HTML page.
std::vector<std::string> titlesAndCaptions(const std::string& html) {
  std::vector<std::string> out;
  static const std::regex re(R"(<h2>([^<]*)</h2>|<i>(Figure [0-9]+: [^<]*)</i>)");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back(unescape((*it)[1].matched ? (*it)[1].str() : (*it)[2].str()));
  }
  return out;
}

class StudyReportPdf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    test::makeTinyStudyDataset(tmp_->file("ds"));
    core::study::StudyRunOptions o;
    o.datasetDir = tmp_->file("ds");
    o.outDir = tmp_->file("results");
    o.config = test::tinyStudyConfig();
    o.jobs = 1;
    auto r = core::study::runStudy(o);
    ASSERT_TRUE(r.isOk()) << r.status().message();
  }
  static void TearDownTestSuite() { delete tmp_; }
  static TempDir* tmp_;
};
TempDir* StudyReportPdf::tmp_ = nullptr;

}  // namespace

TEST_F(StudyReportPdf, EveryTableTitleAndFigureCaptionIsInTheHtmlAndThePdf) {
  auto html = core::report::renderStudyReport(tmp_->file("results"), report::renderPlotPng);
  ASSERT_TRUE(html.isOk()) << html.status().message();
  const auto items = titlesAndCaptions(*html);
  std::size_t figures = 0;
  for (const auto& t : items) {
    if (t.rfind("Figure ", 0) != 0) continue;
    ++figures;
    EXPECT_EQ(t.rfind("Figure " + std::to_string(figures) + ":", 0), 0u)
        << "figures numbered in page order: " << t << " (expected " << figures << ")";
  }
  EXPECT_GE(items.size(), 20u);
  EXPECT_EQ(figures, 12u);  // sensitivity x2, repeatability x2, ISS x3, consistency, top-down x2, ground truth x2
  EXPECT_EQ(html->find("not drawn"), std::string::npos) << "every figure has a renderer";
  EXPECT_EQ(html->find("http"), std::string::npos) << "self-contained: nothing external";
  EXPECT_NE(html->find("<b>"), std::string::npos) << "best values in bold";

  const std::string pdf = tmp_->file("results/report.pdf");
  ASSERT_TRUE(report::htmlToPdf(*html, pdf).isOk());
  const std::string text = pdfText(pdf);
  ASSERT_FALSE(text.empty()) << "pdftotext failed on " << pdf;
  const std::string flat = squeeze(text);
  for (const auto& t : items) EXPECT_NE(flat.find(squeeze(t)), std::string::npos) << "missing from the PDF: " << t;
  const auto pages = std::count(text.begin(), text.end(), '\f');
  EXPECT_GE(pages, 4);   // ten figures and a dozen tables do not fit on fewer A4 pages
  EXPECT_LE(pages, 30);  // nor need more
}

TEST_F(StudyReportPdf, IncompleteResultsSayWhatIsMissingInThePdf) {
  const std::string dir = tmp_->file("partial");
  fs::copy(tmp_->file("results"), dir, fs::copy_options::recursive);
  fs::remove(fs::path(dir) / "pipeline.csv");
  std::string summary = test::readText(fs::path(dir) / "summary.json");
  summary.replace(summary.find("\"complete\": true"), 16, "\"complete\": false");
  { std::ofstream(fs::path(dir) / "summary.json") << summary; }
  auto html = core::report::renderStudyReport(dir, report::renderPlotPng);
  ASSERT_TRUE(html.isOk()) << html.status().message();
  ASSERT_TRUE(report::htmlToPdf(*html, dir + "/report.pdf").isOk());
  const std::string flat = squeeze(pdfText(dir + "/report.pdf"));
  EXPECT_NE(flat.find(squeeze("These results are incomplete")), std::string::npos);
  EXPECT_NE(flat.find(squeeze("pipeline.csv is missing")), std::string::npos);
}

TEST(HtmlToPdf, AnUnwritableFolderIsAnErrorNamingThePath) {
  auto st = report::htmlToPdf("<p>x</p>", "/nonexistent-folder/report.pdf");
  ASSERT_FALSE(st.isOk());
  EXPECT_NE(st.message().find("/nonexistent-folder/report.pdf"), std::string::npos) << st.message();
}

TEST(HtmlToPdf, AHeadingIsNeverLeftAtAPagesFootAwayFromItsContent) {
  // Sections of different lengths, so headings fall at every height of a page.
  std::string html;
  for (int s = 0; s < 30; ++s) {
    html += "<h2>Heading " + std::to_string(s) + " of the test</h2><p>Body" + std::to_string(s) + "start.</p>";
    for (int k = 0; k < 1 + (s * 7) % 11; ++k) html += "<p>Filler line to push the next heading down the page.</p>";
  }
  TempDir tmp;
  const std::string pdf = tmp.file("headings.pdf");
  ASSERT_TRUE(report::htmlToPdf(html, pdf).isOk());
  const std::string text = pdfText(pdf);
  ASSERT_FALSE(text.empty());
  // Each heading is on the same page as the first line of its body.
  std::vector<std::string> pages;
  for (std::size_t a = 0, b; a < text.size(); a = b + 1) {
    b = text.find('\f', a);
    if (b == std::string::npos) b = text.size();
    pages.push_back(squeeze(text.substr(a, b - a)));
  }
  EXPECT_GE(pages.size(), 3u);
  for (int s = 0; s < 30; ++s) {
    const std::string h = "Heading" + std::to_string(s) + "ofthetest", body = "Body" + std::to_string(s) + "start";
    int hp = -1, bp = -1;
    for (std::size_t p = 0; p < pages.size(); ++p) {
      if (pages[p].find(h) != std::string::npos) hp = static_cast<int>(p);
      if (pages[p].find(body) != std::string::npos) bp = static_cast<int>(p);
    }
    EXPECT_GE(hp, 0) << h;
    EXPECT_EQ(hp, bp) << "heading " << s << " is on page " << hp + 1 << ", its content on " << bp + 1;
  }
}
