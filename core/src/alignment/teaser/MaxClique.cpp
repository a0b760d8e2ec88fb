#include "loopscope/core/alignment/teaser/MaxClique.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <type_traits>

namespace loopscope::core {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

int degreeOf(const Graph& g, int v) {
  return static_cast<int>(g.adjacency[static_cast<std::size_t>(v)].size());
}
int degreeOf(const DenseGraph& g, int v) {
  const std::uint64_t* r = g.row(static_cast<std::size_t>(v));
  int d = 0;
  for (std::size_t w = 0; w < g.words; ++w) d += __builtin_popcountll(r[w]);
  return d;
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

/// Greedy clique from each vertex, highest core first; candidates taken by core number.
std::vector<int> greedyClique(const Graph& g, const std::vector<int>& core, const std::vector<int>& order) {
  std::vector<int> best;
  std::vector<int> mark(g.vertexCount(), -1);
  std::vector<int> cand, next, clique;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int v = *it;
    const std::size_t need = best.size();  // a better clique has >= need + 1 members
    if (static_cast<std::size_t>(core[v]) + 1 <= need) continue;
    cand.clear();
    for (int u : g.adjacency[v]) {
      if (static_cast<std::size_t>(core[u]) >= need) cand.push_back(u);
    }
    if (cand.size() + 1 <= need) continue;
    std::sort(cand.begin(), cand.end(), [&](int a, int b) { return core[a] != core[b] ? core[a] > core[b] : a < b; });
    clique.assign(1, v);
    while (!cand.empty() && clique.size() + cand.size() > need) {
      const int u = cand.front();
      clique.push_back(u);
      for (int w : g.adjacency[u]) mark[w] = u;
      next.clear();
      for (std::size_t k = 1; k < cand.size(); ++k) {
        if (mark[cand[k]] == u) next.push_back(cand[k]);
      }
      cand.swap(next);
    }
    if (clique.size() > best.size()) best = clique;
  }
  return best;
}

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
        std::vector<std::uint64_t> child = np;
        expand(child);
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
MaxCliqueResult emptyGraphResult() {
  MaxCliqueResult res;
  res.exact = true;
  return res;
}

}  // namespace

MaxCliqueResult findMaxClique(const Graph& g, const MaxCliqueSettings& settings, const CancelToken& cancel) {
  const auto t0 = Clock::now();
  const int n = static_cast<int>(g.vertexCount());
  if (n == 0) return emptyGraphResult();
  MaxCliqueResult res;
  std::vector<int> core, order;
  coreDecomposition(g, core, order);
  res.degeneracy = *std::max_element(core.begin(), core.end());
  std::vector<int> best = greedyClique(g, core, order);
  res.heuristicSize = best.size();

  if (!(settings.timeBudgetMs > 0.0)) {
    res.members = best;
    std::sort(res.members.begin(), res.members.end());
    res.elapsedMs = msSince(t0);
    return res;
  }
  const auto deadline = t0 + std::chrono::microseconds(static_cast<long long>(settings.timeBudgetMs * 1000.0));
  std::vector<int> rank(n);
  for (int i = 0; i < n; ++i) rank[order[i]] = i;
  std::vector<int> local(n, -1);
  std::size_t bestSize = best.size();
  bool complete = true;
  std::vector<int> cand;
  for (int i = n - 1; i >= 0 && complete; --i) {
    const int v = order[i];
    if (static_cast<std::size_t>(core[v]) + 1 <= bestSize) continue;
    if (Clock::now() > deadline || cancel.cancelled()) {
      complete = false;
      break;
    }
    // Cliques whose lowest-ranked vertex is v: v plus later neighbours that could still be
    // in a clique of bestSize + 1 members (core number >= bestSize).
    cand.clear();
    for (int u : g.adjacency[v]) {
      if (rank[u] > i && static_cast<std::size_t>(core[u]) >= bestSize) cand.push_back(u);
    }
    if (cand.size() + 1 <= bestSize) continue;
    const int k = static_cast<int>(cand.size());
    const int words = (k + 63) / 64;
    for (int a = 0; a < k; ++a) local[cand[a]] = a;
    std::vector<std::uint64_t> adj(static_cast<std::size_t>(k) * words, 0);
    std::vector<int> degree(k, 0);
    for (int a = 0; a < k; ++a) {
      for (int u : g.adjacency[cand[a]]) {
        const int b = local[u];
        if (b >= 0) {
          adj[static_cast<std::size_t>(a) * words + b / 64] |= std::uint64_t{1} << (b % 64);
          ++degree[a];
        }
      }
    }
    for (int a = 0; a < k; ++a) local[cand[a]] = -1;
    // A member of a clique of bestSize + 1 (with v) has >= bestSize - 1 neighbours here.
    std::size_t maxLocalDegree = 0;
    for (int a = 0; a < k; ++a) maxLocalDegree = std::max(maxLocalDegree, static_cast<std::size_t>(degree[a]));
    if (maxLocalDegree + 2 <= bestSize) continue;
    std::vector<int> bestLocal;
    const std::size_t before = bestSize;
    std::vector<std::uint64_t> all(static_cast<std::size_t>(words), 0);
    for (int a = 0; a < k; ++a) all[a / 64] |= std::uint64_t{1} << (a % 64);
    LocalSearch search(adj.data(), words, bestSize, bestLocal, res.nodes, deadline, cancel);
    complete = search.run(std::move(all), 1);
    if (bestSize > before) {
      best.assign(1, v);
      for (int a : bestLocal) best.push_back(cand[a]);
    }
  }
  res.members = best;
  std::sort(res.members.begin(), res.members.end());
  res.exact = complete;
  res.timedOut = !complete && !cancel.cancelled();
  res.elapsedMs = msSince(t0);
  return res;
}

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
