#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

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
    // Padded with 16 NaN: a NaN gap is never <= the bound, so the vector loops (8 or 16 lanes)
    // run past the end of a row with no scalar tail.
    this->n = n;
    const std::size_t padded = n + 16;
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

RowTest rowTest(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt, const Soa& p,
                double bound) {
  // Single-precision error of a gap: below ~40 eps x extent (rounding of the centred
  // coordinates, their differences, the norms), plus under 4 eps x max(bound, extent) where the
  // vector test squares instead of taking roots; decide by double precision within ~3.5x that.
  const float margin =
      160.f * std::numeric_limits<float>::epsilon() * std::max({p.extent, static_cast<float>(bound), 1e-30f});
  return RowTest{src, tgt, p, bound, static_cast<float>(bound) - margin, static_cast<float>(bound) + margin};
}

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

/// Point i broadcast, and the pair test against points j .. j + 7 without a square root
/// (lanes past the end are NaN and never pass). With p = ||t_j - t_i||^2, q = ||s_j - s_i||^2,
/// gap g = |sqrt p - sqrt q| and S = sqrt p + sqrt q, for any c:
///   (p - q)^2 - c^2 (2 (p + q) - c^2) = (g^2 - c^2) (S^2 - c^2),
/// so where S > c, g <= c exactly when (p - q)^2 <= c^2 (2 (p + q) - c^2). Tested at c = lo (a
/// sure edge) and c = hi (a possible one). Where p + q < 4 hi^2 (both distances within about 2 hi,
/// S near c) the test loses its sensitivity and the lane is left to the double-precision
/// decision. Elsewhere its rounding moves the decision by under 4 eps max(bound, extent), well
/// inside the margin. Two square roots per lane bounded the loop's throughput before.
struct PairTest8 {
  const Soa& p;
  __m256 sx, sy, sz, tx, ty, tz;
  __m256 lo2, hi2, near;  ///< lo^2 (0 when lo <= 0: nothing is sure), hi^2, 4 hi^2

  __attribute__((target("avx2"))) PairTest8(const RowTest& t, std::size_t i)
      : p(t.p),
        sx(_mm256_set1_ps(p.sx[i])),
        sy(_mm256_set1_ps(p.sy[i])),
        sz(_mm256_set1_ps(p.sz[i])),
        tx(_mm256_set1_ps(p.tx[i])),
        ty(_mm256_set1_ps(p.ty[i])),
        tz(_mm256_set1_ps(p.tz[i])),
        lo2(_mm256_set1_ps(t.lo > 0.f ? t.lo * t.lo : 0.f)),
        hi2(_mm256_set1_ps(t.hi * t.hi)),
        near(_mm256_set1_ps(4.f * t.hi * t.hi)) {}

  __attribute__((target("avx2"))) static __m256 squaredNorm(__m256 x, __m256 y, __m256 z) {
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x, x), _mm256_mul_ps(y, y)), _mm256_mul_ps(z, z));
  }

  /// The sums of lanes j .. j + 7 the tests read: u2 = (p - q)^2, w = p + q.
  struct Sums {
    __m256 u2, w;
  };

  /// Lanes that may be edges.
  __attribute__((target("avx2"))) __m256 possible(std::size_t j, Sums& sums) const {
    const __m256 q = squaredNorm(_mm256_sub_ps(_mm256_loadu_ps(p.sx.data() + j), sx),
                                 _mm256_sub_ps(_mm256_loadu_ps(p.sy.data() + j), sy),
                                 _mm256_sub_ps(_mm256_loadu_ps(p.sz.data() + j), sz));
    const __m256 pt = squaredNorm(_mm256_sub_ps(_mm256_loadu_ps(p.tx.data() + j), tx),
                                  _mm256_sub_ps(_mm256_loadu_ps(p.ty.data() + j), ty),
                                  _mm256_sub_ps(_mm256_loadu_ps(p.tz.data() + j), tz));
    const __m256 u = _mm256_sub_ps(pt, q);
    sums.u2 = _mm256_mul_ps(u, u);
    sums.w = _mm256_add_ps(pt, q);
    const __m256 w2 = _mm256_add_ps(sums.w, sums.w);
    const __m256 closeBy = _mm256_cmp_ps(sums.w, near, _CMP_LT_OQ);  // NaN: not close
    const __m256 underHi = _mm256_cmp_ps(sums.u2, _mm256_mul_ps(hi2, _mm256_sub_ps(w2, hi2)), _CMP_LE_OQ);
    return _mm256_or_ps(closeBy, underHi);
  }
  /// Of those lanes, the ones that surely are edges; asked only where some lane may be one.
  __attribute__((target("avx2"))) __m256 sure(const Sums& sums) const {
    const __m256 w2 = _mm256_add_ps(sums.w, sums.w);
    const __m256 far = _mm256_cmp_ps(sums.w, near, _CMP_GE_OQ);  // NaN: not far
    const __m256 underLo = _mm256_cmp_ps(sums.u2, _mm256_mul_ps(lo2, _mm256_sub_ps(w2, lo2)), _CMP_LT_OQ);
    return _mm256_and_ps(far, underLo);
  }
  /// Both at once.
  __attribute__((target("avx2"))) void at(std::size_t j, __m256& possibleLanes, __m256& sureLanes) const {
    Sums sums;
    possibleLanes = possible(j, sums);
    sureLanes = sure(sums);
  }
};

