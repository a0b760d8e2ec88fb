#pragma once
// TEASER's compatibility graph of pairwise invariants (Yang, Shi, Carlone, T-RO 2021, Sec. V):
// correspondences i and j are compatible when their translation-and-rotation invariant
// measurements agree, | ||t_i - t_j|| - ||s_i - s_j|| | <= 2 * noiseBound.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace loopscope::core {

/// Undirected simple graph as sorted adjacency lists.
struct Graph {
  std::vector<std::vector<int>> adjacency;  ///< adjacency[v] sorted ascending, no self loops

  std::size_t vertexCount() const { return adjacency.size(); }
  std::size_t edgeCount() const;
  bool hasEdge(int a, int b) const;
};

/// Undirected simple graph as a bit matrix: bit u of row v is set when u ~ v (no self loops).
/// The form the coarse solver uses for small problems, where building adjacency lists costs
/// more than the pair tests (a few hundred vertices fit a few words per row).
struct DenseGraph {
  std::size_t n = 0;                ///< vertices
  std::size_t words = 0;            ///< 64-bit words per row, ceil(n / 64)
  std::vector<std::uint64_t> bits;  ///< n rows of `words` words

  std::size_t vertexCount() const { return n; }
  const std::uint64_t* row(std::size_t v) const { return bits.data() + v * words; }
  /// Inline, so the clique search's POPCNT clone counts with the instruction.
  std::size_t degree(std::size_t v) const {
    std::size_t d = 0;
    for (std::size_t w = 0; w < words; ++w) d += static_cast<std::size_t>(__builtin_popcountll(row(v)[w]));
    return d;
  }
  std::size_t edgeCount() const;
  bool hasEdge(int a, int b) const;
  /// Resizes to `vertices` with no edges, reusing the memory.
  void reset(std::size_t vertices);
  void addEdge(std::size_t a, std::size_t b) {
    bits[a * words + b / 64] |= std::uint64_t{1} << (b % 64);
    bits[b * words + a / 64] |= std::uint64_t{1} << (a % 64);
  }
};

/// Builds the compatibility graph: the pair test runs in single precision on centred points,
/// 4 or 8 pairs per instruction, and the pairs within rounding distance of the bound, and every
/// pair whose two lengths are both short (under about twice the bound), are decided in double
/// precision, so the edges are exactly those of the double-precision test. Rows run
/// in parallel (TBB, in the caller's arena) from 1500 vertices. `noiseBoundM` bounds each
/// point's noise, in metres. Vertex v is correspondence v of the given lists.
Graph buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                              double noiseBoundM);
/// The same into `out`, reusing its rows' memory (the coarse solver calls this per problem).
void buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                             double noiseBoundM, Graph& out);
/// The same edges as a bit matrix (single-threaded; n^2 / 8 bytes, meant for small problems).
/// Returns the number of edges.
std::size_t buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                                    double noiseBoundM, DenseGraph& out);

namespace detail {
/// The widest vector form the pair loops may use: 2 AVX-512 (where the processor has it), 1 AVX2,
/// 0 scalar. For tests, so every form is checked on any processor; the default is 2.
void setGraphVectorLimit(int widest);
}  // namespace detail

}  // namespace loopscope::core
