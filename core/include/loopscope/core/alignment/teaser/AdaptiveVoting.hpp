#pragma once
// Scalar TLS estimation by adaptive voting (TEASER, T-RO 2021, Alg. 2): used per axis for
// the translation.
#include <vector>

namespace loopscope::core {

struct VotingResult {
  double estimate = 0.0;
  std::vector<int> inliers;  ///< values with |estimate - v_i| <= bound, ascending
  double cost = 0.0;         ///< TLS cost sum_i min((estimate - v_i)^2 / bound^2, 1)
};

/// TLS estimate argmin_x sum_i min((x - v_i)^2 / c_i^2, 1) with c_i = bound, over the maximal
/// consensus sets: every interval [v_i - c, v_i + c] endpoint splits the line, inside each
/// piece the consensus set is fixed and its TLS minimiser is the mean of its values; the best
/// of those means over the pieces that follow an enter. (The exact minimum can lie in a piece
/// after a leave; AdaptiveVoting.cpp says why those are not used.) O(n log n): one sort, one
/// merge with running sums. Empty input gives estimate 0 and no inliers.
VotingResult adaptiveVotingTls(const std::vector<double>& values, double bound);
/// The same into `out`, reusing its memory (the coarse solver votes three times per solve).
void adaptiveVotingTls(const std::vector<double>& values, double bound, VotingResult& out);

}  // namespace loopscope::core
