#pragma once
// Private to core: the PFH and PFHRGB histogram of one neighbourhood, bit-identical to PCL 1.13's
// PFHEstimation / PFHRGBEstimation (their per-point signature over pcl::computePairFeatures /
// pcl::computeRGBPairFeatures, 5 subdivisions), at a fraction of the cost per point pair.
//
// Why identical:
//  - the pair geometry is the same float arithmetic in the same order, written with Eigen's
//    Vector4f as PCL's compiled code is (so the same SSE reductions: (a0 + a2) + (a1 + a3)),
//    with no FMA contraction (the project does not enable FMA), and the bins use PCL's exact
//    double / float conversions, its clamping, and x86-64's INT_MIN for a NaN or out-of-range cast;
//  - PFH's "which point is first" test, acos(|a1|) > acos(|a2|), is decided from |a1| < |a2|
//    where both are in [0, 1] and differ by more than 1e-6: acos falls with slope <= -1 there,
//    so its outputs differ by more than their rounding (glibc's acosf: 1 ulp, <= 1.2e-7 on
//    [0, pi/2]). Elsewhere (close, NaN, above 1) it calls acos as PCL does;
//  - f1 = atan2(y, x) enters only through its bin, and PCL's bins are five sectors. The sector
//    comes from comparing |y| with x tan(pi/5) and -x tan(2pi/5) wherever (x, y) is clearly off
//    every edge (atanBin says how clearly), else from std::atan2 as PCL computes it. Zeros,
//    infinities and NaN always take std::atan2 (its signed-zero cases pick the first or last bin);
//  - no floor() call (a libm call without SSE4.1): truncation where it equals floor, PCL's
//    results elsewhere;
//  - the two points' roles are swapped by selecting pointers, not by a branch that mispredicts
//    on every other pair;
//  - the histogram is PCL's running float sum of the same increments in the same pair order;
//  - PFHRGB keeps PCL's quirk: a degenerate pair (coincident points, or the offset along the
//    first normal) zeroes f1..f4 and leaves the colour ratios of the previous pair, also across
//    keypoints within one compute(). `PfhRgbCarry` carries them (see DescribeHistograms.cpp).
#include <Eigen/Core>
#include <Eigen/StdVector>
#include <cstdint>
#include <utility>
#include <vector>

namespace loopscope::core::features::pfh {

constexpr int kSplit = 5;  ///< PCL's nr_subdiv_ for PFH and PFHRGB

/// One neighbourhood in the order the search returned it. Points and normals with w = 0. The
/// points are finite: NanoKdTree leaves non-finite points out, so PCL's isFinite test on each
/// pair never skips one and is not repeated here.
struct Neighbourhood {
  std::vector<Eigen::Vector4f, Eigen::aligned_allocator<Eigen::Vector4f>> points, normals;
  std::vector<std::uint8_t> r, g, b;  ///< PFHRGB's colours
  void clear();
  std::size_t size() const { return points.size(); }
};

/// PFH's 125 bins for the neighbourhood, as PFHEstimation::computePointPFHSignature.
void pfhHistogram(const Neighbourhood& nb, float* out125);

/// Colour ratios of the last non-degenerate PFHRGB pair (PCL's pfhrgb_tuple_[4..6]).
struct PfhRgbCarry {
  float f5 = 0.f, f6 = 0.f, f7 = 0.f;  ///< PCL zeroes them at the start of compute()
  bool operator==(const PfhRgbCarry& o) const { return f5 == o.f5 && f6 == o.f6 && f7 == o.f7; }
};
/// What a neighbourhood did with the carried colour ratios.
struct PfhRgbCarryUse {
  bool readCarry = false;  ///< a degenerate pair came before the first non-degenerate one
  bool setCarry = false;   ///< it had a non-degenerate pair (then `out` is independent of `in`)
};

/// PFHRGB's 250 bins, as PFHRGBEstimation::computePointPFHRGBSignature, starting from colour
/// ratios `carry` and leaving the last ones in it.
PfhRgbCarryUse pfhRgbHistogram(const Neighbourhood& nb, PfhRgbCarry& carry, float* out250);

/// A list of keypoints, each described alone (from zero ratios, PCL's state at the start of
/// compute()), with what each did (`uses`) and the ratios each left (`left`, read where
/// setCarry). The ones one compute() over the whole list describes otherwise: those that read
/// the ratios where the keypoints before them in the list left non-zero ones. Their positions in
/// the list, each with the ratios it starts from there. (A keypoint that sets the ratios leaves
/// its own, whatever it started from, so one pass in list order finds them all.)
std::vector<std::pair<std::size_t, PfhRgbCarry>> carriedInto(const std::vector<PfhRgbCarryUse>& uses,
                                                             const std::vector<PfhRgbCarry>& left);

/// pcl::computePairFeatures' f1, f2 and f3 of one pair (FPFH's SPFH), the same floats; false
/// where PCL zeroes them (coincident points, or the offset along the first normal). Points and
/// normals with w = 0. The acos test as in the PFH histogram (secondIsSource), f1 from
/// std::atan2 of floats as PCL's. `sameReversed`: set to whether the pair the other way round
/// (p2, n2, p1, n1) gives the same f1, f2 and the same f3 but for the sign of a zero (so the same
/// bins): the source test then picks the same point; false where it does not (the two tests tie,
/// or a normal is NaN).
bool pairFeatures(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
                  const Eigen::Vector4f& n2, float& f1, float& f2, float& f3, bool* sameReversed = nullptr);

// The pieces, for the tests.
/// Bin of an f1 value (an atan2 result) as PCL computes it.
int angleBin(float f1);
/// Bin of atan2(y, x): fast where exact, else angleBin(std::atan2(y, x)).
int atanBin(float y, float x);
/// PFH's bin (0..124) of one pair, as PFHEstimation bins computePairFeatures(p1, n1, p2, n2).
int pfhPairBin(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
               const Eigen::Vector4f& n2);

}  // namespace loopscope::core::features::pfh
