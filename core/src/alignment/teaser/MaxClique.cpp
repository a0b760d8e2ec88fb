#include "loopscope/core/alignment/teaser/MaxClique.hpp"

#include <algorithm>
#include <vector>

#include "alignment/teaser/MaxCliqueSearch.hpp"

namespace loopscope::core {
namespace {

using namespace clique;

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

}  // namespace loopscope::core
