// PFH / PFHRGB pair kernels (core/src/features/pcl/PairFeatures.hpp) against PCL itself: the
// sector bins of f1 against atan2's near every bin edge and at signed zeros,
// single pairs against pcl::computePairFeatures binned as PFHEstimation bins them, and whole
// descriptors against PCL's single-threaded estimators on clouds made to hit the corner cases
// (duplicate points, an exact grid, NaN normals, normals a little longer than 1) and on real scans.
#include <gtest/gtest.h>
#include <pcl/features/pfh_tools.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "features/pcl/FeatureBackends.hpp"
#include "features/pcl/PairFeatures.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureCache.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope::core;
using namespace loopscope::core::features;
using loopscope::test::bitIdentical;
using loopscope::test::doubledGrid;
using loopscope::test::everyNth;
using loopscope::test::expectDescriptorsEqualPcl;
using loopscope::test::realData;

namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

/// PFHEstimation's binning of a computePairFeatures tuple (pfh.hpp, PCL 1.13), written out
/// independently of PairFeatures.cpp; x86-64 turns a NaN or out-of-range cast into INT_MIN.
int pclIndex(double floored) {
  const int b = floored >= -2147483648.0 && floored < 2147483648.0 ? static_cast<int>(floored) : INT_MIN;
  return std::min(4, std::max(0, b));
}
int referencePfhBin(const Eigen::Vector4f& p1, const Eigen::Vector4f& n1, const Eigen::Vector4f& p2,
                    const Eigen::Vector4f& n2) {
  float f1, f2, f3, f4;
  pcl::computePairFeatures(p1, n1, p2, n2, f1, f2, f3, f4);  // false leaves zeros, which PCL still bins
  const float dPi = 1.0f / (2.0f * static_cast<float>(M_PI));
  const int a = pclIndex(std::floor(5 * ((f1 + M_PI) * dPi)));
  const int b = pclIndex(std::floor(5 * ((f2 + 1.0) * 0.5)));
  const int c = pclIndex(std::floor(5 * ((f3 + 1.0) * 0.5)));
  return a + 5 * b + 25 * c;
}

}  // namespace

TEST(PairFeatures, AtanBinEqualsPclsBinOfAtan2EverywhereIncludingBinEdgesAndSignedZeros) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), expo(-30.0, 3.0), near(-9.0, -2.0);
  const float dPi = 1.0f / (2.0f * static_cast<float>(M_PI));
  int checked = 0, mismatches = 0;
  auto check = [&](float y, float x) {
    ++checked;
    if (pfh::atanBin(y, x) != pfh::angleBin(std::atan2(y, x))) ++mismatches;
  };
  for (int i = 0; i < 1000000; ++i) {  // anywhere, any scale
    const double s = std::pow(10.0, expo(rng));
    check(static_cast<float>(s * unit(rng)), static_cast<float>(s * unit(rng)));
  }
  for (int k = 0; k <= 5; ++k) {  // the effective bin edges (PCL's float 1/(2 pi)) and +-10^-2..10^-9 about them
    const double edge = k / (5.0 * static_cast<double>(dPi)) - M_PI;
    for (int i = 0; i < 200000; ++i) {
      const double a = edge + (unit(rng) < 0 ? -1 : 1) * std::pow(10.0, near(rng));
      const double r = std::pow(10.0, expo(rng));
      check(static_cast<float>(r * std::sin(a)), static_cast<float>(r * std::cos(a)));
    }
  }
  const float specials[] = {0.f, -0.f, 1e-45f, -1e-45f, 1.f, -1.f, 3e38f, -3e38f, kInf, -kInf, kNan};
  for (float y : specials)
    for (float x : specials) check(y, x);
  EXPECT_EQ(mismatches, 0) << "of " << checked;
  // The signed zeros really decide between the first and the last bin.
  EXPECT_EQ(pfh::atanBin(-0.f, -1.f), 0);
  EXPECT_EQ(pfh::atanBin(0.f, -1.f), 4);
}

TEST(PairFeatures, PairBinEqualsPclsComputePairFeaturesBinnedAsPfhEstimation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::uniform_int_distribution<int> grid(-3, 3), pick(0, 7);
  auto randomNormal = [&](int kind) -> Eigen::Vector4f {
    switch (kind) {
      case 0:
        return {0.f, 0.f, 1.f, 0.f};  // a flat seabed: exact zeros in the dot products
      case 1:
        return {kNan, kNan, kNan, 0.f};
      case 2: {
        Eigen::Vector3f v(u(rng), u(rng), u(rng));
        v *= 1.0000002f / v.norm();  // a little longer than 1: |angle| can exceed 1, acos is NaN
        return {v.x(), v.y(), v.z(), 0.f};
      }
      default: {
        Eigen::Vector3f v(u(rng), u(rng), u(rng));
        v.normalize();
        return {v.x(), v.y(), v.z(), 0.f};
      }
    }
  };
  int mismatches = 0, total = 0;
  for (int i = 0; i < 2000000; ++i) {
    const int kind = pick(rng);
    Eigen::Vector4f p1, p2;
    if (kind < 3) {  // integer grid: coincident points, offsets along a normal
      p1 = {0.1f * grid(rng), 0.1f * grid(rng), 0.1f * (grid(rng) % 2), 1.f};
      p2 = {0.1f * grid(rng), 0.1f * grid(rng), 0.1f * (grid(rng) % 2), 1.f};
    } else {
      p1 = {u(rng), u(rng), u(rng), 1.f};
      p2 = {u(rng), u(rng), u(rng), 1.f};
    }
    const Eigen::Vector4f n1 = randomNormal(pick(rng) % 4), n2 = randomNormal(kind == 5 ? 0 : pick(rng) % 4);
    ++total;
    if (pfh::pfhPairBin(p1, n1, p2, n2) != referencePfhBin(p1, n1, p2, n2)) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0) << "of " << total;
}

