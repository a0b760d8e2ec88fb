#pragma once
// Private to study/: what the paper comparison (PaperComparison.cpp) and the judging of the
// paper's stated conclusions (PaperConclusions.cpp) share: number parsing, means, the rows a
// table counts, and the inputs both read.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "base/Csv.hpp"

namespace loopscope::core::study::paper_detail {

using json = nlohmann::ordered_json;
using Keep = std::function<bool(std::size_t)>;

inline std::optional<double> num(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

inline bool ran(const csv::Table& t, std::size_t r) {
  const std::string s = t.at(r, "status");
  return s == "ok" || s == "matching_failed";
}

inline double mean(const std::vector<double>& v) {
  return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
}

inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline std::vector<double> values(const csv::Table& t, const std::string& col, const Keep& keep) {
  std::vector<double> v;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (keep(r))
      if (auto x = num(t.at(r, col))) v.push_back(*x);
  return v;
}

inline double percentSuccess(const csv::Table& f, const Keep& keep) {
  std::size_t n = 0, ok = 0;
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    if (!keep(r) || !ran(f, r)) continue;
    ++n;
    ok += f.at(r, "success") == "1";
  }
  return n ? 100.0 * double(ok) / double(n) : NAN;
}

inline std::string fmt(double v, const char* f = "%.1f") {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

struct Inputs {
  const csv::Table& f;
  const csv::Table& rep;
  const csv::Table& pipe;
  std::vector<std::string> detectors, descriptors;  ///< ours, in the paper's order
};

/// Each of the paper's stated conclusions judged on our numbers: holds / does not hold /
/// cannot be tested here, with the number that decides it.
json judgeConclusions(const Inputs& in, const std::map<std::string, double>& detSuccess,
                      const std::map<std::string, double>& descSuccess, const std::map<std::string, double>& detectMs);

}  // namespace loopscope::core::study::paper_detail
