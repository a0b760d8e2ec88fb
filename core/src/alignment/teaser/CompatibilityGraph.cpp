#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

#include "alignment/teaser/PairTest.hpp"

namespace loopscope::core {

namespace detail {
namespace {
std::atomic<int> graphVectorLimit{2};
}
void setGraphVectorLimit(int widest) {
  graphVectorLimit.store(widest, std::memory_order_relaxed);
}
}  // namespace detail

std::size_t Graph::edgeCount() const {
  std::size_t sum = 0;
  for (const auto& a : adjacency) sum += a.size();
  return sum / 2;
}

bool Graph::hasEdge(int a, int b) const {
  if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= adjacency.size()) return false;
  const auto& row = adjacency[static_cast<std::size_t>(a)];
  return std::binary_search(row.begin(), row.end(), b);
}

std::size_t DenseGraph::edgeCount() const {
  std::size_t sum = 0;
  for (std::size_t v = 0; v < n; ++v) sum += degree(v);
  return sum / 2;
}

bool DenseGraph::hasEdge(int a, int b) const {
  if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= n || static_cast<std::size_t>(b) >= n) return false;
  return (row(static_cast<std::size_t>(a))[b / 64] >> (b % 64)) & 1u;
}

void DenseGraph::reset(std::size_t vertices) {
  n = vertices;
  words = (vertices + 63) / 64;
  bits.assign(n * words, 0);
}

namespace {

using graph::compatible;
using graph::RowTest;
using graph::rowTest;
using graph::Soa;
#if defined(__x86_64__)
using graph::denseAvx2;
using graph::denseAvx512;
using graph::upperRowAvx2;
#endif

/// Row i's neighbours j > i, ascending.
void upperRow(const RowTest& t, std::size_t i, std::vector<int>& out) {
  out.clear();
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
  if (avx2 && detail::graphVectorLimit.load(std::memory_order_relaxed) >= 1) {
    thread_local std::vector<std::int32_t> cand, candSure;
    return upperRowAvx2(t, i, out, cand, candSure);
  }
#endif
  t.scalar(i, i + 1, out);
}

/// Buffers kept per thread between calls: a study or a GUI session solves thousands of
/// problems of similar size, and fresh buffers each time cost page faults, not arithmetic.
struct Workspace {
  Soa soa;
  std::vector<std::vector<int>> upper;
  std::vector<int> degree;
};

/// Rows at and above this size are computed in parallel; below it a task costs more than it saves.
constexpr std::size_t kParallelFrom = 1500;
/// A workspace above this many bytes is released after the call (a one-off huge problem).
constexpr std::size_t kKeepBytes = std::size_t(64) << 20;

}  // namespace

void buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                             double noiseBoundM, Graph& g) {
  const std::size_t n = std::min(src.size(), tgt.size());
  g.adjacency.resize(n);
  for (auto& row : g.adjacency) row.clear();
  if (n < 2) return;
  const double bound = 2.0 * noiseBoundM;  // TEASER Eq. (10): each TIM end carries noise
  thread_local Workspace callerWorkspace;
  Workspace& ws = callerWorkspace;  // a name the worker tasks capture (in them `callerWorkspace` is theirs)
  ws.soa.fill(src, tgt, n);
  const RowTest test = rowTest(src, tgt, ws.soa, bound);
  ws.upper.resize(n);
  if (n >= kParallelFrom) {
    // Isolated: while it waits, this thread may only run these rows. Stealing another task of
    // the caller's arena (a study unit) could run alignCoarse again on this thread, into the same
    // thread_local workspace and graph this call still holds.
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) upperRow(test, i, ws.upper[i]);
      });
    });
  } else {
    for (std::size_t i = 0; i < n; ++i) upperRow(test, i, ws.upper[i]);
  }
  // Both directions, sorted: row v receives its lower neighbours in increasing order while the
  // rows before it are walked, then its own upper ones.
  ws.degree.assign(n, 0);
  std::size_t edges = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ws.degree[i] += static_cast<int>(ws.upper[i].size());
    for (int j : ws.upper[i]) ++ws.degree[static_cast<std::size_t>(j)];
    edges += ws.upper[i].size();
  }
  for (std::size_t v = 0; v < n; ++v) g.adjacency[v].reserve(static_cast<std::size_t>(ws.degree[v]));
  for (std::size_t i = 0; i < n; ++i) {
    auto& row = g.adjacency[i];
    row.insert(row.end(), ws.upper[i].begin(), ws.upper[i].end());
    for (int j : ws.upper[i]) g.adjacency[static_cast<std::size_t>(j)].push_back(static_cast<int>(i));
  }
  if (edges * sizeof(int) > kKeepBytes) ws = Workspace{};  // a one-off huge problem
}

std::size_t buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                                    double noiseBoundM, DenseGraph& g) {
  const std::size_t n = std::min(src.size(), tgt.size());
  g.reset(n);
  if (n < 2) return 0;
  thread_local Soa soa;
  soa.fill(src, tgt, n);
  const double bound = 2.0 * noiseBoundM;
  const RowTest test = rowTest(src, tgt, soa, bound);
#if defined(__x86_64__)
  const int limit = detail::graphVectorLimit.load(std::memory_order_relaxed);
  static const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("popcnt");
  if (avx512 && limit >= 2) return denseAvx512(test, g);
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
  if (avx2 && limit >= 1) return denseAvx2(test, g);
#endif
  std::size_t edges = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const float gap = test.gap(i, j);
      if (gap <= test.hi && (gap < test.lo || compatible(src, tgt, i, j, bound))) {
        g.addEdge(i, j);
        ++edges;
      }
    }
  }
  return edges;
}

Graph buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                              double noiseBoundM) {
  Graph g;
  buildCompatibilityGraph(src, tgt, noiseBoundM, g);
  return g;
}

}  // namespace loopscope::core
