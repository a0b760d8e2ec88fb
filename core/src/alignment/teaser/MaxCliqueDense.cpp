// The clique search on the bit-matrix graph (DenseGraph): the same search as on adjacency
// lists (MaxClique.cpp), with the same members, exactness and node count, for small graphs.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "alignment/teaser/MaxCliqueSearch.hpp"
#include "loopscope/core/alignment/teaser/MaxClique.hpp"

namespace loopscope::core {
namespace {

using namespace clique;

/// Vertices by core number as bitsets over a dense graph's rows: `exactly(c)` and `atLeast(c)`.
class CoreSets {
 public:
  CoreSets(const std::vector<int>& core, int maxCore, std::size_t words)
      : words_(words), maxCore_(maxCore), exactly_(exactlyBuffer()), atLeast_(atLeastBuffer()) {
    const std::size_t levels = static_cast<std::size_t>(maxCore) + 1;
    exactly_.assign((levels + 1) * words, 0);  // one spare, empty level for atLeast(maxCore + 1)
    atLeast_.assign((levels + 1) * words, 0);
    for (std::size_t v = 0; v < core.size(); ++v) {
      exactly_[static_cast<std::size_t>(core[v]) * words + v / 64] |= std::uint64_t{1} << (v % 64);
    }
    for (std::size_t c = levels; c-- > 0;) {
      for (std::size_t w = 0; w < words; ++w) {
        atLeast_[c * words + w] = atLeast_[(c + 1) * words + w] | exactly_[c * words + w];
      }
    }
  }
  const std::uint64_t* exactly(int c) const { return exactly_.data() + static_cast<std::size_t>(c) * words_; }
  const std::uint64_t* atLeast(std::size_t c) const {
    return atLeast_.data() + std::min(c, static_cast<std::size_t>(maxCore_) + 1) * words_;
  }

 private:
  // Kept per thread between calls (the coarse solver runs thousands of small problems).
  static std::vector<std::uint64_t>& exactlyBuffer() {
    thread_local std::vector<std::uint64_t> b;
    return b;
  }
  static std::vector<std::uint64_t>& atLeastBuffer() {
    thread_local std::vector<std::uint64_t> b;
    return b;
  }

  std::size_t words_;
  int maxCore_;
  std::vector<std::uint64_t>&exactly_, &atLeast_;
};

/// `out = a & b & c` word by word; returns the number of bits set.
std::size_t intersect(const std::uint64_t* a, const std::uint64_t* b, const std::uint64_t* c, std::size_t words,
                      std::uint64_t* out) {
  std::size_t count = 0;
  for (std::size_t w = 0; w < words; ++w) {
    out[w] = a[w] & b[w] & c[w];
    count += static_cast<std::size_t>(__builtin_popcountll(out[w]));
  }
  return count;
}

/// greedyClique on the bit matrix, the same clique: the candidates in order of core number
/// (highest first, then index) are the lowest set bit of the highest non-empty core level.
std::vector<int> greedyClique(const DenseGraph& g, const std::vector<int>& core, const std::vector<int>& order,
                              const CoreSets& sets, int maxCore) {
  const std::size_t words = g.words;
  std::vector<int> best;
  thread_local std::vector<int> clique;
  thread_local std::vector<std::uint64_t> cand;
  cand.resize(words);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int v = *it;
    const std::size_t need = best.size();
    if (static_cast<std::size_t>(core[v]) + 1 <= need) continue;
    const std::uint64_t* rv = g.row(static_cast<std::size_t>(v));
    std::size_t count = intersect(rv, rv, sets.atLeast(need), words, cand.data());
    if (count + 1 <= need) continue;
    clique.assign(1, v);
    int top = maxCore;
    while (count != 0 && clique.size() + count > need) {
      int u = -1;
      for (; u < 0; --top) {
        const std::uint64_t* level = sets.exactly(top);
        for (std::size_t w = 0; w < words && u < 0; ++w) {
          if (const std::uint64_t b = cand[w] & level[w]; b != 0) {
            u = static_cast<int>(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b)));
          }
        }
        if (u >= 0) break;
      }
      clique.push_back(u);
      const std::uint64_t* ru = g.row(static_cast<std::size_t>(u));
      count = intersect(cand.data(), ru, ru, words, cand.data());
    }
    if (clique.size() > best.size()) best = clique;
  }
  return best;
}

}  // namespace

