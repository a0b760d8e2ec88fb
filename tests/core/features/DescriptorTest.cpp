// Descriptors: correct matches on a rotated + noisy copy, parallel == single-threaded PCL,
// invalid descriptors dropped and counted.
#include <gtest/gtest.h>

#include <cstring>

#include "loopscope/core/features/FeatureMatching.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope::core;
using namespace loopscope::test;

namespace {

/// Describes the same points of the seabed and of its moved noisy copy, matches them, and
/// returns the fraction of matches within 2 voxels (0.1 m) of the true correspondence.
double correctMatchFraction(const std::string& descriptor, std::size_t* matches = nullptr, double* chance = nullptr) {
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  const Eigen::Isometry3d T = testMotion();
  Cloud a = smallSeabed();
  Cloud b = movedCopy(a, T, 0.005);
  const std::vector<int> kp = everyNth(a.size(), 250);
  auto da = computeDescriptors(a, kp, descriptor, s);
  auto db = computeDescriptors(b, kp, descriptor, s);
  EXPECT_TRUE(da.isOk()) << da.status().message();
  EXPECT_TRUE(db.isOk()) << db.status().message();
  if (!da || !db) return 0.0;
  const auto corr = matchDescriptors(*da, *db, s.matching);
  if (matches) *matches = corr.size();
  std::size_t good = 0;
  for (const auto& c : corr) {
    const Eigen::Vector3d p = T * a.points[static_cast<std::size_t>(c.sourceIndex)].cast<double>();
    good += (p - b.points[static_cast<std::size_t>(c.targetIndex)].cast<double>()).norm() < 0.1 ? 1 : 0;
  }
  if (chance) {
    // A random target keypoint is within 0.1 m of the truth with this probability.
    std::size_t near = 0;
    for (int i : kp) {
      const Eigen::Vector3d p = T * a.points[static_cast<std::size_t>(i)].cast<double>();
      for (int j : db->keypointIndices) near += (p - b.points[static_cast<std::size_t>(j)].cast<double>()).norm() < 0.1;
    }
    *chance = static_cast<double>(near) / static_cast<double>(kp.size() * db->size());
  }
  return corr.empty() ? 0.0 : static_cast<double>(good) / static_cast<double>(corr.size());
}

void expectWellAboveChance(const std::string& d, double minFraction) {
  std::size_t n = 0;
  double chance = 0.0;
  const double f = correctMatchFraction(d, &n, &chance);
  ::testing::Test::RecordProperty("correct_match_pct", static_cast<int>(100 * f));
  std::cout << "[ info ] " << d << ": " << n << " mutual matches, correct fraction " << f << " (chance " << chance
            << ")\n";
  EXPECT_GE(n, 10u) << d;
  EXPECT_GE(f, minFraction) << d;
  EXPECT_GE(f, 10 * chance) << d;
}

void expectParallelIdentical(const std::string& d, bool someNanNormals = true) {
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;  // chunks even on one core
  Cloud c = smallSeabed();
  ASSERT_TRUE(estimateNormals(c, s.normals.radiusM).isOk());
  // A few NaN normals: 3DSC then skips the x-axis draw, which the chunks must account for.
  // Without them 3DSC counts the draws without searching (every keypoint reaches the x-axis).
  if (someNanNormals) {
    for (std::size_t i = 0; i < c.size(); i += 97) c.normals[i] = Eigen::Vector3f::Constant(std::nanf(""));
  } else {
    for (const auto& n : c.normals) ASSERT_TRUE(n.allFinite());
  }
  const std::vector<int> kp = everyNth(c.size(), 120);
  auto par = computeDescriptors(c, kp, d, s, ExecutionMode::Parallel);
  auto ref = computeDescriptors(c, kp, d, s, ExecutionMode::PclSingleThread);
  ASSERT_TRUE(par.isOk()) << par.status().message();
  ASSERT_TRUE(ref.isOk()) << ref.status().message();
  EXPECT_GT(par->size(), kp.size() / 2);
  EXPECT_TRUE(bitIdentical(*par, *ref)) << d << ": parallel and single-threaded PCL differ";
}

}  // namespace

