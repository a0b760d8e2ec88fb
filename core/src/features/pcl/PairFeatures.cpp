// PFH and PFHRGB histograms bit-identical to PCL 1.13's (PairFeatures.hpp says why they are).
#include "features/pcl/PairFeatures.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>

namespace loopscope::core::features::pfh {
namespace {

const double kDPi = static_cast<double>(1.0f / (2.0f * static_cast<float>(M_PI)));  // PCL's float d_pi_
constexpr float kTan1 = 0.72654253f;  ///< tan(pi / 5): edge between f1's middle bin and its neighbours
constexpr float kTan2 = 3.0776835f;   ///< tan(2 pi / 5): edge between the outer bins, seen from -x
constexpr float kMargin = 1e-4f;      ///< relative distance from an edge below which atan2 decides

/// static_cast<int>(std::floor(v)) as PCL's x86-64 code computes it (cvttsd2si gives INT_MIN
/// for NaN and out-of-range values), then PCL's clamp to [0, kSplit). No floor call: for
/// 0 <= v < 2^31 truncation is floor; everything else ends at 0 (v < 0 floors below 0, -0 to 0).
template <class T>
inline int binOf(T v) {
  if (!(v >= T(0)) || !(v < T(2147483648.0))) return 0;
  const int b = static_cast<int>(v);
  return b >= kSplit ? kSplit - 1 : b;
}

/// PFH's bin of f2 or f3 (computed in double).
inline int cosineBin(float f) {
  return binOf(kSplit * ((f + 1.0) * 0.5));
}
/// PFHRGB's bin of f2, f3 and the colour ratios (the double value is stored in a float first).
inline int cosineBinViaFloat(float f) {
  return binOf(static_cast<float>(kSplit * ((f + 1.0) * 0.5)));
}

/// PFH's "the second point is the source" test, acos(|a1|) > acos(|a2|).
inline bool secondIsSource(float a1, float a2) {
  const float x = std::fabs(a1), y = std::fabs(a2);
  if (x <= 1.f && y <= 1.f && std::fabs(x - y) > 1e-6f) return x < y;
  return std::acos(x) > std::acos(y);
}

/// The Darboux frame part of pcl::computePairFeatures: v = d x u / |d x u|, w = u x v; f2 = v.m
/// and f1 = atan2(y, x) with y = w.m, x = u.m. False when d x u is 0 (PCL then zeroes f1..f4).
[[gnu::always_inline]] inline bool darbouxAngles(const Eigen::Vector4f& d, const Eigen::Vector4f& u,
                                                 const Eigen::Vector4f& m, float& y, float& x, float& f2) {
  Eigen::Vector4f v = d.cross3(u);
  v[3] = 0.0f;
  const float vNorm = v.norm();
  if (vNorm == 0.0f) return false;
  v /= vNorm;
  Eigen::Vector4f w = u.cross3(v);
  v[3] = 0.0f;
  f2 = v.dot(m);
  w[3] = 0.0f;
  y = w.dot(m);
  x = u.dot(m);
  return true;
}

/// darbouxAngles with f1 as its PFH bin.
struct DarbouxFrame {
  bool defined = false;
  int angleBin = 0;
  float f2 = 0.f;
};
[[gnu::always_inline]] inline DarbouxFrame darboux(const Eigen::Vector4f& d, const Eigen::Vector4f& u,
                                                   const Eigen::Vector4f& m) {
  float y, x, f2;
  if (!darbouxAngles(d, u, m, y, x, f2)) return {};
  return {true, atanBin(y, x), f2};
}

/// Colour ratio as pcl::computeRGBPairFeatures (one channel), folded into [-1, 1].
float colourRatio(int c1, int c2) {
  float f = c2 != 0 ? static_cast<float>(c1) / c2 : 1.0f;
  if (f > 1.0f) f = -1.0f / f;
  return f;
}

/// Bin of every (colour 1, colour 2) channel pair, index c1 * 256 + c2.
const std::array<std::uint8_t, 65536>& colourBins() {
  static const std::array<std::uint8_t, 65536> table = [] {
    std::array<std::uint8_t, 65536> t{};
    for (int c1 = 0; c1 < 256; ++c1)
      for (int c2 = 0; c2 < 256; ++c2)
        t[static_cast<std::size_t>(c1 * 256 + c2)] = static_cast<std::uint8_t>(cosineBinViaFloat(colourRatio(c1, c2)));
    return t;
  }();
  return table;
}

int degeneratePfhBin() {
  return angleBin(0.f) + kSplit * cosineBin(0.f) + kSplit * kSplit * cosineBin(0.f);
}
int degenerateRgbAngularBin() {
  return angleBin(0.f) + kSplit * cosineBinViaFloat(0.f) + kSplit * kSplit * cosineBinViaFloat(0.f);
}
const int kDegeneratePfh = degeneratePfhBin();
const int kDegenerateRgb = degenerateRgbAngularBin();

/// PFH's bin of one pair; normals with w = 0.
inline int pfhBin(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
                  const Eigen::Vector4f& n2) {
  Eigen::Vector4f d = p2 - p1;
  d[3] = 0.0f;
  const float f4 = d.norm();
  if (f4 == 0.0f) return kDegeneratePfh;
  const float a1 = n1.dot(d) / f4;
  const float a2 = n2.dot(d) / f4;
  // PCL swaps the roles of the two points; selected without a branch (the test is a coin toss).
  const bool swap = secondIsSource(a1, a2);
  const Eigen::Vector4f* normal[2] = {&n1, &n2};
  const Eigen::Vector4f& u = *normal[swap];
  const Eigen::Vector4f& m = *normal[!swap];
  d *= swap ? -1.0f : 1.0f;  // times 1 leaves every float as it is
  const float f3 = swap ? -a2 : a1;
  const DarbouxFrame frame = darboux(d, u, m);
  if (!frame.defined) return kDegeneratePfh;
  return frame.angleBin + kSplit * cosineBin(frame.f2) + kSplit * kSplit * cosineBin(f3);
}

/// PFHRGB's angular bin of a non-degenerate pair, or -1 for a degenerate one; normals with w = 0.
inline int rgbAngularBin(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
                         const Eigen::Vector4f& n2) {
  Eigen::Vector4f d = p2 - p1;
  d[3] = 0.0f;
  const float f4 = d.norm();
  if (f4 == 0.0f) return -1;
  const float f3 = n1.dot(d) / f4;  // no source swap in the RGB variant
  const DarbouxFrame frame = darboux(d, n1, n2);
  if (!frame.defined) return -1;
  return frame.angleBin + kSplit * cosineBinViaFloat(frame.f2) + kSplit * kSplit * cosineBinViaFloat(f3);
}

int colourBinOf(float f5, float f6, float f7) {
  return cosineBinViaFloat(f5) + kSplit * cosineBinViaFloat(f6) + kSplit * kSplit * cosineBinViaFloat(f7);
}

/// PCL's increment per pair: 100 over the neighbourhood's unordered pair count.
float histogramIncrement(std::size_t n) {
  return 100.0f / static_cast<float>(n * (n - 1) / 2);
}

Eigen::Vector4f withoutW(const Eigen::Vector4f& v) {
  return {v[0], v[1], v[2], 0.0f};
}

}  // namespace

bool pairFeatures(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
                  const Eigen::Vector4f& n2, float& f1, float& f2, float& f3, bool* sameReversed) {
  Eigen::Vector4f d = p2 - p1;
  d[3] = 0.0f;
  const float f4 = d.norm();
  if (sameReversed) *sameReversed = true;  // coincident either way round
  if (f4 == 0.0f) return false;
  const float a1 = n1.dot(d) / f4;
  const float a2 = n2.dot(d) / f4;
  const bool swap = secondIsSource(a1, a2);
  // The reversed pair's a1, a2 are -a2, -a1 exactly (up to the sign of a zero, which the test's
  // fabs drops). Where its test decides the other way, it picks the same source, the same offset
  // (fl(p1 - p2) = -fl(p2 - p1)) and the same two normals: the same f1 and f2, and f3 up to the
  // sign of a zero.
  if (sameReversed) *sameReversed = secondIsSource(a2, a1) == !swap;
  const Eigen::Vector4f& u = swap ? n2 : n1;
  const Eigen::Vector4f& m = swap ? n1 : n2;
  if (swap) d *= -1.0f;
  f3 = swap ? -a2 : a1;
  float y, x;
  if (!darbouxAngles(d, u, m, y, x, f2)) return false;
  f1 = std::atan2(y, x);
  return true;
}

void Neighbourhood::clear() {
  points.clear();
  normals.clear();
  r.clear();
  g.clear();
  b.clear();
}

int angleBin(float f1) {
  return binOf(kSplit * ((f1 + M_PI) * kDPi));
}

int atanBin(float y, float x) {
  // PCL's bins of atan2 are the sectors |angle| < pi/5 (2), pi/5..3pi/5 (3 above the x axis, 1
  // below) and beyond (4, 0). Their edges are the lines |y| = x tan(pi/5) and |y| = -x tan(2pi/5)
  // and, for x < 0, y = 0. Where (x, y) is more than kMargin (relative to |x| + |y|) from every
  // edge, at least 3e-5 rad, the sector is the bin: atan2f's error (about 1 ulp, < 4e-7) and PCL's
  // float 1/(2 pi) (edges moved by ~1e-7) cannot cross it. Zeros, infinities and NaN go to atan2.
  const float ax = std::fabs(x), ay = std::fabs(y), sum = ax + ay;
  const float inner = ay - x * kTan1;   // < 0: |angle| < pi/5
  const float outer = ay - ax * kTan2;  // > 0 for x < 0: |angle| < 3pi/5
  const float margin = kMargin * sum;
  const bool clear = ax > 0.f && ay > 0.f && sum < std::numeric_limits<float>::infinity() &&
                     std::fabs(inner) > margin && (x > 0.f || (std::fabs(outer) > margin && ay > margin));
  if (!clear) return angleBin(std::atan2(y, x));
  const bool up = y > 0.f;
  if (inner < 0.f) return 2;
  return x >= 0.f || outer > 0.f ? (up ? 3 : 1) : (up ? 4 : 0);
}

int pfhPairBin(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
               const Eigen::Vector4f& n2) {
  return pfhBin(p1, withoutW(n1), p2, withoutW(n2));
}

void pfhHistogram(const Neighbourhood& nb, float* out125) {
  std::fill(out125, out125 + kSplit * kSplit * kSplit, 0.f);
  const std::size_t n = nb.size();
  const float increment = histogramIncrement(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector4f& pi = nb.points[i];
    const Eigen::Vector4f& ni = nb.normals[i];
    for (std::size_t j = 0; j < i; ++j) {
      out125[pfhBin(pi, ni, nb.points[j], nb.normals[j])] += increment;
    }
  }
}

PfhRgbCarryUse pfhRgbHistogram(const Neighbourhood& nb, PfhRgbCarry& carry, float* out250) {
  const auto& colours = colourBins();
  constexpr int kColourBase = kSplit * kSplit * kSplit;
  std::fill(out250, out250 + 2 * kColourBase, 0.f);
  PfhRgbCarryUse use;
  int carried = colourBinOf(carry.f5, carry.f6, carry.f7);
  const std::size_t n = nb.size();
  const float increment = histogramIncrement(n);
  std::size_t last = n;  // position pair of the last non-degenerate pair, for the carry
  std::size_t lastJ = n;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector4f& pi = nb.points[i];
    const Eigen::Vector4f& ni = nb.normals[i];
    const std::size_t ri = static_cast<std::size_t>(nb.r[i]) * 256, gi = static_cast<std::size_t>(nb.g[i]) * 256,
                      bi = static_cast<std::size_t>(nb.b[i]) * 256;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const int angular = rgbAngularBin(pi, ni, nb.points[j], nb.normals[j]);
      int colour;
      if (angular < 0) {
        if (!use.setCarry) use.readCarry = true;
        out250[kDegenerateRgb] += increment;
        colour = carried;
      } else {
        out250[angular] += increment;
        colour = colours[ri + nb.r[j]] + kSplit * colours[gi + nb.g[j]] + kSplit * kSplit * colours[bi + nb.b[j]];
        carried = colour;
        use.setCarry = true;
        last = i;
        lastJ = j;
      }
      out250[kColourBase + colour] += increment;
    }
  }
  if (use.setCarry) {
    carry.f5 = colourRatio(nb.r[last], nb.r[lastJ]);
    carry.f6 = colourRatio(nb.g[last], nb.g[lastJ]);
    carry.f7 = colourRatio(nb.b[last], nb.b[lastJ]);
  }
  return use;
}

std::vector<std::pair<std::size_t, PfhRgbCarry>> carriedInto(const std::vector<PfhRgbCarryUse>& uses,
                                                             const std::vector<PfhRgbCarry>& left) {
  std::vector<std::pair<std::size_t, PfhRgbCarry>> out;
  const PfhRgbCarry zero;
  PfhRgbCarry carry;
  for (std::size_t k = 0; k < uses.size(); ++k) {
    if (uses[k].readCarry && !(carry == zero)) out.emplace_back(k, carry);
    if (uses[k].setCarry) carry = left[k];
  }
  return out;
}

}  // namespace loopscope::core::features::pfh
