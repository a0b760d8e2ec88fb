#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace loopscope::core {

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

namespace {

/// Centred single-precision copies of the points, one array per coordinate, so the pair loop
/// runs 4 or 8 pairs per instruction.
struct Soa {
  std::vector<float> sx, sy, sz, tx, ty, tz;
  float extent = 0.f;  ///< largest centred |coordinate|
  std::size_t n = 0;   ///< points (the arrays are padded beyond)

  void fill(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt, std::size_t n) {
    Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      cs += src[i];
      ct += tgt[i];
    }
    cs /= static_cast<double>(n);
    ct /= static_cast<double>(n);
    // Padded with 8 NaN: a NaN gap is never <= the bound, so the vector loop runs past the end
    // of a row with no scalar tail.
    this->n = n;
    const std::size_t padded = n + 8;
    for (auto* v : {&sx, &sy, &sz, &tx, &ty, &tz}) {
      v->resize(padded);
      std::fill(v->begin() + static_cast<std::ptrdiff_t>(n), v->end(), std::numeric_limits<float>::quiet_NaN());
    }
    double most = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d s = src[i] - cs, t = tgt[i] - ct;
      sx[i] = static_cast<float>(s.x());
      sy[i] = static_cast<float>(s.y());
      sz[i] = static_cast<float>(s.z());
      tx[i] = static_cast<float>(t.x());
      ty[i] = static_cast<float>(t.y());
      tz[i] = static_cast<float>(t.z());
      most = std::max({most, s.cwiseAbs().maxCoeff(), t.cwiseAbs().maxCoeff()});
    }
    extent = static_cast<float>(most);
  }
};

/// The reference test in double precision on the caller's points (TEASER Eq. 10).
inline bool compatible(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt, std::size_t i,
                       std::size_t j, double bound) {
  return std::abs((tgt[j] - tgt[i]).norm() - (src[j] - src[i]).norm()) <= bound;
}

/// One row's pair test: gaps |dt - ds| for j = i + 1 .. n - 1 in single precision; a gap below
/// `lo` is an edge, above `hi` is none, and the few between (within rounding of the bound) are
/// decided by `compatible`, so the graph is exactly the double-precision one.
struct RowTest {
  const std::vector<Eigen::Vector3d>& src;
  const std::vector<Eigen::Vector3d>& tgt;
  const Soa& p;
  double bound;
  float lo, hi;

  float gap(std::size_t i, std::size_t j) const {
    const float ax = p.sx[j] - p.sx[i], ay = p.sy[j] - p.sy[i], az = p.sz[j] - p.sz[i];
    const float bx = p.tx[j] - p.tx[i], by = p.ty[j] - p.ty[i], bz = p.tz[j] - p.tz[i];
    return std::fabs(std::sqrt(bx * bx + by * by + bz * bz) - std::sqrt(ax * ax + ay * ay + az * az));
  }
  void decide(std::size_t i, std::size_t j, float g, std::vector<int>& out) const {
    if (g <= hi && (g < lo || compatible(src, tgt, i, j, bound))) out.push_back(static_cast<int>(j));
  }
  void scalar(std::size_t i, std::size_t from, std::vector<int>& out) const {
    for (std::size_t j = from; j < p.n; ++j) decide(i, j, gap(i, j), out);
  }
};

#if defined(__x86_64__)
/// For each 8-bit mask, the lanes it sets, packed to the front (AVX2 has no compress store).
struct LeftPack {
  alignas(32) std::int32_t lanes[256][8];
  LeftPack() {
    for (int m = 0; m < 256; ++m) {
      int k = 0;
      for (int b = 0; b < 8; ++b)
        if (m & (1 << b)) lanes[m][k++] = b;
      for (; k < 8; ++k) lanes[m][k] = 0;
    }
  }
};
const LeftPack kLeftPack;

