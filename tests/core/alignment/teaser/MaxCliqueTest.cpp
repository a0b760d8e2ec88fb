#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>

#include "loopscope/core/alignment/teaser/MaxClique.hpp"

using namespace loopscope::core;

namespace {

Graph randomGraph(int n, double density, std::mt19937& rng) {
  std::bernoulli_distribution edge(density);
  Graph g;
  g.adjacency.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (edge(rng)) {
        g.adjacency[i].push_back(j);
        g.adjacency[j].push_back(i);
      }
    }
  }
  for (auto& row : g.adjacency) std::sort(row.begin(), row.end());
  return g;
}

/// Largest clique size by enumerating every vertex subset (n <= 20).
std::size_t bruteForceMaxClique(const Graph& g) {
  const int n = static_cast<int>(g.vertexCount());
  std::vector<std::uint32_t> adj(n, 0);
  for (int v = 0; v < n; ++v)
    for (int u : g.adjacency[v]) adj[v] |= 1u << u;
  std::size_t best = 0;
  for (std::uint32_t set = 1; set < (1u << n); ++set) {
    const auto size = static_cast<std::size_t>(__builtin_popcount(set));
    if (size <= best) continue;
    bool clique = true;
    for (int v = 0; v < n && clique; ++v) {
      if ((set >> v & 1u) && (set & ~adj[v] & ~(1u << v))) clique = false;
    }
    if (clique) best = size;
  }
  return best;
}

bool isClique(const Graph& g, const std::vector<int>& members) {
  for (std::size_t a = 0; a < members.size(); ++a)
    for (std::size_t b = a + 1; b < members.size(); ++b)
      if (!g.hasEdge(members[a], members[b])) return false;
  return true;
}

DenseGraph toDense(const Graph& g) {
  DenseGraph d;
  d.reset(g.vertexCount());
  for (std::size_t v = 0; v < g.vertexCount(); ++v)
    for (int u : g.adjacency[v]) d.addEdge(v, static_cast<std::size_t>(u));
  return d;
}

void plant(Graph& g, const std::vector<int>& members) {
  for (int a : members)
    for (int b : members)
      if (a != b) g.adjacency[static_cast<std::size_t>(a)].push_back(b);
  for (auto& row : g.adjacency) {
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
  }
}

void expectSameSearch(const Graph& g, const MaxCliqueSettings& s, const std::string& what) {
  const MaxCliqueResult lists = findMaxClique(g, s);
  const MaxCliqueResult bits = findMaxClique(toDense(g), s);
  EXPECT_EQ(bits.members, lists.members) << what;
  EXPECT_EQ(bits.exact, lists.exact) << what;
  EXPECT_EQ(bits.timedOut, lists.timedOut) << what;
  EXPECT_EQ(bits.heuristicSize, lists.heuristicSize) << what;
  EXPECT_EQ(bits.degeneracy, lists.degeneracy) << what;
  if (lists.exact) {
    EXPECT_EQ(bits.nodes, lists.nodes) << what;  // a timed-out count depends on speed
  }
}

}  // namespace

TEST(MaxClique, BitMatrixFormGivesTheSameSearchAsTheAdjacencyLists) {
  // The same clique (ties included), exactness, bounds and node count: the coarse solver's
  // answers do not depend on which form it used.
  std::mt19937 rng(23);
  std::uniform_int_distribution<int> size(1, 256);
  // Dense random graphs are only searched exactly within the budget at small sizes (a
  // compatibility graph is sparse apart from its inlier clique).
  const double densities[] = {0.02, 0.05, 0.1, 0.3, 0.5, 0.8, 0.95};
  for (int trial = 0; trial < 120; ++trial) {
    const int n = trial < 8 ? trial + 1 : size(rng);
    const double density = n > 48 ? std::min(densities[trial % 7], 0.1) : densities[trial % 7];
    Graph g = randomGraph(n, density, rng);
    if (trial % 3 == 0 && n > 10) {  // a planted clique, as inliers make
      std::vector<int> members;
      for (int v = 0; v < n; v += 1 + trial % 4) members.push_back(v);
      members.resize(std::min<std::size_t>(members.size(), 60));
      plant(g, members);
    }
    MaxCliqueSettings s;
    s.timeBudgetMs = trial % 10 == 9 ? 0.0 : 1000.0;  // also the heuristic alone
    expectSameSearch(g, s, "trial " + std::to_string(trial) + " n " + std::to_string(n));
    if (n <= 18 && s.timeBudgetMs > 0.0) {
      EXPECT_EQ(findMaxClique(toDense(g)).members.size(), bruteForceMaxClique(g)) << "trial " << trial;
    }
  }
}

TEST(MaxClique, ExactSearchEqualsBruteForceOnSmallRandomGraphs) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> size(1, 18);
  const double densities[] = {0.1, 0.3, 0.5, 0.7, 0.9};
  for (int trial = 0; trial < 150; ++trial) {
    const int n = size(rng);
    const double density = densities[trial % 5];
    const Graph g = randomGraph(n, density, rng);
    const MaxCliqueResult r = findMaxClique(g);
    ASSERT_TRUE(r.exact) << "trial " << trial;
    EXPECT_TRUE(isClique(g, r.members)) << "trial " << trial;
    EXPECT_EQ(r.members.size(), bruteForceMaxClique(g)) << "trial " << trial << " n " << n << " p " << density;
  }
}

TEST(MaxClique, HeuristicOnlyWhenTheBudgetIsZeroStillReturnsAClique) {
  std::mt19937 rng(5);
  const Graph g = randomGraph(60, 0.5, rng);
  MaxCliqueSettings s;
  s.timeBudgetMs = 0.0;
  const MaxCliqueResult r = findMaxClique(g, s);
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.members.size(), r.heuristicSize);
  EXPECT_GE(r.members.size(), 2u);
  EXPECT_TRUE(isClique(g, r.members));
  const MaxCliqueResult exact = findMaxClique(g);
  EXPECT_TRUE(exact.exact);
  EXPECT_GE(exact.members.size(), r.members.size());
}

TEST(MaxClique, FindsAPlantedCliqueInADenseLargeGraphAndProvesIt) {
  // 900 mutually adjacent vertices plus 100 sparse ones: the "dense" compatibility graph.
  std::mt19937 rng(2);
  Graph g = randomGraph(1000, 0.02, rng);
  std::vector<int> planted;
  for (int v = 0; v < 1000; ++v)
    if (v % 10 != 0) planted.push_back(v);
  for (int a : planted) {
    for (int b : planted) {
      if (a != b) g.adjacency[a].push_back(b);
    }
  }
  for (auto& row : g.adjacency) {
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
  }
  const MaxCliqueResult r = findMaxClique(g);
  EXPECT_TRUE(r.exact);
  EXPECT_GE(r.members.size(), planted.size());
  EXPECT_TRUE(isClique(g, r.members));
}

TEST(MaxClique, EmptyGraphGivesAnEmptyExactClique) {
  const MaxCliqueResult r = findMaxClique(Graph{});
  EXPECT_TRUE(r.exact);
  EXPECT_TRUE(r.members.empty());
}
