// The study report's timing, repeatability, error and consistency sections.
#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <tuple>

#include "report/ReportData.hpp"

namespace loopscope::core::report {

namespace {

std::string meanCell(const std::vector<double>& v, const char* f = "%.1f") {
  return fmt(stats(v).mean, f);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size() - 1) + 0.5))];
}

PlotSpec consistencyPlot(const std::vector<std::string>& groups, const std::vector<std::vector<double>>& bars) {
  PlotSpec plot;
  plot.xCategories = groups;
  plot.yLabel = "mean cell error (m)";
  const char* names[] = {"initial", "after coarse", "after fine"};
  for (std::size_t k = 0; k < bars.size(); ++k) {
    PlotSeries s;
    s.name = names[k];
    s.kind = PlotSeries::Kind::Bars;
    for (std::size_t g = 0; g < groups.size(); ++g) s.x.push_back(double(g)), s.y.push_back(bars[k][g]);
    plot.series.push_back(std::move(s));
  }
  return plot;
}

}  // namespace

std::string detectorTimeSection(const Data& d) {
  std::vector<std::vector<std::string>> rows;
  const csv::Table& rep = d.repeatability;
  for (const auto& det : d.detectors) {
    std::map<std::string, double> perSubmap;
    std::vector<double> perturbed;
    for (std::size_t r = 0; r < rep.rows.size(); ++r) {
      if (rep.at(r, "detector") != det || rep.at(r, "status") != "ok") continue;
      if (auto v = number(rep.at(r, "reference_detect_ms"))) perSubmap.emplace(rep.at(r, "submap"), *v);
      if (auto v = number(rep.at(r, "detect_ms"))) perturbed.push_back(*v);
    }
    std::vector<double> ref;
    for (const auto& [s, v] : perSubmap) ref.push_back(v);
    const Stats s = stats(ref);
    const std::vector<double> extraction = column(d.features, "extraction_ms", [&](std::size_t r) {
      return d.features.at(r, "detector") == det && ran(d.features, r);
    });
    rows.push_back(
        {escape(det), fmt(s.mean), fmt(s.sd), std::to_string(s.n), meanCell(perturbed), meanCell(extraction)});
  }
  boldBest(rows, {1, 4, 5}, true);
  // A new PDF page: otherwise the table's header row lands alone at the foot of page 1.
  return "<div style=\"page-break-before: always\"></div>\n" +
         section("detector-time", "Detector time (fastest in bold)",
                 "<p>Normals + detection per submap (repeatability runs), and the feature evaluation's mean "
                 "extraction time per pair (normals, detection and description of both submaps; normals and "
                 "keypoints are computed once per loop closure and detector and counted in every pair).</p>\n" +
                     table({"detector", "detection ms (mean)", "sd", "n", "on perturbed copies ms",
                            "extraction ms per pair"},
                           rows));
}

std::string featureTimeSection(const Data& d) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& det : d.detectors) {
    for (const auto& desc : d.descriptors) {
      auto keep = [&](std::size_t r) {
        return d.features.at(r, "detector") == det && d.features.at(r, "descriptor") == desc && ran(d.features, r);
      };
      std::vector<std::string> row{escape(det), escape(desc)};
      for (const char* c : {"extraction_ms", "matching_ms", "coarse_ms", "fine_ms", "total_ms"}) {
        row.push_back(meanCell(column(d.features, c, keep)));
      }
      rows.push_back(row);
    }
  }
  boldBest(rows, {2, 3, 4, 6}, true);  // FA is 0 unless featuresRunFine
  return section(
      "feature-time", "Feature processing time (mean ms per loop closure, fastest in bold)",
      table({"detector", "descriptor", "extraction", "matching", "CA (coarse)", "FA (fine)", "total"}, rows));
}

