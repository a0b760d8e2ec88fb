#pragma once
// Clouds for the feature tests: the synthetic seabed, its rotated (and noisy) copies and the
// voxel-downsampled bunny scan, and an exact grid with duplicated points. Small enough that each
// test takes a few seconds.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "support/SyntheticSeabed.hpp"
#include "support/TestData.hpp"

namespace loopscope::test {

/// A 3 m x 3 m seabed patch at 0.05 m voxels (~4k points), coloured.
inline const core::Cloud& smallSeabed() {
  static const core::Cloud c = [] {
    test::SeabedSettings s;
    s.sizeM = 3.0;
    s.rocks = 10;
    s.seed = 5;
    return test::makeSyntheticSeabed(s);
  }();
  return c;
}

/// T applied to every point (same sampling), plus Gaussian noise of `sigmaM` per axis.
inline core::Cloud movedCopy(const core::Cloud& c, const Eigen::Isometry3d& T, double sigmaM, unsigned seed = 3) {
  core::Cloud out = core::transformCloud(c, T);
  out.normals.clear();
  if (sigmaM > 0) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.f, static_cast<float>(sigmaM));
    for (auto& p : out.points) p += Eigen::Vector3f(n(rng), n(rng), n(rng));
  }
  return out;
}

/// 30 degrees about the vertical plus a shift, as between two passes over the same seabed.
inline Eigen::Isometry3d testMotion() {
  Eigen::Isometry3d T = core::rotationAboutVertical(30.0 * M_PI / 180.0);
  T.translation() = Eigen::Vector3d(0.4, -0.3, 0.05);
  return T;
}

/// bun000 (raw Stanford scan) voxel-downsampled to 3 mm (~3k points); empty without real data.
inline core::Cloud bunny3mm() {
  auto c = core::loadCloud(realData("stanford_bunny_raw/bun000.ply"));
  if (!c) return {};
  auto v = core::voxelDownsample(*c, 0.003);
  return v ? *v : core::Cloud{};
}

/// An exact grid (flat, so many products are exactly zero) with every 7th point doubled
/// (coincident pairs: PFHRGB's degenerate pairs keep the previous pair's colour ratios, also
/// from the previous keypoint) and a bump so not every normal is vertical; some NaN normals and
/// some a little longer than 1.
inline core::Cloud doubledGrid(const core::FeatureSettings& s) {
  core::Cloud c;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const float x = 0.05f * i, y = 0.05f * j;
      const float z = (i > 15 && i < 25 && j > 15 && j < 25) ? 0.02f * static_cast<float>((i - 15) * (25 - i)) : 0.f;
      const int copies = (i * 40 + j) % 7 == 0 ? 2 : 1;
      for (int k = 0; k < copies; ++k) {
        c.points.emplace_back(x, y, z);
        c.colors.push_back({static_cast<std::uint8_t>(i * 6), static_cast<std::uint8_t>(j * 6),
                            static_cast<std::uint8_t>((i + j) % 3 == 0 ? 0 : 200)});
      }
    }
  if (!core::estimateNormals(c, s.normals.radiusM).isOk()) {
    ADD_FAILURE() << "normals of the doubled grid";
    return {};
  }
  for (std::size_t i = 0; i < c.size(); i += 53) c.normals[i] = Eigen::Vector3f::Constant(std::nanf(""));
  for (std::size_t i = 5; i < c.size(); i += 61) c.normals[i] *= 1.0000002f;
  return c;
}

/// Indices 0, s, 2s, ... below `n` (s = n / count, at least 1), at most `count` of them.
inline std::vector<int> everyNth(std::size_t n, std::size_t count) {
  std::vector<int> out;
  for (std::size_t i = 0; i < n && out.size() < count; i += std::max<std::size_t>(1, n / count))
    out.push_back(static_cast<int>(i));
  return out;
}

/// The same keypoints, counts, shape and bits.
inline bool bitIdentical(const core::Descriptors& a, const core::Descriptors& b) {
  return a.keypointIndices == b.keypointIndices && a.invalid == b.invalid && a.requested == b.requested &&
         a.data.rows() == b.data.rows() && a.data.cols() == b.data.cols() &&
         std::memcmp(a.data.data(), b.data.data(), sizeof(float) * static_cast<std::size_t>(a.data.size())) == 0;
}

/// Descriptor `d` of `kp` on `c`, ours (parallel) against PCL's single-threaded class: bit for
/// bit, and more than `minValidFraction` of the keypoints described.
inline void expectDescriptorsEqualPcl(const core::Cloud& c, const std::vector<int>& kp, const std::string& d,
                                      const core::FeatureSettings& s, const std::string& what,
                                      double minValidFraction = 0.0) {
  auto ours = core::computeDescriptors(c, kp, d, s, core::ExecutionMode::Parallel);
  auto pcl = core::computeDescriptors(c, kp, d, s, core::ExecutionMode::PclSingleThread);
  ASSERT_TRUE(ours.isOk()) << ours.status().message();
  ASSERT_TRUE(pcl.isOk()) << pcl.status().message();
  EXPECT_GT(static_cast<double>(ours->size()), minValidFraction * static_cast<double>(kp.size()))
      << d << " on " << what;
  EXPECT_TRUE(bitIdentical(*ours, *pcl)) << d << " on " << what << ": ours and PCL's single-threaded class differ";
}

}  // namespace loopscope::test