/// Eight pairs per instruction, without a branch per pair: the possible edges are packed into
/// `cand` with their "sure" flags, and then decided in order.
__attribute__((target("avx2,popcnt"))) void upperRowAvx2(const RowTest& t, std::size_t i, std::vector<int>& out,
                                                         std::vector<std::int32_t>& cand,
                                                         std::vector<std::int32_t>& candSure) {
  const Soa& p = t.p;
  const std::size_t n = p.n;  // the arrays hold 8 NaN beyond
  if (cand.size() < n + 8) {
    cand.resize(n + 8);
    candSure.resize(n + 8);
  }
  std::int32_t* ci = cand.data();
  std::int32_t* cs = candSure.data();
  const PairTest8 pair(t, i);
  const __m256i step = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t j = i + 1, count = 0;
  for (; j < n; j += 8) {
    __m256 possible, sure;
    pair.at(j, possible, sure);
    const int mask = _mm256_movemask_ps(possible);
    const __m256i pick = _mm256_load_si256(reinterpret_cast<const __m256i*>(kLeftPack.lanes[mask]));
    const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), step);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(ci + count), _mm256_permutevar8x32_epi32(index, pick));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(cs + count),
                        _mm256_permutevar8x32_epi32(_mm256_castps_si256(sure), pick));
    count += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(mask)));
  }
  for (std::size_t k = 0; k < count; ++k) {
    const auto jk = static_cast<std::size_t>(ci[k]);
    if (cs[k] != 0 || compatible(t.src, t.tgt, i, jk, t.bound)) out.push_back(ci[k]);
  }
}

/// Transposes an 8x8 bit matrix held in a word (byte r is row r, bit c of it column c):
/// three rounds of masked delta swaps (Warren, Hacker's Delight, 7-3).
inline std::uint64_t transpose8x8(std::uint64_t x) {
  std::uint64_t t = (x ^ (x >> 7)) & 0x00AA00AA00AA00AAull;
  x ^= t ^ (t << 7);
  t = (x ^ (x >> 14)) & 0x0000CCCC0000CCCCull;
  x ^= t ^ (t << 14);
  t = (x ^ (x >> 28)) & 0x00000000F0F0F0F0ull;
  return x ^ t ^ (t << 28);
}