std::string repeatabilitySection(const Data& d) {
  const csv::Table& rep = d.repeatability;
  if (rep.rows.empty()) {
    return section("repeatability", "Keypoint repeatability", "<p class=\"warn\">No repeatability results.</p>\n");
  }
  std::string body;
  std::vector<std::vector<std::string>> rows;
  for (const char* kind : {"rotation", "noise"}) {
    const std::string xCol = std::string(kind) == "rotation" ? "rotation_deg" : "noise_sigma_m";
    PlotSpec plot;
    plot.yLabel = "relative repeatability r";
    for (const auto& det : d.detectors) {
      std::map<double, std::vector<double>> byStep;
      for (std::size_t r = 0; r < rep.rows.size(); ++r) {
        if (rep.at(r, "detector") != det || rep.at(r, "perturbation") != kind) continue;
        auto x = number(rep.at(r, xCol));
        auto y = number(rep.at(r, "r"));
        if (x && y) byStep[*x].push_back(*y);
      }
      if (byStep.empty()) continue;
      PlotSeries s;
      s.name = det;
      std::vector<double> all;
      for (const auto& [x, ys] : byStep) {
        const Stats st = stats(ys);
        s.x.push_back(x);
        s.y.push_back(st.mean);
        s.lower.push_back(st.mean - st.ci95());
        s.upper.push_back(st.mean + st.ci95());
        all.insert(all.end(), ys.begin(), ys.end());
      }
      rows.push_back({escape(det), kind, fmt(stats(all).mean, "%.3f"), std::to_string(byStep.begin()->second.size())});
      plot.series.push_back(std::move(s));
    }
    const bool rotation = std::string(kind) == "rotation";
    plot.xLabel = rotation ? "rotation about the vertical (deg)" : "Gaussian noise sigma (m)";
    plot.heightPx = 380;
    body += figure(d, plot,
                   rotation ? "Repeatability vs rotation about the vertical (mean over submaps, 95% band)"
                            : "Repeatability vs Gaussian noise (mean over submaps, 95% band)");
  }
  body += table({"detector", "sweep", "mean r", "submaps"}, rows);
  return section("repeatability", "Keypoint repeatability", body);
}

std::string issErrorSection(const Data& d) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& desc : d.descriptors) {
    for (const auto& cat : d.categories) {
      auto pair = [&](std::size_t r) {
        return d.features.at(r, "detector") == "ISS" && d.features.at(r, "descriptor") == desc &&
               d.features.at(r, "category") == cat;
      };
      auto good = [&](std::size_t r) { return pair(r) && d.features.at(r, "success") == "1"; };
      const auto recall = column(d.features, "recall", [&](std::size_t r) { return pair(r) && ran(d.features, r); });
      if (recall.empty()) continue;
      rows.push_back({escape(desc), escape(cat), meanCell(column(d.features, "coarse_rot_vs_truth_deg", good), "%.3f"),
                      meanCell(column(d.features, "coarse_trans_vs_truth_m", good), "%.3f"),
                      meanCell(column(d.features, "coarse_rot_vs_prior_deg", good), "%.3f"),
                      meanCell(column(d.features, "coarse_trans_vs_prior_m", good), "%.3f"), meanCell(recall, "%.3f"),
                      std::to_string(recall.size())});
    }
  }
  std::string figures;
  if (!rows.empty()) {
    const std::pair<const char*, const char*> what[] = {{"coarse_rot_vs_truth_deg", "rotation error vs truth (deg)"},
                                                        {"coarse_trans_vs_truth_m", "translation error vs truth (m)"},
                                                        {"recall", "recall"}};
    for (const auto& [col, label] : what) {
      PlotSpec plot;
      plot.xCategories = d.categories;
      plot.yLabel = label;
      plot.heightPx = 300;
      for (const auto& desc : d.descriptors) {
        PlotSeries s;
        s.name = "ISS + " + desc;
        s.kind = PlotSeries::Kind::Bars;
        for (std::size_t c = 0; c < d.categories.size(); ++c) {
          const std::string col_ = col;
          auto keep = [&](std::size_t r) {
            return d.features.at(r, "detector") == "ISS" && d.features.at(r, "descriptor") == desc &&
                   d.features.at(r, "category") == d.categories[c] &&
                   (col_ == "recall" ? ran(d.features, r) : d.features.at(r, "success") == "1");
          };
          s.x.push_back(double(c));
          s.y.push_back(stats(column(d.features, col, keep)).mean);
        }
        plot.series.push_back(std::move(s));
      }
      figures += figure(d, plot,
                        std::string("ISS keypoints: mean ") + label + " by scene category" +
                            (std::string(col) == "recall" ? "" : " (successful coarse alignments)"));
    }
  }
  const std::string body =
      rows.empty() ? "<p class=\"warn\">No ISS rows in these results.</p>\n"
                   : "<p>Errors over successful coarse alignments; recall over every run.</p>\n" +
                         table({"descriptor", "category", "rotation vs truth (deg)", "translation vs truth (m)",
                                "rotation vs prior (deg)", "translation vs prior (m)", "recall", "runs"},
                               rows) +
                         figures;
  return section("iss-errors", "ISS keypoints: rotation / translation error and recall by scene category", body);
}

