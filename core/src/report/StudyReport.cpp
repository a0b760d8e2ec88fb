#include "loopscope/core/report/StudyReport.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "base/JsonUtil.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "report/ReportData.hpp"

namespace loopscope::core::report {

using namespace report;
namespace fs = std::filesystem;

namespace {

std::string studySection(const Data& d) {
  const json& s = d.summary;
  auto get = [&](const char* k) {
    if (!s.contains(k)) return std::string("?");
    return s[k].is_string() ? s[k].get<std::string>() : s[k].dump();
  };
  std::vector<std::vector<std::string>> rows = {
      {"dataset", escape(s.value("/dataset/name"_json_pointer, std::string("?")))},
      {"dataset checksum (SHA-256)",
       "<code>" + escape(s.value("/dataset/checksum"_json_pointer, std::string("?"))) + "</code>"},
      {"feature profile", escape(s.value("profile", std::string("?")))},
      {"resolution (m)", fmt(s.value("resolutionM", NAN), "%.4g")},
      {"pairs", escape(s.contains("counts") ? s["counts"].value("pairs", json()).dump() : "?")},
      {"loop closures done", escape(s.contains("counts") ? s["counts"].value("loopClosuresDone", json()).dump() : "?")},
      {"wall time (s), all runs", fmt(s.value("wallSecondsAllRuns", s.value("wallSeconds", NAN)))},
      {"shard", escape(get("shard"))}};
  if (s.contains("alignment") && s["alignment"].is_object() && !s["alignment"].empty()) {
    const json& a = s["alignment"];
    rows.push_back({"coarse noise bound (m)", fmt(a.value("coarseNoiseBoundM", NAN), "%.3f")});
    rows.push_back({"success criterion",
                    escape(a.value("successCriterion", "inliers >= " + a.value("coarseMinInliers", json()).dump()))});
    rows.push_back({"fine alignment", escape(a.value("fineMethod", std::string("?"))) + ", " +
                                          a.value("fineMaxIterations", json()).dump() + " iterations, pairs within " +
                                          fmt(a.value("fineMaxCorrespondenceDistanceM", NAN), "%.2f") +
                                          " m (at most a tenth of each target's bounding-box diagonal)"});
  }
  if (const auto off = s.value("/dataset/originOffsetM"_json_pointer, json()); off.is_array() && off.size() == 3) {
    rows.push_back({"coordinates", "stored relative to the survey origin (" + fmt(off[0].get<double>(), "%.3f") + ", " +
                                       fmt(off[1].get<double>(), "%.3f") + ", " + fmt(off[2].get<double>(), "%.3f") +
                                       ") m: add it for the original frame (docs/import.md)"});
  }
  if (s.contains("software")) {
    std::string v;
    for (const auto& [k, x] : s["software"].items())
      v += (v.empty() ? "" : "; ") + escape(k + " " + x.get<std::string>());
    rows.push_back({"software", v});
  }
  return section("study", "Study", table({"setting", "value"}, rows));
}

std::string missingSection(const Data& d) {
  if (d.notes.empty()) return section("missing", "Completeness", "<p>Results complete.</p>\n");
  std::string s = "<p class=\"warn\">These results are incomplete:</p>\n<ul>\n";
  for (const auto& n : d.notes) s += "<li>" + escape(n) + "</li>\n";
  return section("missing", "Completeness", s + "</ul>\n");
}

std::string datasetSection(const Data& d) {
  std::map<std::string, std::map<std::string, int>> count;
  std::set<std::string> seen;
  std::vector<std::string> sections;
  for (std::size_t r = 0; r < d.features.rows.size(); ++r) {
    const std::string lc = d.features.at(r, "lc_id"), sec = d.features.at(r, "section");
    if (!seen.insert(lc).second) continue;
    if (!count.count(sec)) sections.push_back(sec);
    ++count[sec][d.features.at(r, "category")];
  }
  std::vector<std::string> head{"section"};
  head.insert(head.end(), d.categories.begin(), d.categories.end());
  head.push_back("total");
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, int> totals;
  for (const auto& sec : sections) {
    std::vector<std::string> row{escape(sec)};
    int t = 0;
    for (const auto& c : d.categories)
      row.push_back(std::to_string(count[sec][c])), t += count[sec][c], totals[c] += count[sec][c];
    row.push_back(std::to_string(t));
    rows.push_back(row);
  }
  std::vector<std::string> total{"<b>all</b>"};
  int all = 0;
  for (const auto& c : d.categories) total.push_back(std::to_string(totals[c])), all += totals[c];
  total.push_back(std::to_string(all));
  rows.push_back(total);
  return section("dataset-summary", "Dataset: loop closures by section and scene category", table(head, rows));
}

std::string successGrid(const Data& d) {
  std::vector<std::vector<double>> pct;
  double best = -1.0;
  for (const auto& det : d.detectors) {
    pct.emplace_back();
    for (const auto& desc : d.descriptors) {
      pct.back().push_back(percentSuccess(d, [&](std::size_t r) {
        return d.features.at(r, "detector") == det && d.features.at(r, "descriptor") == desc;
      }));
      if (std::isfinite(pct.back().back())) best = std::max(best, pct.back().back());
    }
  }
  std::vector<std::string> head{"detector \\ descriptor"};
  head.insert(head.end(), d.descriptors.begin(), d.descriptors.end());
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 0; i < d.detectors.size(); ++i) {
    std::vector<std::string> row{escape(d.detectors[i])};
    for (double p : pct[i]) {
      row.push_back(std::isfinite(p) && p == best ? "<td class=\"best\"><b>" + fmt(p) + "</b></td>" : fmt(p));
    }
    rows.push_back(row);
  }
  return section(
      "success-grid", "Percent success per detector x descriptor pair",
      "<p>Success: coarse alignment did not report &ldquo;feature matching failed&rdquo;. "
      "&ndash;: the pair never ran (colour method on geometry-only data, or load failure). Best in bold.</p>\n" +
          table(head, rows));
}

std::string successByCategory(const Data& d) {
  std::vector<std::string> head{"detector", "descriptor"};
  head.insert(head.end(), d.categories.begin(), d.categories.end());
  head.push_back("all");
  std::vector<std::vector<std::string>> rows;
  for (const auto& det : d.detectors) {
    for (const auto& desc : d.descriptors) {
      auto pair = [&](std::size_t r) {
        return d.features.at(r, "detector") == det && d.features.at(r, "descriptor") == desc;
      };
      std::vector<std::string> row{escape(det), escape(desc)};
      for (const auto& c : d.categories) {
        row.push_back(
            fmt(percentSuccess(d, [&](std::size_t r) { return pair(r) && d.features.at(r, "category") == c; })));
      }
      row.push_back(fmt(percentSuccess(d, pair)));
      rows.push_back(row);
    }
  }
  std::vector<std::size_t> cols;
  for (std::size_t c = 2; c < head.size(); ++c) cols.push_back(c);
  boldBest(rows, cols, false);
  return section("success-category", "Appendix: percent success per pair and scene category (best per column in bold)",
                 table(head, rows));
}

const char* const kStyle =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
    "table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;padding:3px 8px;"
    "text-align:right}th{background:#eee}.label{text-align:left}.best{background:#e6f4e6}"
    ".warn{color:#a00;font-weight:bold}section{margin-bottom:2em}";

/// A table of the results folder. Missing is a note (a partial study reports what it has); a
/// file that is there but is not the study's table (damaged, or another program's) is an error,
/// not a report of nothing.
Result<csv::Table> readTable(const std::string& dir, const char* name, std::vector<std::string>& notes,
                             std::initializer_list<const char*> required) {
  const std::string path = (fs::path(dir) / name).string();
  auto text = readWholeFile(path);
  if (!text) {
    notes.push_back(std::string(name) + " is missing");
    return csv::Table{};
  }
  csv::Table t = csv::parse(*text);
  std::string lacking;
  for (const char* column : required)
    if (t.column(column) < 0) lacking += (lacking.empty() ? "" : ", ") + std::string(column);
  if (!lacking.empty() && !text->empty())
    return makeError(ErrorCode::InvalidInput, path + ": not a study table (no column " + lacking +
                                                  "); the file is damaged: run the same `loopscope-batch study` "
                                                  "again, it rebuilds the tables from its parts");
  if (t.rows.empty()) notes.push_back(std::string(name) + " has no rows");
  return t;
}

}  // namespace

