// The fine alignment's covariance: it shrinks with overlap, grows with noise, and shows the
// direction a pipe cannot constrain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "loopscope/core/alignment/FineCovariance.hpp"
#include "support/SyntheticSeabed.hpp"

namespace {
using namespace loopscope;

core::Cloud withNoise(core::Cloud c, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, float(sigma));
  for (auto& p : c.points) p += Eigen::Vector3f(n(rng), n(rng), n(rng));
  c.normals.clear();
  return c;
}

core::Cloud croppedX(const core::Cloud& c, float maxX) {
  core::Cloud out;
  for (const auto& p : c.points)
    if (p.x() < maxX) out.points.push_back(p);
  return out;
}

double translationTrace(const core::FineCovariance& c) {
  return c.covariance.bottomRightCorner<3, 3>().trace();
}

TEST(FineCovariance, ShrinksWithOverlap) {
  const core::Cloud target = test::makeSyntheticSeabed();
  const core::Cloud source = withNoise(target, 0.005, 3);
  float x0 = 1e9f;
  for (const auto& p : target.points) x0 = std::min(x0, p.x());
  core::FineCovarianceSettings s;
  s.correlationLengthM = 0.2;
  s.kernelScaleM = 0.025;
  const auto full = core::estimateFineCovariance(source, target, Eigen::Isometry3d::Identity(), s);
  const auto quarter =
      core::estimateFineCovariance(croppedX(source, x0 + 1.25f), target, Eigen::Isometry3d::Identity(), s);
  ASSERT_TRUE(full.valid) << full.reason;
  ASSERT_TRUE(quarter.valid) << quarter.reason;
  EXPECT_GT(full.patches, 3 * quarter.patches);
  EXPECT_LT(translationTrace(full), 0.5 * translationTrace(quarter));
  const double rotFull = full.covariance.topLeftCorner<3, 3>().trace();
  const double rotQuarter = quarter.covariance.topLeftCorner<3, 3>().trace();
  EXPECT_LT(rotFull, 0.5 * rotQuarter);
}

TEST(FineCovariance, GrowsWithNoise) {
  const core::Cloud target = test::makeSyntheticSeabed();
  const auto quiet = core::estimateFineCovariance(withNoise(target, 0.002, 4), target, Eigen::Isometry3d::Identity());
  const auto noisy = core::estimateFineCovariance(withNoise(target, 0.01, 4), target, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(quiet.valid && noisy.valid);
  EXPECT_GT(noisy.residualSigmaM, 2.0 * quiet.residualSigmaM);
  EXPECT_GT(translationTrace(noisy), 4.0 * translationTrace(quiet));
}

TEST(FineCovariance, IsAnisotropicAlongAPipe) {
  // A pipe along x: point-to-plane pairs cannot see a slide along its axis or a roll about it.
  core::Cloud pipe;
  for (float x = -2.f; x <= 2.f; x += 0.02f)
    for (int k = 0; k < 157; ++k) {
      const float a = float(k) * 0.04f;
      pipe.points.emplace_back(x, 0.5f * std::cos(a), 0.5f * std::sin(a));
    }
  const auto c = core::estimateFineCovariance(withNoise(pipe, 0.003, 5), pipe, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(c.valid) << c.reason;
  const core::Vector6d sd = c.standardDeviations();
  EXPECT_GT(sd(3), 100.0 * sd(4)) << "x (along the axis) should be unconstrained";
  EXPECT_GT(sd(3), 100.0 * sd(5));
  EXPECT_GT(sd(0), 100.0 * sd(1)) << "roll about the axis should be unconstrained";
  Eigen::Vector3d dir;
  c.worstTranslationSigmaM(&dir);
  EXPECT_GT(std::abs(dir.x()), 0.99);
}

TEST(FineCovariance, CountsPatchesNotPoints) {
  // The same surface at twice the density is not twice the information.
  const core::Cloud coarse = test::makeSyntheticSeabed();
  test::SeabedSettings fine;
  fine.voxelM = 0.025;
  const core::Cloud dense = test::makeSyntheticSeabed(fine);
  core::FineCovarianceSettings s;
  s.correlationLengthM = 0.2;  // the same patch size for both
  const auto a = core::estimateFineCovariance(withNoise(coarse, 0.005, 6), coarse, Eigen::Isometry3d::Identity(), s);
  const auto b = core::estimateFineCovariance(withNoise(dense, 0.005, 6), dense, Eigen::Isometry3d::Identity(), s);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_GT(b.pairs, 3 * a.pairs);
  EXPECT_NEAR(translationTrace(b) / translationTrace(a), 1.0, 0.5);
}

TEST(FineCovariance, RightPerturbationIsTheAdjoint) {
  // exp(xi_l) T = T exp(xi_r): sample xi_l, map to xi_r by the formula's Ad(T^-1), compare.
  Eigen::Isometry3d T = core::expSE3((core::Vector6d() << 0.3, -0.2, 0.9, 4.0, -1.0, 2.0).finished());
  core::Vector6d xi;
  xi << 0.01, 0.0, 0.0, 0.0, 0.0, 0.0;
  core::Matrix6d C = xi * xi.transpose();
  const core::Matrix6d Cr = core::toRightPerturbation(C, T);
  const core::Vector6d xr = core::logSE3(T.inverse() * core::expSE3(xi) * T);
  EXPECT_LT((Cr - xr * xr.transpose()).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