TEST(PairFeatures, DescriptorsEqualPclOnDuplicatePointsAnExactGridAndOddNormals) {
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;
  const Cloud c = doubledGrid(s);
  ASSERT_FALSE(c.empty());
  // Keypoints on duplicates first, so a degenerate pair opens a keypoint's neighbourhood.
  std::vector<int> kp;
  for (std::size_t i = 0; i < c.size(); i += 11) kp.push_back(static_cast<int>(i));
  for (const char* d : {"PFH", "PFHRGB"}) expectDescriptorsEqualPcl(c, kp, d, s, "the doubled grid");
}

// FeatureCache keeps PFHRGB per keypoint, each described alone, and describes again the
// positions of a list that read colour ratios the keypoints before them left. Through one cache,
// lists in other orders, of other keypoints and with repeats equal PCL's one compute() over each.
TEST(PairFeatures, PfhRgbThroughTheCacheEqualsPclsOneComputeOverAnyList) {
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;
  Cloud c = doubledGrid(s);
  ASSERT_FALSE(c.empty());
  ASSERT_TRUE(estimateNormals(c, s.normals.radiusM).isOk());  // the cache's normals
  std::vector<int> all;
  for (std::size_t i = 0; i < c.size(); i += 5) all.push_back(static_cast<int>(i));
  std::mt19937 rng(5);
  std::vector<int> shuffled = all;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  shuffled.resize(shuffled.size() / 2);
  std::vector<int> reversed(all.rbegin(), all.rend()), sparse, repeats;
  for (std::size_t k = 0; k < all.size(); k += 4) sparse.push_back(all[k]);
  for (std::size_t k = 0; k < 40; ++k) repeats.push_back(all[k % 13]);  // each of 13 about 3 times
  FeatureCache cache(c, c, s);
  for (const auto* list : {&all, &shuffled, &reversed, &sparse, &repeats}) {
    SCOPED_TRACE("list of " + std::to_string(list->size()));
    auto cached = cache.describeKeypoints(0, *list, "PFHRGB");
    auto pcl = computeDescriptors(c, *list, "PFHRGB", s, ExecutionMode::PclSingleThread);
    ASSERT_TRUE(cached.isOk()) << cached.status().message();
    ASSERT_TRUE(pcl.isOk());
    EXPECT_GT(pcl->size(), 0u);
    EXPECT_TRUE(bitIdentical(*cached, *pcl)) << "the cache and PCL's single-threaded class differ";
  }
  // On this grid the carried ratios change rows: keypoints described alone differ from the same
  // keypoints in one compute() over the list (so a cache that skipped the second description
  // would fail above).
  PfhRgbCarries carries;
  auto alone = computePfhRgbAlone(c, all, s, {}, carries);
  auto once = computeDescriptors(c, all, "PFHRGB", s, ExecutionMode::Parallel);
  ASSERT_TRUE(alone.isOk() && once.isOk());
  ASSERT_EQ(alone->size(), once->size());
  std::size_t differ = 0;
  for (std::size_t r = 0; r < once->size(); ++r)
    differ += std::memcmp(alone->data.row(static_cast<Eigen::Index>(r)).data(),
                          once->data.row(static_cast<Eigen::Index>(r)).data(), 250 * sizeof(float)) != 0;
  EXPECT_GT(differ, 0u);
  EXPECT_GT(pfh::carriedInto(carries.uses, carries.left).size(), 0u);
}

TEST(PairFeatures, DescriptorsEqualPclOnRealScans) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  const Cloud bunny = loopscope::test::bunny3mm();
  ASSERT_FALSE(bunny.empty());
  FeatureSettings sb = FeatureSettings::scaled(0.003);
  Cloud withN = bunny;
  ASSERT_TRUE(estimateNormals(withN, sb.normals.radiusM).isOk());
  expectDescriptorsEqualPcl(withN, everyNth(withN.size(), 150), "PFH", sb, "the Stanford bunny (bun000, 3 mm)");

  auto rgbd = loadCloud(realData("open3d_rgb_pair/cloud_bin_0.pcd"));
  ASSERT_TRUE(rgbd.isOk()) << rgbd.status().message();
  const double res = estimateResolution(*rgbd);
  FeatureSettings sr = FeatureSettings::scaled(res);
  Cloud c = *rgbd;
  ASSERT_TRUE(estimateNormals(c, sr.normals.radiusM).isOk());
  for (const char* d : {"PFH", "PFHRGB"})
    expectDescriptorsEqualPcl(c, everyNth(c.size(), 150), d, sr, "Open3D's cloud_bin_0");
}
