#pragma once
// TEASER's compatibility graph of pairwise invariants (Yang, Shi, Carlone, T-RO 2021, Sec. V):
// correspondences i and j are compatible when their translation-and-rotation invariant
// measurements agree, | ||t_i - t_j|| - ||s_i - s_j|| | <= 2 * noiseBound.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace loopscope::core {

/// Undirected simple graph as sorted adjacency lists.
struct Graph {
  std::vector<std::vector<int>> adjacency;  ///< adjacency[v] sorted ascending, no self loops

  std::size_t vertexCount() const { return adjacency.size(); }
  std::size_t edgeCount() const;
  bool hasEdge(int a, int b) const;
};

/// Builds the compatibility graph: the pair test runs in single precision on centred points,
/// 4 or 8 pairs per instruction, and the pairs within rounding distance of the bound are decided
/// in double precision, so the edges are exactly those of the double-precision test. Rows run
/// in parallel (TBB, in the caller's arena) from 1500 vertices. `noiseBoundM` bounds each
/// point's noise, in metres. Vertex v is correspondence v of the given lists.
Graph buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                              double noiseBoundM);
/// The same into `out`, reusing its rows' memory (the coarse solver calls this per problem).
void buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                             double noiseBoundM, Graph& out);

}  // namespace loopscope::core