Result<std::string> renderStudyReport(const std::string& dir, const PlotRenderer& renderer) {
  return json_util::guardJson(dir, [&]() -> Result<std::string> {
    Data d;
    d.renderer = renderer;
    d.resultsDir = dir;
    auto summaryText = readWholeFile((fs::path(dir) / "summary.json").string());
    auto featuresText = readWholeFile((fs::path(dir) / "features.csv").string());
    if (!summaryText && !featuresText) {
      return makeError(ErrorCode::NotFound, dir +
                                                " is not a study results folder (no summary.json or features.csv); "
                                                "run `loopscope-batch study` first");
    }
    if (summaryText) {
      try {
        d.summary = json::parse(*summaryText);
      } catch (const std::exception& e) {
        d.notes.push_back(std::string("summary.json is not JSON: ") + e.what());
      }
    } else {
      d.notes.push_back("summary.json is missing");
    }
    if (!d.summary.is_object()) d.summary = json::object();
    auto features = readTable(dir, "features.csv", d.notes, {"lc_id", "detector", "descriptor", "success"});
    if (!features) return features.status();
    d.features = std::move(features).value();
    const json cfg = d.summary.value("config", json::object());
    std::vector<std::string> pipeNotes;
    auto pipeline = readTable(dir, "pipeline.csv", pipeNotes, {"lc_id", "success"});
    if (!pipeline) return pipeline.status();
    d.pipeline = std::move(pipeline).value();
    if (!cfg.contains("pipeline") || cfg["pipeline"].value("enabled", true)) {
      d.notes.insert(d.notes.end(), pipeNotes.begin(), pipeNotes.end());
    }
    std::vector<std::string> repNotes;
    auto repeatability = readTable(dir, "repeatability.csv", repNotes, {"submap", "detector", "repeatable"});
    if (!repeatability) return repeatability.status();
    d.repeatability = std::move(repeatability).value();
    const bool repWanted = !cfg.contains("repeatability") || cfg["repeatability"].value("enabled", true);
    if (repWanted) d.notes.insert(d.notes.end(), repNotes.begin(), repNotes.end());
    d.detectors = listOr(cfg.value("detectors", json()), d.features, "detector");
    d.descriptors = listOr(cfg.value("descriptors", json()), d.features, "descriptor");
    d.categories = listOr(json(), d.features, "category");
    std::sort(d.categories.begin(), d.categories.end());
    if (d.summary.contains("missing")) {
      for (const auto& id : d.summary["missing"].value("loopClosures", json::array()))
        d.notes.push_back("loop closure " + id.get<std::string>() + " has no results yet");
      for (const auto& id : d.summary["missing"].value("submaps", json::array()))
        d.notes.push_back("submap " + id.get<std::string>() + " has no repeatability results yet");
    }
    for (const auto& f : d.summary.value("loadFailed", json::array()))
      d.notes.push_back("failed to load: " + f.get<std::string>());
    if (d.summary.contains("complete") && !d.summary["complete"].get<bool>() && d.notes.empty()) {
      d.notes.push_back("summary.json marks the study incomplete");
    }

    std::string html =
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        "<title>loopscope study report</title><style>" +
        std::string(kStyle) + "</style></head><body>\n<h1>Loop-closure evaluation study</h1>\n";
    // One after the other: figures are numbered as they are made, and the operands of `+` would
    // be evaluated in an unspecified order.
    for (auto* part : {&studySection, &missingSection, &datasetSection, &detectorTimeSection, &successGrid,
                       &paperSection, &sensitivitySection, &featureTimeSection, &repeatabilitySection, &issErrorSection,
                       &consistencySection, &topDownSection, &groundTruthSection, &successByCategory}) {
      html += (*part)(d);
    }
    return html + "</body></html>\n";
  });
}

Result<std::string> writeStudyReport(const std::string& resultsDir, const std::string& outPath,
                                     const PlotRenderer& renderer) {
  auto html = renderStudyReport(resultsDir, renderer);
  if (!html) return html.status();
  const std::string path = outPath.empty() ? (fs::path(resultsDir) / "report.html").string() : outPath;
  if (Status st = writeFileAtomically(path, *html); !st) return st;
  return path;
}

}  // namespace loopscope::core::report