/// Stores the blocks of rows bi .. bi + rows - 1 (bi a multiple of 8; `blocks[bj / 8]` holds block
/// (bi, bj) for bj >= bi, byte r its row bi + r) into the bit matrix, each also transposed into
/// its mirror block. Returns the edges they hold.
inline std::size_t storeBlockRow(const std::vector<std::uint64_t>& blocks, std::size_t bi, std::size_t rows,
                                 std::size_t n, DenseGraph& g) {
  // Column c of row r is bit c % 8 of byte c / 8 of the row (little-endian words).
  auto* bytes = reinterpret_cast<unsigned char*>(g.bits.data());
  const std::size_t rowBytes = g.words * 8;
  std::size_t edges = 0;
  for (std::size_t bj = bi; bj < n; bj += 8) {
    std::uint64_t block = blocks[bj / 8];
    if (block == 0) continue;
    edges += static_cast<std::size_t>(__builtin_popcountll(block));
    const std::uint64_t mirror = transpose8x8(block);
    if (bj == bi) block |= mirror;
    for (std::size_t r = 0; r < rows; ++r)
      bytes[(bi + r) * rowBytes + bj / 8] = static_cast<unsigned char>(block >> (8 * r));
    if (bj == bi) continue;
    for (std::size_t c = 0; c < 8 && bj + c < n; ++c) {
      bytes[(bj + c) * rowBytes + bi / 8] = static_cast<unsigned char>(mirror >> (8 * c));
    }
  }
  return edges;
}

/// The bit matrix in 8x8 blocks of the upper triangle: each block's 64 pair tests give one
/// word, stored as a byte per row of the block and, transposed, a byte per row of the mirror
/// block (no store per edge). Lanes within rounding of the bound, and pairs of short lengths
/// (p + q under 4 hi^2), are decided in double precision. Returns the edge count.
__attribute__((target("avx2,popcnt"))) std::size_t denseAvx2(const RowTest& t, DenseGraph& g) {
  const Soa& p = t.p;
  const std::size_t n = p.n;  // the arrays hold 8 NaN beyond: lanes past n are never edges
  std::size_t edges = 0;
  thread_local std::vector<std::uint64_t> blocks;  // one row of blocks, bj / 8 -> its word
  blocks.resize((n + 7) / 8);
  for (std::size_t bi = 0; bi < n; bi += 8) {
    const std::size_t rows = std::min<std::size_t>(8, n - bi);
    std::fill(blocks.begin() + static_cast<std::ptrdiff_t>(bi / 8), blocks.end(), 0);
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t i = bi + r;
      const PairTest8 pair(t, i);
      for (std::size_t bj = bi; bj < n; bj += 8) {
        PairTest8::Sums sums;
        unsigned mask = static_cast<unsigned>(_mm256_movemask_ps(pair.possible(bj, sums)));
        if (bj == bi) mask &= 0xFEu << r;  // the diagonal block: pairs j > i only
        if (mask == 0) continue;           // most blocks of a sparse graph: no "sure" test
        const unsigned sure = static_cast<unsigned>(_mm256_movemask_ps(pair.sure(sums)));
        for (unsigned doubt = mask & ~sure; doubt != 0; doubt &= doubt - 1) {
          const unsigned lane = static_cast<unsigned>(__builtin_ctz(doubt));
          if (!compatible(t.src, t.tgt, i, bj + lane, t.bound)) mask &= ~(1u << lane);
        }
        blocks[bj / 8] |= std::uint64_t{mask & 0xFFu} << (8 * r);
      }
    }
    edges += storeBlockRow(blocks, bi, rows, n, g);
  }
  return edges;
}

/// The pair test of PairTest8 on 16 lanes (AVX-512F): two 8x8 blocks per instruction.
struct PairTest16 {
  const Soa& p;
  __m512 sx, sy, sz, tx, ty, tz;
  __m512 lo2, hi2, near;

  __attribute__((target("avx512f"))) PairTest16(const RowTest& t, std::size_t i)
      : p(t.p),
        sx(_mm512_set1_ps(p.sx[i])),
        sy(_mm512_set1_ps(p.sy[i])),
        sz(_mm512_set1_ps(p.sz[i])),
        tx(_mm512_set1_ps(p.tx[i])),
        ty(_mm512_set1_ps(p.ty[i])),
        tz(_mm512_set1_ps(p.tz[i])),
        lo2(_mm512_set1_ps(t.lo > 0.f ? t.lo * t.lo : 0.f)),
        hi2(_mm512_set1_ps(t.hi * t.hi)),
        near(_mm512_set1_ps(4.f * t.hi * t.hi)) {}

