#pragma once
// Private to MaxClique.cpp and MaxCliqueDense.cpp: what the two graph forms of the clique search
// share, the core decomposition (written once for both forms, so both give the same order) and
// the branch and bound on a bitset-encoded neighbourhood.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"
#include "loopscope/core/alignment/teaser/MaxClique.hpp"
#include "loopscope/core/base/Progress.hpp"

namespace loopscope::core::clique {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

inline int degreeOf(const Graph& g, int v) {
  return static_cast<int>(g.adjacency[static_cast<std::size_t>(v)].size());
}
inline int degreeOf(const DenseGraph& g, int v) {
  return static_cast<int>(g.degree(static_cast<std::size_t>(v)));
}

/// Core numbers and a degeneracy (smallest-last) ordering in O(V + E)
/// (Batagelj & Zaversnik, "An O(m) Algorithm for Cores Decomposition of Networks", 2003).
/// Neighbours are visited in ascending order in both graph forms, so both give the same order.
template <class G>
void coreDecomposition(const G& g, std::vector<int>& core, std::vector<int>& order) {
  const int n = static_cast<int>(g.vertexCount());
  thread_local std::vector<int> pos, bin;
  std::vector<int>& deg = core;  // becomes the core numbers
  deg.resize(n);
  pos.resize(n);
  order.assign(n, 0);
  int maxDeg = 0;
  for (int v = 0; v < n; ++v) {
    deg[v] = degreeOf(g, v);
    maxDeg = std::max(maxDeg, deg[v]);
  }
  bin.assign(maxDeg + 1, 0);
  for (int v = 0; v < n; ++v) ++bin[deg[v]];
  for (int d = 0, start = 0; d <= maxDeg; ++d) {
    const int count = bin[d];
    bin[d] = start;
    start += count;
  }
  for (int v = 0; v < n; ++v) {
    pos[v] = bin[deg[v]]++;
    order[pos[v]] = v;
  }
  for (int d = maxDeg; d > 0; --d) bin[d] = bin[d - 1];
  bin[0] = 0;
  const auto lower = [&](int dv, int u) {
    if (deg[u] > dv) {
      // u swaps places with w, the first of its bin; when u is w (then pu == pw) the four
      // stores change nothing, so that needs no branch. (A version without the outer branch,
      // its stores made no-ops by selects, measured slower: 2.8 against 2.2 us at 95 %.)
      const int du = deg[u], pu = pos[u], pw = bin[du], w = order[pw];
      pos[u] = pw;
      order[pu] = w;
      pos[w] = pu;
      order[pw] = u;
      ++bin[du];
      --deg[u];
    }
  };
  if constexpr (std::is_same_v<G, DenseGraph>) {
    // Only the neighbours u with deg[u] > deg[v] do anything, and those are the remaining ones
    // outside deg[v]'s bin (removed vertices have deg <= deg[v], remaining ones >= deg[v]): with
    // each bin also kept as a bitset they are found a word at a time, in the same ascending
    // order, so the result is the same. A clique's members, all of one degree when their turn
    // comes, then cost nothing instead of a visit per edge.
    // Keeping the bitsets costs two flips per lowered vertex, so they are kept only where they
    // pay: from an average degree of 16 (at 100 vertices: 50 % outliers 2.9 against 3.5 us,
    // 95 % outliers 2.6 against 2.1 us).
    const std::size_t words = g.words;
    std::size_t degreeSum = 0;
    for (int v = 0; v < n; ++v) degreeSum += static_cast<std::size_t>(deg[v]);
    const bool skipBins = degreeSum >= 16 * static_cast<std::size_t>(n);
    thread_local std::vector<std::uint64_t> remaining, binBits;
    remaining.assign(words, ~std::uint64_t{0});
    binBits.assign(skipBins ? static_cast<std::size_t>(maxDeg + 1) * words : words, 0);
    const auto flip = [&](int d, int u) {
      binBits[static_cast<std::size_t>(d) * words + static_cast<std::size_t>(u) / 64] ^= std::uint64_t{1} << (u % 64);
    };
    if (skipBins) {
      for (int v = 0; v < n; ++v) flip(deg[v], v);
    }
    for (int i = 0; i < n; ++i) {
      const int v = order[i];
      const int dv = deg[v];  // unchanged while v's neighbours are lowered
      remaining[static_cast<std::size_t>(v) / 64] &= ~(std::uint64_t{1} << (v % 64));
      if (skipBins) flip(dv, v);
      const std::uint64_t* r = g.row(static_cast<std::size_t>(v));
      // Without the bins, an empty set: every remaining neighbour is visited.
      const std::uint64_t* same = binBits.data() + (skipBins ? static_cast<std::size_t>(dv) * words : 0);
      for (std::size_t w = 0; w < words; ++w) {
        for (std::uint64_t b = r[w] & remaining[w] & ~same[w]; b != 0; b &= b - 1) {
          const int u = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b)));
          if (skipBins) flip(deg[u], u);
          lower(dv, u);
          if (skipBins) flip(deg[u], u);
        }
      }
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const int v = order[i], dv = deg[v];
      for (int u : g.adjacency[static_cast<std::size_t>(v)]) lower(dv, u);
    }
  }
}