std::string consistencySection(const Data& d) {
  const csv::Table& p = d.pipeline;
  if (p.rows.empty())
    return section("consistency", "Self-consistency error", "<p class=\"warn\">No pipeline results.</p>\n");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> groups;
  std::vector<std::vector<double>> bars(3);
  const char* stages[] = {"initial_mean_m", "coarse_mean_m", "fine_mean_m"};
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    groups.push_back(p.at(r, "lc_id"));
    std::vector<std::string> row{escape(p.at(r, "lc_id")), escape(p.at(r, "category")), escape(p.at(r, "status"))};
    for (int s = 0; s < 3; ++s) {
      auto v = number(p.at(r, stages[s]));
      bars[static_cast<std::size_t>(s)].push_back(v ? *v : NAN);
      row.push_back(v ? fmt(*v, "%.4f") : fmt(NAN));
    }
    rows.push_back(row);
  }
  std::vector<std::string> mean{"<b>mean</b>", "", ""};
  for (const char* s : stages) mean.push_back(meanCell(column(p, s, [](std::size_t) { return true; }), "%.4f"));
  rows.push_back(mean);
  const std::string pair = p.at(0, "detector") + " + " + p.at(0, "descriptor");
  return section(
      "consistency", "Self-consistency error before / after coarse / after fine alignment (" + pair + ")",
      figure(d, consistencyPlot(groups, bars),
             "Mean cell self-consistency error per loop closure: initial (navigation prior), after coarse, "
             "after fine alignment") +
          table({"loop closure", "category", "status", "initial (m)", "after coarse (m)", "after fine (m)"}, rows) +
          "<p>Per-cell maps: <code>cells/&lt;loop closure&gt;.csv</code>.</p>\n");
}

std::string groundTruthSection(const Data& d) {
  auto good = [&](std::size_t r) { return d.features.at(r, "success") == "1"; };
  const auto trans = column(d.features, "coarse_trans_vs_truth_m", good);
  const auto rot = column(d.features, "coarse_rot_vs_truth_deg", good);
  std::set<std::string> seen;
  std::vector<double> prior;
  for (std::size_t r = 0; r < d.features.rows.size(); ++r) {
    if (!seen.insert(d.features.at(r, "lc_id")).second) continue;
    if (auto v = number(d.features.at(r, "prior_trans_vs_truth_m"))) prior.push_back(*v);
  }
  if (trans.empty() && prior.empty()) {
    return section("gt-errors", "Ground-truth error distributions",
                   "<p class=\"warn\">No ground-truth errors (no truth, or no successful alignment).</p>\n");
  }
  std::vector<std::vector<std::string>> rows;
  auto addRow = [&](const char* name, const std::vector<double>& v) {
    rows.push_back({name, std::to_string(v.size()), fmt(stats(v).mean, "%.4f"), fmt(quantile(v, 0.5), "%.4f"),
                    fmt(quantile(v, 0.9), "%.4f"),
                    fmt(v.empty() ? NAN : *std::max_element(v.begin(), v.end()), "%.4f")});
  };
  addRow("coarse translation vs truth (m)", trans);
  addRow("coarse rotation vs truth (deg)", rot);
  addRow("navigation prior translation vs truth (m)", prior);
  // Two statements: figure numbers follow the page order.
  std::string body = figure(d, histogramPlot("", "coarse translation error vs truth (m)", trans),
                            "Distribution of the coarse translation error vs ground truth (successful alignments)");
  body += figure(d, histogramPlot("", "coarse rotation error vs truth (deg)", rot),
                 "Distribution of the coarse rotation error vs ground truth (successful alignments)");
  return section("gt-errors", "Ground-truth error distributions (successful coarse alignments, all pairs)",
                 body + table({"quantity", "n", "mean", "median", "90th percentile", "max"}, rows));
}

}  // namespace loopscope::core::report