/// Eight pairs per instruction, without a branch per pair: the lanes under `hi` (possible
/// edges) are packed into `cand` / `candGap`, which are then decided in order.
__attribute__((target("avx2"))) void upperRowAvx2(const RowTest& t, std::size_t i, std::vector<int>& out,
                                                  std::vector<std::int32_t>& cand, std::vector<float>& candGap) {
  const Soa& p = t.p;
  const std::size_t n = p.n;  // the arrays hold 8 NaN beyond
  if (cand.size() < n + 8) {
    cand.resize(n + 8);
    candGap.resize(n + 8);
  }
  const float *sx = p.sx.data(), *sy = p.sy.data(), *sz = p.sz.data();
  const float *tx = p.tx.data(), *ty = p.ty.data(), *tz = p.tz.data();
  std::int32_t* ci = cand.data();
  float* cg = candGap.data();
  const __m256 sxi = _mm256_set1_ps(sx[i]), syi = _mm256_set1_ps(sy[i]), szi = _mm256_set1_ps(sz[i]);
  const __m256 txi = _mm256_set1_ps(tx[i]), tyi = _mm256_set1_ps(ty[i]), tzi = _mm256_set1_ps(tz[i]);
  const __m256 hi = _mm256_set1_ps(t.hi);
  const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256i step = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t j = i + 1, count = 0;
  for (; j < n; j += 8) {
    const __m256 ax = _mm256_sub_ps(_mm256_loadu_ps(sx + j), sxi);
    const __m256 ay = _mm256_sub_ps(_mm256_loadu_ps(sy + j), syi);
    const __m256 az = _mm256_sub_ps(_mm256_loadu_ps(sz + j), szi);
    const __m256 bx = _mm256_sub_ps(_mm256_loadu_ps(tx + j), txi);
    const __m256 by = _mm256_sub_ps(_mm256_loadu_ps(ty + j), tyi);
    const __m256 bz = _mm256_sub_ps(_mm256_loadu_ps(tz + j), tzi);
    const __m256 ds = _mm256_sqrt_ps(
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, ax), _mm256_mul_ps(ay, ay)), _mm256_mul_ps(az, az)));
    const __m256 dt = _mm256_sqrt_ps(
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(bx, bx), _mm256_mul_ps(by, by)), _mm256_mul_ps(bz, bz)));
    const __m256 gap = _mm256_and_ps(_mm256_sub_ps(dt, ds), absMask);
    const int mask = _mm256_movemask_ps(_mm256_cmp_ps(gap, hi, _CMP_LE_OQ));
    const __m256i pick = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLeftPack.lanes[mask]));
    const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), step);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(ci + count), _mm256_permutevar8x32_epi32(index, pick));
    _mm256_storeu_ps(cg + count, _mm256_permutevar8x32_ps(gap, pick));
    count += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  for (std::size_t k = 0; k < count; ++k) t.decide(i, static_cast<std::size_t>(ci[k]), cg[k], out);
}
#endif

/// Row i's neighbours j > i, ascending.
void upperRow(const RowTest& t, std::size_t i, std::vector<int>& out) {
  out.clear();
#if defined(__x86_64__)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    thread_local std::vector<std::int32_t> cand;
    thread_local std::vector<float> candGap;
    return upperRowAvx2(t, i, out, cand, candGap);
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
  // Single-precision error of a gap: below ~40 eps x extent (rounding of the centred
  // coordinates, their differences, the norms); decide by double precision within 4x that.
  const float margin = 160.f * std::numeric_limits<float>::epsilon() * std::max(ws.soa.extent, 1e-30f);
  const RowTest test{src, tgt, ws.soa, bound, static_cast<float>(bound) - margin, static_cast<float>(bound) + margin};
  ws.upper.resize(n);
  if (n >= kParallelFrom) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) upperRow(test, i, ws.upper[i]);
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

Graph buildCompatibilityGraph(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                              double noiseBoundM) {
  Graph g;
  buildCompatibilityGraph(src, tgt, noiseBoundM, g);
  return g;
}

}  // namespace loopscope::core
