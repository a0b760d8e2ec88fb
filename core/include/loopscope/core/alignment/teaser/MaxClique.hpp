#pragma once
// Maximum clique of the compatibility graph: exact branch and bound with a time budget, and a
// heuristic answer when the budget runs out.
#include <cstddef>
#include <vector>

#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"
#include "loopscope/core/base/Progress.hpp"

namespace loopscope::core {

struct MaxCliqueSettings {
  /// Wall-clock budget of the exact search, milliseconds. <= 0 runs the heuristic only.
  double timeBudgetMs = 1000.0;
};

struct MaxCliqueResult {
  std::vector<int> members;       ///< clique vertices, ascending
  bool exact = false;             ///< true: proven maximum; false: heuristic (budget or cancel)
  bool timedOut = false;          ///< the exact search hit the budget
  std::size_t heuristicSize = 0;  ///< size found by the greedy heuristic alone
  int degeneracy = 0;             ///< max core number; bounds the clique size minus one
  std::size_t nodes = 0;          ///< branch-and-bound nodes expanded
  double elapsedMs = 0.0;
};

/// Strategy (Rossi et al.'s PMC idea, with Tomita/San Segundo colour bounds):
/// 1. core numbers by the Batagelj-Zaversnik bucket algorithm; the removal order is a
///    degeneracy ordering, so each vertex has at most `degeneracy` later neighbours;
/// 2. greedy clique from every vertex (highest core first), picking candidates by core
///    number; a vertex with core(v) + 1 <= best cannot improve and is skipped;
/// 3. exact search: for each vertex, branch and bound over its later neighbours (core-pruned)
///    on a local bitset adjacency matrix with greedy-colouring bounds.
/// On dense graphs (one huge clique) the heuristic already finds it and step 3 prunes every
/// vertex by core number, so the proof is nearly free.
MaxCliqueResult findMaxClique(const Graph& graph, const MaxCliqueSettings& settings = {},
                              const CancelToken& cancel = {});
/// The same search on a bit-matrix graph, with the same result (members, exactness, node
/// count) as on its adjacency lists when the search completes within its time budget (it reads the
/// clock less often, so a search cut short may stop elsewhere): for small graphs, where the lists
/// cost more than the search.
MaxCliqueResult findMaxClique(const DenseGraph& graph, const MaxCliqueSettings& settings = {},
                              const CancelToken& cancel = {});

}  // namespace loopscope::core
