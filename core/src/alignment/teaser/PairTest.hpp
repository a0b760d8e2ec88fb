#pragma once
// Private to the compatibility graph: the pair test of TEASER Eq. (10) on single-precision
// copies of the points (Soa, RowTest), shared by the graph assembly (CompatibilityGraph.cpp) and
// the vector loops that run it 8 or 16 pairs per instruction (CompatibilityGraphSimd.cpp).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "loopscope/core/alignment/teaser/CompatibilityGraph.hpp"

namespace loopscope::core::graph {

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

inline RowTest rowTest(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt, const Soa& p,
                       double bound) {
  // Single-precision error of a gap: below ~40 eps x extent (rounding of the centred
  // coordinates, their differences, the norms), plus under 4 eps x max(bound, extent) where the
  // vector test squares instead of taking roots; decide by double precision within ~3.5x that.
  const float margin =
      160.f * std::numeric_limits<float>::epsilon() * std::max({p.extent, static_cast<float>(bound), 1e-30f});
  return RowTest{src, tgt, p, bound, static_cast<float>(bound) - margin, static_cast<float>(bound) + margin};
}

#if defined(__x86_64__)
/// Row i's neighbours j > i, ascending, eight pairs per instruction (AVX2; `cand` and
/// `candSure` are the caller's scratch).
__attribute__((target("avx2,popcnt"))) void upperRowAvx2(const RowTest& t, std::size_t i, std::vector<int>& out,
                                                         std::vector<std::int32_t>& cand,
                                                         std::vector<std::int32_t>& candSure);
/// The whole bit matrix on AVX2 (8 lanes); returns the edge count.
__attribute__((target("avx2,popcnt"))) std::size_t denseAvx2(const RowTest& t, DenseGraph& g);
/// The whole bit matrix on AVX-512F (16 lanes); returns the edge count.
__attribute__((target("avx512f,popcnt"))) std::size_t denseAvx512(const RowTest& t, DenseGraph& g);
#endif

}  // namespace loopscope::core::graph
