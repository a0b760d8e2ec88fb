#include "loopscope/core/alignment/teaser/AdaptiveVoting.hpp"

#include <algorithm>
#include <cmath>

namespace loopscope::core {

VotingResult adaptiveVotingTls(const std::vector<double>& values, double bound) {
  VotingResult res;
  adaptiveVotingTls(values, bound, res);
  return res;
}

void adaptiveVotingTls(const std::vector<double>& values, double bound, VotingResult& res) {
  res.estimate = 0.0;
  res.inliers.clear();
  res.cost = 0.0;
  const std::size_t n = values.size();
  if (n == 0 || !(bound > 0.0)) return;
  // Work relative to the mean to keep the running sums well conditioned.
  double shift = 0.0;
  for (double v : values) shift += v;
  shift /= static_cast<double>(n);
  // Interval [v - c, v + c] per value: with the values sorted, the enters (v - c) and the
  // leaves (v + c) are each in order, so one merge walks the endpoints left to right; at equal
  // positions enters go first (closed intervals).
  thread_local std::vector<double> sorted;
  sorted.resize(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = values[i] - shift;
  std::sort(sorted.begin(), sorted.end());
  const double c2 = bound * bound;
  double sum = 0.0, sumSq = 0.0, bestCost = static_cast<double>(n) + 1.0, best = 0.0;
  std::size_t enter = 0, leave = 0;
  // Candidates are the maximal consensus sets, those right after an enter. TEASER++ also
  // evaluates the pieces after a leave, which makes the estimate the exact TLS minimum (it can
  // be a non-maximal set: {a, a} in a, a, b with b within 2c of a). Tried 2026-12-21: on the
  // Open3D pair (RealImport.Open3dPairAlignsWithoutADataset) it keeps tighter, smaller sets per
  // axis and the coarse stage ends with 8 final inliers, below the minimum 10, where the
  // maximal sets give 10 (valid); left as it is until a study compares both.
  while (enter < n) {
    if (leave == enter || sorted[enter] - bound <= sorted[leave] + bound) {
      const double v = sorted[enter++];
      sum += v;
      sumSq += v * v;
      const auto active = static_cast<double>(enter - leave);
      const double mean = sum / active;
      const double spread = std::max(0.0, sumSq - active * mean * mean);
      const double cost = spread / c2 + static_cast<double>(n) - active;
      if (cost < bestCost) {
        bestCost = cost;
        best = mean;
      }
    } else {
      const double v = sorted[leave++];
      sum -= v;
      sumSq -= v * v;
    }
  }
  res.estimate = best + shift;
  res.inliers.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = res.estimate - values[i];
    res.cost += std::min(r * r / c2, 1.0);
    if (std::abs(r) <= bound) res.inliers.push_back(static_cast<int>(i));
  }
}

}  // namespace loopscope::core