/// Branch and bound on one vertex neighbourhood, bitset-encoded (San Segundo's BBMC with
/// Tomita's greedy-colouring bound).
class LocalSearch {
 public:
  /// `adj`: rows of `words` words each, indexed by vertex; the search runs over the set `p`
  /// (rows may hold bits outside it: every use is masked by a subset of `p`).
  LocalSearch(const std::uint64_t* adj, int words, std::size_t& bestSize, std::vector<int>& bestLocal,
              std::size_t& nodes, Clock::time_point deadline, const CancelToken& cancel)
      : words_(words),
        adj_(adj),
        bestSize_(bestSize),
        bestLocal_(bestLocal),
        nodes_(nodes),
        deadline_(deadline),
        cancel_(cancel) {}

  /// Returns false when stopped by the budget or cancellation.
  bool run(std::vector<std::uint64_t> p, std::size_t rootDepth) {
    rootDepth_ = rootDepth;
    expand(p);
    return !aborted_;
  }

 private:
  const std::uint64_t* row(int i) const { return adj_ + static_cast<std::size_t>(i) * words_; }

  void expand(std::vector<std::uint64_t>& p) {
    if ((++nodes_ & 1023u) == 0 && (Clock::now() > deadline_ || cancel_.cancelled())) {
      aborted_ = true;
    }
    if (aborted_) return;
    // Greedy colouring: colour classes are independent sets, so |C| + colour bounds any
    // clique extending C with the vertices coloured so far.
    std::vector<int> order, colour;
    std::vector<std::uint64_t> u = p, q(words_);
    for (int col = 1;; ++col) {
      bool any = false;
      for (int w = 0; w < words_; ++w) any |= u[w] != 0;
      if (!any) break;
      q = u;
      for (int w = 0; w < words_; ++w) {
        while (q[w]) {
          const int bit = __builtin_ctzll(q[w]);
          const int v = w * 64 + bit;
          q[w] &= q[w] - 1;
          u[w] &= ~(std::uint64_t{1} << bit);
          const std::uint64_t* r = row(v);
          for (int x = w; x < words_; ++x) q[x] &= ~r[x];
          order.push_back(v);
          colour.push_back(col);
        }
      }
    }
    std::vector<std::uint64_t> np(words_);
    for (int idx = static_cast<int>(order.size()) - 1; idx >= 0; --idx) {
      if (rootDepth_ + stack_.size() + static_cast<std::size_t>(colour[idx]) <= bestSize_) return;
      const int v = order[idx];
      stack_.push_back(v);
      const std::uint64_t* r = row(v);
      bool any = false;
      for (int w = 0; w < words_; ++w) {
        np[w] = p[w] & r[w];
        any |= np[w] != 0;
      }
      if (!any) {
        if (rootDepth_ + stack_.size() > bestSize_) {
          bestSize_ = rootDepth_ + stack_.size();
          bestLocal_ = stack_;
        }
      } else {
        expand(np);  // np is rewritten before the next candidate reads it
      }
      stack_.pop_back();
      p[v / 64] &= ~(std::uint64_t{1} << (v % 64));
      if (aborted_) return;
    }
  }

  int words_;
  const std::uint64_t* adj_;
  std::size_t& bestSize_;
  std::vector<int>& bestLocal_;
  std::size_t& nodes_;
  Clock::time_point deadline_;
  const CancelToken& cancel_;
  std::size_t rootDepth_ = 1;
  std::vector<int> stack_;
  bool aborted_ = false;
};

/// The empty graph's clique: empty, and proven maximum.
inline MaxCliqueResult emptyGraphResult() {
  MaxCliqueResult res;
  res.exact = true;
  return res;
}

}  // namespace loopscope::core::clique
