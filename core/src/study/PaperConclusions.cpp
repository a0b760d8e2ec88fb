// The paper's stated conclusions judged on our numbers (part of the comparison in
// PaperComparison.cpp).
#include "study/PaperComparison.hpp"
#include "study/PaperTables.hpp"

namespace loopscope::core::study::paper_detail {
namespace {

/// Names ordered by `score` (highest first, NaN last).
std::vector<std::string> ranked(const std::map<std::string, double>& score) {
  std::vector<std::string> names;
  for (const auto& [k, v] : score)
    if (std::isfinite(v)) names.push_back(k);
  std::sort(names.begin(), names.end(), [&](const auto& a, const auto& b) { return score.at(a) > score.at(b); });
  return names;
}

std::string listed(const std::vector<std::string>& names, const std::map<std::string, double>& score,
                   const char* unit) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n + " " + fmt(score.at(n)) + unit;
  return s;
}

json verdict(const std::string& text, int holds, const std::string& evidence) {
  static const char* const kWords[] = {"cannot be tested here", "does not hold", "holds"};
  return {{"text", text}, {"verdict", kWords[std::clamp(holds, -1, 1) + 1]}, {"evidence", evidence}};
}

std::map<std::string, double> byDetector(const Inputs& in, const std::function<double(const std::string&)>& fn) {
  std::map<std::string, double> m;
  for (const auto& d : in.detectors) m[d] = fn(d);
  return m;
}

/// Mean repeatability r per detector over the rows of one perturbation kind (0 excluded).
std::map<std::string, double> repeatability(const Inputs& in, const std::string& kind, bool spread) {
  return byDetector(in, [&](const std::string& det) -> double {
    std::map<std::string, std::vector<double>> perLevel;
    for (std::size_t r = 0; r < in.rep.rows.size(); ++r) {
      if (in.rep.at(r, "detector") != det || in.rep.at(r, "perturbation") != kind || in.rep.at(r, "status") != "ok")
        continue;
      const std::string level = in.rep.at(r, kind == "rotation" ? "rotation_deg" : "noise_sigma_m");
      if (num(level).value_or(0.0) == 0.0) continue;
      if (auto x = num(in.rep.at(r, "r"))) perLevel[level].push_back(*x);
    }
    std::vector<double> means;
    for (const auto& [level, v] : perLevel) means.push_back(mean(v));
    if (!spread) return mean(means);
    if (means.size() < 2) return double(NAN);
    const double m = mean(means);
    double ss = 0.0;
    for (double x : means) ss += (x - m) * (x - m);
    return std::sqrt(ss / double(means.size() - 1));
  });
}

}  // namespace