TEST(Descriptor, PfhMatchesARotatedNoisyCopyWellAboveChance) {
  expectWellAboveChance("PFH", 0.3);
}
TEST(Descriptor, PfhrgbMatchesARotatedNoisyCopyWellAboveChance) {
  expectWellAboveChance("PFHRGB", 0.3);
}
TEST(Descriptor, ShotMatchesARotatedNoisyCopyWellAboveChance) {
  expectWellAboveChance("SHOT", 0.3);
}
TEST(Descriptor, CshotMatchesARotatedNoisyCopyWellAboveChance) {
  expectWellAboveChance("CSHOT", 0.3);
}
TEST(Descriptor, ThreeDscMatchesARotatedNoisyCopyWellAboveChance) {
  expectWellAboveChance("3DSC", 0.1);
}
TEST(Descriptor, UscMatchesARotatedNoisyCopyWellAboveChance) {
  expectWellAboveChance("USC", 0.3);
}
TEST(Descriptor, FpfhMatchesARotatedNoisyCopyWellAboveChance) {
  expectWellAboveChance("FPFH", 0.3);
}

TEST(Descriptor, PfhParallelIsBitIdenticalToSingleThreadedPcl) {
  expectParallelIdentical("PFH");
}
TEST(Descriptor, PfhrgbParallelIsBitIdenticalToSingleThreadedPcl) {
  expectParallelIdentical("PFHRGB");
}
TEST(Descriptor, ThreeDscParallelIsBitIdenticalToSingleThreadedPcl) {
  expectParallelIdentical("3DSC");
}
TEST(Descriptor, ThreeDscParallelIsBitIdenticalToSingleThreadedPclWithEveryNormalFinite) {
  expectParallelIdentical("3DSC", false);
}
TEST(Descriptor, ShotParallelIsBitIdenticalToSingleThreadedPcl) {
  expectParallelIdentical("SHOT");
}
TEST(Descriptor, CshotParallelIsBitIdenticalToSingleThreadedPcl) {
  expectParallelIdentical("CSHOT");
}
TEST(Descriptor, UscParallelIsBitIdenticalToSingleThreadedPcl) {
  expectParallelIdentical("USC");
}
TEST(Descriptor, FpfhParallelIsBitIdenticalToSingleThreadedPcl) {
  expectParallelIdentical("FPFH");
}

TEST(Descriptor, ThreeDscIsReproducibleAcrossCalls) {
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  const std::vector<int> kp = everyNth(smallSeabed().size(), 60);
  auto a = computeDescriptors(smallSeabed(), kp, "3DSC", s);
  auto b = computeDescriptors(smallSeabed(), kp, "3DSC", s);
  ASSERT_TRUE(a.isOk() && b.isOk());
  EXPECT_TRUE(bitIdentical(*a, *b));
  FeatureSettings other = s;
  other.sc3d.seed = 777;  // a different seed changes the reference axes
  auto c = computeDescriptors(smallSeabed(), kp, "3DSC", other);
  ASSERT_TRUE(c.isOk());
  EXPECT_FALSE(bitIdentical(*a, *c));
}

TEST(Descriptor, UndefinedReferenceFramesAreDroppedAndCounted) {
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.shot.radiusM = 1e-4;  // no neighbours but the point itself: no reference frame
  const std::vector<int> kp = everyNth(smallSeabed().size(), 50);
  auto d = computeDescriptors(smallSeabed(), kp, "SHOT", s);
  ASSERT_TRUE(d.isOk()) << d.status().message();
  EXPECT_EQ(d->size(), 0u);
  EXPECT_EQ(d->invalid, kp.size());
  EXPECT_EQ(d->requested, kp.size());
}

TEST(Descriptor, DimensionsAreThoseOfPcl) {
  const std::vector<int> kp{10, 20};
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  for (const auto& [name, dim] : std::vector<std::pair<std::string, int>>{{"PFH", 125},
                                                                          {"PFHRGB", 250},
                                                                          {"SHOT", 352},
                                                                          {"CSHOT", 1344},
                                                                          {"3DSC", 1980},
                                                                          {"USC", 1960},
                                                                          {"FPFH", 33}}) {
    auto d = computeDescriptors(smallSeabed(), kp, name, s);
    ASSERT_TRUE(d.isOk()) << name << ": " << d.status().message();
    EXPECT_EQ(d->dimension, dim) << name;
    EXPECT_EQ(d->data.cols(), dim) << name;
  }
}
