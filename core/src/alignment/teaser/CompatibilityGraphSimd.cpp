// The compatibility graph's vector pair loops: AVX2 (8 lanes) and AVX-512F (16 lanes), chosen
// at run time by CompatibilityGraph.cpp. Same decisions as the scalar RowTest (PairTest.hpp).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "alignment/teaser/PairTest.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace loopscope::core::graph {

#if defined(__x86_64__)
namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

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

}  // namespace loopscope::core::graph