json judgeConclusions(const Inputs& in, const std::map<std::string, double>& detSuccess,
                      const std::map<std::string, double>& descSuccess, const std::map<std::string, double>& detectMs) {
  const json& stated = paperReference()["stated_conclusions"];
  const csv::Table& f = in.f;
  std::vector<json> out;
  auto text = [&](std::size_t i) { return i < stated.size() ? stated[i].get<std::string>() : std::string(); };
  auto isOne = [](const std::vector<std::string>& r, std::size_t k, const std::string& name) {
    return r.size() > k && r[k] == name;
  };
  // 1. Repeatability under rotation.
  {
    const auto rot = repeatability(in, "rotation", false), sd = repeatability(in, "rotation", true);
    const auto order = ranked(rot);
    if (order.empty()) {
      out.push_back(verdict(text(0), -1, "no rotation repeatability rows"));
    } else {
      const bool top = isOne(order, 0, "ISS");
      out.push_back(verdict(text(0), top ? 1 : 0,
                            "mean r over rotations: " + listed(order, rot, "") + "; ISS spread " +
                                fmt(sd.count("ISS") ? sd.at("ISS") : NAN, "%.3f")));
    }
  }
  // 2. Robustness to noise.
  {
    const auto noise = repeatability(in, "noise", false);
    const auto order = ranked(noise);
    if (order.empty()) {
      out.push_back(verdict(text(1), -1, "no noise repeatability rows"));
    } else {
      const bool holds = isOne(order, 0, "Curvature3D") && order.back() == "Harris6D";
      out.push_back(verdict(text(1), holds ? 1 : 0, "mean r over noise levels: " + listed(order, noise, "")));
    }
  }
  // 3. Most versatile keypoints across descriptors: the two best detector means.
  {
    const auto order = ranked(detSuccess);
    const bool holds = order.size() >= 2 &&
                       ((order[0] == "ISS" && order[1] == "SIFT3D") || (order[0] == "SIFT3D" && order[1] == "ISS"));
    out.push_back(verdict(text(2), order.empty() ? -1 : (holds ? 1 : 0),
                          "mean success over descriptors: " + listed(order, detSuccess, " %")));
  }
  // 4. Detection time: SIFT slowest, SUSAN and Curvature fastest.
  {
    const auto order = ranked(detectMs);  // slowest first
    const bool holds = order.size() >= 3 && order.front() == "SIFT3D" &&
                       std::count(order.end() - 2, order.end(), "SUSAN3D") == 1 &&
                       std::count(order.end() - 2, order.end(), "Curvature3D") == 1;
    out.push_back(verdict(text(3), order.empty() ? -1 : (holds ? 1 : 0),
                          "detection ms per submap, slowest first: " + listed(order, detectMs, " ms")));
  }
  // 5. USC highest success, 3DSC lowest, unstructured lower.
  {
    const auto order = ranked(descSuccess);
    auto inCat = [&](const std::string& cat) {
      return percentSuccess(f, [&](std::size_t r) { return f.at(r, "category") == cat; });
    };
    const double u = inCat("unstructured"), s = inCat("structured"), m = inCat("semi-structured");
    const bool holds = !order.empty() && order.front() == "USC" && order.back() == "3DSC" && u < s && u < m;
    out.push_back(verdict(text(4), order.empty() ? -1 : (holds ? 1 : 0),
                          "mean success over detectors: " + listed(order, descSuccess, " %") +
                              "; by scene: " + "structured " + fmt(s) + " %, semi-structured " + fmt(m) +
                              " %, unstructured " + fmt(u) + " %"));
  }
  // 6. Recall and coarse accuracy per descriptor (accuracy against the ground truth, successes).
  {
    std::map<std::string, double> recall, error;
    for (const auto& d : in.descriptors) {
      recall[d] = mean(values(f, "recall", [&](std::size_t r) { return f.at(r, "descriptor") == d && ran(f, r); }));
      error[d] = -median(values(f, "coarse_trans_vs_truth_m", [&](std::size_t r) {
        return f.at(r, "descriptor") == d && f.at(r, "success") == "1";
      }));
    }
    const auto byRecall = ranked(recall), byAccuracy = ranked(error);
    std::map<std::string, double> shown;
    for (const auto& [k, v] : error) shown[k] = -v;
    if (byAccuracy.empty()) {
      out.push_back(
          verdict(text(5), -1, "no successful run with a ground truth; recall: " + listed(byRecall, recall, "")));
    } else {
      const bool holds = !byRecall.empty() && byRecall.back() == "3DSC" && byAccuracy[0] == "USC" &&
                         byAccuracy.size() > 1 && byAccuracy[1] == "CSHOT";
      out.push_back(verdict(text(5), holds ? 1 : 0,
                            "mean recall: " + listed(byRecall, recall, "") +
                                "; median coarse translation error vs truth of the successes, best first: " +
                                listed(byAccuracy, shown, " m")));
    }
  }
  // 7. SHOT and CSHOT fastest, USC second slowest (total ms per pair).
  {
    std::map<std::string, double> total;
    for (const auto& d : in.descriptors)
      total[d] = mean(values(f, "total_ms", [&](std::size_t r) { return f.at(r, "descriptor") == d && ran(f, r); }));
    const auto order = ranked(total);  // slowest first
    const bool holds = order.size() >= 3 && order[1] == "USC" &&
                       std::count(order.end() - 2, order.end(), "SHOT") == 1 &&
                       std::count(order.end() - 2, order.end(), "CSHOT") == 1;
    out.push_back(verdict(text(6), order.empty() ? -1 : (holds ? 1 : 0),
                          "mean ms per pair, slowest first: " + listed(order, total, " ms")));
  }
  // 8. Colour does not help: PFHRGB <= PFH and CSHOT <= SHOT.
  {
    auto s = [&](const char* d) { return descSuccess.count(d) ? descSuccess.at(d) : NAN; };
    const double pfh = s("PFH"), rgb = s("PFHRGB"), shot = s("SHOT"), cshot = s("CSHOT");
    const bool testable = std::isfinite(pfh) && std::isfinite(rgb) && std::isfinite(shot) && std::isfinite(cshot);
    out.push_back(verdict(
        text(7), !testable ? -1 : (rgb <= pfh && cshot <= shot ? 1 : 0),
        "PFH " + fmt(pfh) + " % vs PFHRGB " + fmt(rgb) + " %; SHOT " + fmt(shot) + " % vs CSHOT " + fmt(cshot) + " %"));
  }
  // 9. The full ISS + USC pipeline: coarse good enough for ICP, which then aligns.
  {
    std::size_t n = 0, ok = 0, improved = 0;
    std::vector<double> coarse, fine;
    for (std::size_t r = 0; r < in.pipe.rows.size(); ++r) {
      const std::string st = in.pipe.at(r, "status");
      if (st != "ok" && st != "matching_failed") continue;
      ++n;
      if (in.pipe.at(r, "success") != "1") continue;
      ++ok;
      const auto c = num(in.pipe.at(r, "coarse_trans_vs_truth_m")), fi = num(in.pipe.at(r, "fine_trans_vs_truth_m"));
      if (c && fi) {
        coarse.push_back(*c);
        fine.push_back(*fi);
        improved += *fi <= *c ? 1 : 0;
      }
    }
    const bool testable = n > 0 && !fine.empty();
    const bool holds = testable && 2 * ok >= n && 2 * improved >= fine.size() && median(fine) < 0.1;
    out.push_back(verdict(text(8), testable ? (holds ? 1 : 0) : -1,
                          "coarse success on " + std::to_string(ok) + " of " + std::to_string(n) +
                              " loop closures; median translation error vs truth after coarse " +
                              fmt(median(coarse), "%.3f") + " m, after ICP " + fmt(median(fine), "%.3f") +
                              " m; ICP improved " + std::to_string(improved) + " of " + std::to_string(fine.size())));
  }
  return out;
}

}  // namespace loopscope::core::study::paper_detail
