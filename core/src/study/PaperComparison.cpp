#include "study/PaperComparison.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "study/PaperTables.hpp"

namespace loopscope::core::study {

extern const char* const kPaperReferenceJson;

namespace {
using namespace paper_detail;

json value(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

/// Our name of a detector in the paper's tables (Lowe -> Lowe3D, ...).
std::string ours(const std::string& paper) {
  const json& names = paperReference()["names"];
  return names.contains(paper) ? names[paper].get<std::string>() : paper;
}

/// Paired rows: the paper's value beside ours and the difference.
json cell(double paper, double oursValue) {
  return {{"paper", value(paper)},
          {"ours", value(oursValue)},
          {"difference", value(std::isfinite(paper) && std::isfinite(oursValue) ? oursValue - paper : NAN)}};
}

json named(const std::string& name, json c) {
  c["name"] = name;
  return c;
}

}  // namespace

const json& paperReference() {
  static const json j = json::parse(kPaperReferenceJson);
  return j;
}

double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<std::pair<double, double>> p;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) p.emplace_back(a[i], b[i]);
  if (p.size() < 3) return NAN;
  auto ranks = [&](bool first) {
    std::vector<std::size_t> idx(p.size());
    std::iota(idx.begin(), idx.end(), 0);
    auto key = [&](std::size_t i) { return first ? p[i].first : p[i].second; };
    std::sort(idx.begin(), idx.end(), [&](std::size_t x, std::size_t y) { return key(x) < key(y); });
    std::vector<double> r(p.size());
    for (std::size_t i = 0; i < idx.size();) {
      std::size_t j = i;
      while (j + 1 < idx.size() && key(idx[j + 1]) == key(idx[i])) ++j;
      for (std::size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * double(i + j) + 1.0;
      i = j + 1;
    }
    return r;
  };
  const auto ra = ranks(true), rb = ranks(false);
  const double ma = mean(ra), mb = mean(rb);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : NAN;
}

json comparePaper(const csv::Table& f, const csv::Table& rep, const csv::Table& pipe, const std::string& criterion) {
  const json& P = paperReference();
  const json& t4 = P["table_IV_percent_success_per_pair"];
  Inputs in{f, rep, pipe, {}, {}};
  for (const auto& [det, row] : t4["rows"].items()) in.detectors.push_back(ours(det));
  for (const auto& d : t4["columns"]) in.descriptors.push_back(d.get<std::string>());
  json out = {
      {"citation", P["citation"]}, {"criterion", criterion}, {"paperSuccessDefinition", P["success_definition"]}};

  // Table I: loop closures by section and category.
  {
    std::map<std::string, std::map<std::string, int>> count;
    std::map<std::string, bool> seen;
    for (std::size_t r = 0; r < f.rows.size(); ++r) {
      const std::string lc = f.at(r, "lc_id");
      if (seen[lc]) continue;
      seen[lc] = true;
      ++count[f.at(r, "section")][f.at(r, "category")];
      ++count["Total"][f.at(r, "category")];
    }
    json rows = json::array();
    for (const auto& [section, paper] : P["table_I_dataset_loop_closures"]["rows"].items()) {
      const auto& c = count[section];
      const auto get = [&](const char* k) { return c.count(k) ? c.at(k) : 0; };
      const int s = get("structured"), m = get("semi-structured"), u = get("unstructured");
      rows.push_back({{"name", section}, {"paper", paper}, {"ours", {s, m, u, s + m + u}}});
    }
    out["tableI"] = {{"columns", P["table_I_dataset_loop_closures"]["columns"]}, {"rows", rows}};
  }
  // Table III: detection time per submap.
  std::map<std::string, double> detectMs;
  {
    json rows = json::array();
    for (const auto& [det, paper] : P["table_III_detection_time_ms_per_submap"].items()) {
      const std::string d = ours(det);
      double ms = mean(values(rep, "reference_detect_ms", [&](std::size_t r) {
        return rep.at(r, "detector") == d && rep.at(r, "status") == "ok" && rep.at(r, "perturbation") == "rotation" &&
               num(rep.at(r, "rotation_deg")).value_or(1) == 0.0;
      }));
      if (!std::isfinite(ms)) {  // no repeatability: the loop closures' detection of two submaps
        ms =
            0.5 * mean(values(f, "detection_ms", [&](std::size_t r) { return f.at(r, "detector") == d && ran(f, r); }));
      }
      detectMs[d] = ms;
      json row = named(det, cell(paper.get<double>(), ms));
      row["ours_name"] = d;
      rows.push_back(row);
    }
    out["tableIII"] = rows;
  }
  // Table IV: percent success per pair, and the agreement figures.
  std::map<std::string, double> detSuccess, descSuccess;
  {
    json rows = json::array();
    std::vector<double> paperCells, ourCells, paperDet, ourDet;
    for (const auto& [det, paperRow] : t4["rows"].items()) {
      const std::string d = ours(det);
      json cells = json::array();
      for (std::size_t k = 0; k < in.descriptors.size(); ++k) {
        const std::string& desc = in.descriptors[k];
        const double o =
            percentSuccess(f, [&](std::size_t r) { return f.at(r, "detector") == d && f.at(r, "descriptor") == desc; });
        paperCells.push_back(paperRow[k].get<double>());
        ourCells.push_back(o);
        cells.push_back(cell(paperRow[k].get<double>(), o));
      }
      detSuccess[d] = percentSuccess(f, [&](std::size_t r) { return f.at(r, "detector") == d; });
      double paperMean = 0.0;
      for (const auto& x : paperRow) paperMean += x.get<double>() / double(paperRow.size());
      paperDet.push_back(paperMean);
      ourDet.push_back(detSuccess[d]);
      rows.push_back({{"name", det}, {"ours_name", d}, {"cells", cells}, {"mean", cell(paperMean, detSuccess[d])}});
    }
    std::vector<double> paperDesc, ourDesc;
    for (std::size_t k = 0; k < in.descriptors.size(); ++k) {
      const std::string& desc = in.descriptors[k];
      descSuccess[desc] = percentSuccess(f, [&](std::size_t r) { return f.at(r, "descriptor") == desc; });
      double m = 0.0;
      for (const auto& [det, paperRow] : t4["rows"].items()) m += paperRow[k].get<double>() / double(t4["rows"].size());
      paperDesc.push_back(m);
      ourDesc.push_back(descSuccess[desc]);
    }
    out["tableIV"] = {{"columns", t4["columns"]}, {"rows", rows}};
    out["agreement"] = {{"paperMeanSuccess", value(mean(paperCells))},
                        {"oursMeanSuccess", value(percentSuccess(f, [](std::size_t) { return true; }))},
                        {"spearmanDetectors", value(spearman(paperDet, ourDet))},
                        {"spearmanDescriptors", value(spearman(paperDesc, ourDesc))},
                        {"spearmanCells", value(spearman(paperCells, ourCells))},
                        {"criterion", criterion}};
    json desc = json::array();
    for (std::size_t k = 0; k < in.descriptors.size(); ++k)
      desc.push_back(named(in.descriptors[k], cell(paperDesc[k], ourDesc[k])));
    out["descriptorMeans"] = desc;
  }
  // Table V: per scene category, grouped by descriptor (6 rows, as the paper).
  {
    const char* cats[] = {"structured", "semi-structured", "unstructured"};
    json rows = json::array();
    for (const auto& item : P["table_V_percent_success_per_scene"]["rows"].items()) {
      const std::string desc = item.key();  // a named copy: lambdas may not capture structured bindings (C++17)
      const json& paperRow = item.value();
      json cells = json::array();
      for (std::size_t k = 0; k < 3; ++k) {
        cells.push_back(cell(paperRow[k].get<double>(), percentSuccess(f, [&](std::size_t r) {
                               return f.at(r, "descriptor") == desc && f.at(r, "category") == cats[k];
                             })));
      }
      cells.push_back(cell(paperRow[3].get<double>(), descSuccess[desc]));
      rows.push_back({{"name", desc}, {"cells", cells}});
    }
    out["tableV"] = {{"columns", P["table_V_percent_success_per_scene"]["columns"]}, {"rows", rows}};
  }
  // Table VI: feature processing time per pair, by descriptor.
  {
    const char* cols[] = {"extraction_ms", "matching_ms", "coarse_ms", "fine_ms", "total_ms"};
    json rows = json::array();
    for (const auto& [desc, paperRow] : P["table_VI_feature_time_ms"]["rows"].items()) {
      json cells = json::array();
      for (std::size_t k = 0; k < 5; ++k) {
        cells.push_back(cell(paperRow[k].get<double>(), mean(values(f, cols[k], [&, d = desc](std::size_t r) {
                               return f.at(r, "descriptor") == d && ran(f, r);
                             }))));
      }
      rows.push_back({{"name", desc}, {"cells", cells}});
    }
    out["tableVI"] = {{"columns", P["table_VI_feature_time_ms"]["columns"]}, {"rows", rows}};
  }
  out["conclusions"] = judgeConclusions(in, detSuccess, descSuccess, detectMs);
  return out;
}

}  // namespace loopscope::core::study