// Bit counts are much of this search: a clone for processors with POPCNT (all x86-64 since 2008;
// the baseline target calls a library routine), with the helpers inlined into it. GCC only:
// Clang (the fuzz build) refuses clones with `flatten`; TSan's runtime and ifuncs do not mix.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("popcnt", "default"), flatten))
#endif
MaxCliqueResult
findMaxClique(const DenseGraph& g, const MaxCliqueSettings& settings, const CancelToken& cancel) {
  const auto t0 = Clock::now();
  const int n = static_cast<int>(g.vertexCount());
  if (n == 0) return emptyGraphResult();
  MaxCliqueResult res;
  thread_local std::vector<int> core, order;
  coreDecomposition(g, core, order);
  res.degeneracy = *std::max_element(core.begin(), core.end());
  const std::size_t words = g.words;
  const CoreSets sets(core, res.degeneracy, words);
  std::vector<int> best = greedyClique(g, core, order, sets, res.degeneracy);
  res.heuristicSize = best.size();
  bool complete = true;
  if (settings.timeBudgetMs > 0.0) {
    const auto deadline = t0 + std::chrono::microseconds(static_cast<long long>(settings.timeBudgetMs * 1000.0));
    std::size_t bestSize = best.size();
    thread_local std::vector<std::uint64_t> later, cand;
    later.assign(words, 0);
    cand.resize(words);
    thread_local std::vector<int> bestLocal;
    unsigned visited = 0;
    for (int i = n - 1; i >= 0 && complete; --i) {
      // `later`: the vertices after v in the degeneracy order (rank > i), as in the list form.
      if (i + 1 < n) later[static_cast<std::size_t>(order[i + 1]) / 64] |= std::uint64_t{1} << (order[i + 1] % 64);
      const int v = order[i];
      if (static_cast<std::size_t>(core[v]) + 1 <= bestSize) continue;
      // The clock every 8th vertex (a reading costs ~25 ns on a VM, the search of one vertex
      // of a small graph about as much); each local search checks it as well.
      if ((++visited & 7u) == 1 && (Clock::now() > deadline || cancel.cancelled())) {
        complete = false;
        break;
      }
      const std::size_t k =
          intersect(g.row(static_cast<std::size_t>(v)), later.data(), sets.atLeast(bestSize), words, cand.data());
      if (k + 1 <= bestSize) continue;
      std::size_t maxLocalDegree = 0;
      for (std::size_t w = 0; w < words; ++w) {
        for (std::uint64_t b = cand[w]; b != 0; b &= b - 1) {
          const std::uint64_t* ra = g.row(w * 64 + static_cast<std::size_t>(__builtin_ctzll(b)));
          std::size_t d = 0;
          for (std::size_t x = 0; x < words; ++x) d += static_cast<std::size_t>(__builtin_popcountll(ra[x] & cand[x]));
          maxLocalDegree = std::max(maxLocalDegree, d);
        }
      }
      if (maxLocalDegree + 2 <= bestSize) continue;
      const std::size_t before = bestSize;
      LocalSearch search(g.bits.data(), static_cast<int>(words), bestSize, bestLocal, res.nodes, deadline, cancel);
      complete = search.run(cand, 1);
      if (bestSize > before) {
        best.assign(1, v);
        best.insert(best.end(), bestLocal.begin(), bestLocal.end());
      }
    }
  } else {
    complete = false;
  }
  res.members = best;
  std::sort(res.members.begin(), res.members.end());
  res.exact = complete;
  res.timedOut = !complete && !cancel.cancelled() && settings.timeBudgetMs > 0.0;
  res.elapsedMs = msSince(t0);
  return res;
}

}  // namespace loopscope::core