namespace loopscope::core::report {

namespace {

csv::Table readCsv(const Data& d, const std::string& folder, const std::string& lc) {
  std::ifstream in(std::filesystem::path(d.resultsDir) / folder / (lc + ".csv"), std::ios::binary);
  return csv::parse(std::string(std::istreambuf_iterator<char>(in), {}));
}

/// The pipeline-pair points of one loop closure, top-down: target grey, source after alignment.
PlotSpec pointsPlot(const csv::Table& pts) {
  std::vector<double> xy[4];  // target x, y; source x, y
  for (std::size_t r = 0; r < pts.rows.size(); ++r) {
    const std::string& cloud = pts.at(r, "cloud");
    auto x = number(pts.at(r, "x_m")), y = number(pts.at(r, "y_m"));
    if (!x || !y || (cloud != "target" && cloud != "source")) continue;
    const int k = cloud == "target" ? 0 : 2;
    xy[k].push_back(*x), xy[k + 1].push_back(*y);
  }
  return topDownPlot(xy[0], xy[1], "target submap", xy[2], xy[3], "source submap, aligned");
}

/// Overlap cells after fine alignment as a heat map of their self-consistency error.
PlotSpec cellsPlot(const csv::Table& cells) {
  PlotSpec plot = topDownAxes(600, 480);
  PlotSeries s;
  s.kind = PlotSeries::Kind::Cells;
  s.valueLabel = "self-consistency error (m)";
  for (std::size_t r = 0; r < cells.rows.size(); ++r) {
    if (cells.at(r, "stage") != "fine") continue;
    auto x = number(cells.at(r, "x_m")), y = number(cells.at(r, "y_m")), e = number(cells.at(r, "error_m"));
    if (x && y && e) s.x.push_back(*x), s.y.push_back(*y), s.values.push_back(*e);
  }
  // The scale tops at the 95th percentile: one wild cell does not wash out the rest.
  std::vector<double> sorted = s.values;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty()) s.valueMax = sorted[static_cast<std::size_t>(0.95 * double(sorted.size() - 1))];
  if (!s.x.empty()) plot.series.push_back(std::move(s));
  return plot;
}

}  // namespace

// Top-down pictures of one aligned loop closure from the results alone (topdown/<lc>.csv and
// cells/<lc>.csv of the full-pipeline pair): the loop closure with a successful coarse
// alignment and the most overlap cells after fine alignment (ties: the first).
std::string topDownSection(const Data& d) {
  const csv::Table& p = d.pipeline;
  std::string best;
  double most = -1.0;
  for (std::size_t r = 0; r < p.rows.size(); ++r) {
    auto n = number(p.at(r, "fine_cells"));
    if (p.at(r, "success") == "1" && n && *n > most) most = *n, best = p.at(r, "lc_id");
  }
  const std::string title = "Top-down view of one aligned loop closure";
  if (best.empty()) {
    return section("top-down", title, "<p class=\"warn\">No successfully aligned loop closure in these results.</p>\n");
  }
  const std::string pair = p.at(0, "detector") + " + " + p.at(0, "descriptor");
  const csv::Table pts = readCsv(d, "topdown", best), cells = readCsv(d, "cells", best);
  std::string body;
  if (pts.rows.empty())
    body += "<p class=\"warn\">topdown/" + escape(best) + ".csv is missing or empty.</p>\n";
  else
    body += figure(d, pointsPlot(pts),
                   "Top-down view of loop closure " + best + " aligned by the full pipeline (" + pair +
                       ", fine alignment): target grey, source orange");
  if (cells.rows.empty())
    body += "<p class=\"warn\">cells/" + escape(best) + ".csv is missing or empty.</p>\n";
  else
    body += figure(
        d, cellsPlot(cells),
        "Self-consistency error per overlap cell of loop closure " + best + " after fine alignment (" + pair +
            "); the colour scale tops at the 95th percentile, cells above it take its top colour, blank: no overlap");
  return section("top-down", title, body);
}

}  // namespace loopscope::core::report