  __attribute__((target("avx512f"))) static __m512 squaredNorm(__m512 x, __m512 y, __m512 z) {
    return _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(x, x), _mm512_mul_ps(y, y)), _mm512_mul_ps(z, z));
  }
  /// Lanes j .. j + 15 that may be edges; `u2` = (p - q)^2 and `w` = p + q for sure().
  __attribute__((target("avx512f"))) __mmask16 possible(std::size_t j, __m512& u2, __m512& w) const {
    const __m512 q = squaredNorm(_mm512_sub_ps(_mm512_loadu_ps(p.sx.data() + j), sx),
                                 _mm512_sub_ps(_mm512_loadu_ps(p.sy.data() + j), sy),
                                 _mm512_sub_ps(_mm512_loadu_ps(p.sz.data() + j), sz));
    const __m512 pt = squaredNorm(_mm512_sub_ps(_mm512_loadu_ps(p.tx.data() + j), tx),
                                  _mm512_sub_ps(_mm512_loadu_ps(p.ty.data() + j), ty),
                                  _mm512_sub_ps(_mm512_loadu_ps(p.tz.data() + j), tz));
    const __m512 u = _mm512_sub_ps(pt, q);
    u2 = _mm512_mul_ps(u, u);
    w = _mm512_add_ps(pt, q);
    const __m512 w2 = _mm512_add_ps(w, w);
    return _mm512_cmp_ps_mask(w, near, _CMP_LT_OQ) |
           _mm512_cmp_ps_mask(u2, _mm512_mul_ps(hi2, _mm512_sub_ps(w2, hi2)), _CMP_LE_OQ);
  }
  __attribute__((target("avx512f"))) __mmask16 sure(const __m512& u2, const __m512& w) const {
    const __m512 w2 = _mm512_add_ps(w, w);
    return _mm512_cmp_ps_mask(w, near, _CMP_GE_OQ) &
           _mm512_cmp_ps_mask(u2, _mm512_mul_ps(lo2, _mm512_sub_ps(w2, lo2)), _CMP_LT_OQ);
  }
};

/// denseAvx2 with 16 lanes: the same blocks, the same decisions, two blocks per test.
__attribute__((target("avx512f,popcnt"))) std::size_t denseAvx512(const RowTest& t, DenseGraph& g) {
  const Soa& p = t.p;
  const std::size_t n = p.n;  // the arrays hold 16 NaN beyond: lanes past n are never edges
  std::size_t edges = 0;
  thread_local std::vector<std::uint64_t> blocks;  // one row of blocks, bj / 8 -> its word
  blocks.resize((n + 7) / 8 + 1);                  // a spare for a 16-lane test's second half
  for (std::size_t bi = 0; bi < n; bi += 8) {
    const std::size_t rows = std::min<std::size_t>(8, n - bi);
    std::fill(blocks.begin() + static_cast<std::ptrdiff_t>(bi / 8), blocks.end(), 0);
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t i = bi + r;
      const PairTest16 pair(t, i);
      for (std::size_t bj = bi; bj < n; bj += 16) {
        __m512 u2, w;
        unsigned mask = pair.possible(bj, u2, w);
        if (bj == bi) mask &= 0xFFFFFF00u | (0xFEu << r);  // the diagonal block: pairs j > i only
        if (mask == 0) continue;
        const unsigned sure = pair.sure(u2, w);
        for (unsigned doubt = mask & ~sure; doubt != 0; doubt &= doubt - 1) {
          const unsigned lane = static_cast<unsigned>(__builtin_ctz(doubt));
          if (!compatible(t.src, t.tgt, i, bj + lane, t.bound)) mask &= ~(1u << lane);
        }
        blocks[bj / 8] |= std::uint64_t{mask & 0xFFu} << (8 * r);
        blocks[bj / 8 + 1] |= std::uint64_t{(mask >> 8) & 0xFFu} << (8 * r);
      }
    }
    edges += storeBlockRow(blocks, bi, rows, n, g);
  }
  return edges;
}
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
