// Keypoint repeatability under a known rotation about the vertical axis, on the synthetic
// seabed and the real bunny scan, for every detector.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope::core;
using namespace loopscope::test;

namespace {

struct Repeatability {
  std::size_t source = 0, target = 0, repeated = 0;
  /// Re-found keypoints over the larger of the two counts: extra keypoints on either side count
  /// against the detector.
  double rate() const {
    return source ? static_cast<double>(repeated) / static_cast<double>(std::max(source, target)) : 0.0;
  }
};

/// Fraction of keypoints found again (within `tolM`) on the rotated copy of the cloud.
Repeatability repeatability(const Cloud& cloud, const std::string& detector, const FeatureSettings& s, double tolM) {
  Cloud a = cloud;
  a.normals.clear();
  const Eigen::Isometry3d T = testMotion();
  Cloud b = movedCopy(a, T, 0.0);
  EXPECT_TRUE(estimateNormals(a, s.normals.radiusM).isOk());
  EXPECT_TRUE(estimateNormals(b, s.normals.radiusM).isOk());
  auto ka = detectKeypoints(a, detector, s);
  auto kb = detectKeypoints(b, detector, s);
  EXPECT_TRUE(ka.isOk()) << ka.status().message();
  EXPECT_TRUE(kb.isOk()) << kb.status().message();
  Repeatability r;
  if (!ka || !kb) return r;
  r.source = ka->size();
  r.target = kb->size();
  for (int i : ka->indices) {
    const Eigen::Vector3f p = (T * a.points[static_cast<std::size_t>(i)].cast<double>()).cast<float>();
    for (int j : kb->indices) {
      if ((b.points[static_cast<std::size_t>(j)] - p).norm() < tolM) {
        ++r.repeated;
        break;
      }
    }
  }
  return r;
}

void expectRepeatable(const std::string& detector, double minRate, bool bunny = true) {
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  const Repeatability sea = repeatability(smallSeabed(), detector, s, 0.05);
  ::testing::Test::RecordProperty("seabed_keypoints", static_cast<int>(sea.source));
  ::testing::Test::RecordProperty("seabed_repeatability_pct", static_cast<int>(100 * sea.rate()));
  std::cout << "[ info ] " << detector << " seabed: " << sea.source << "/" << sea.target << " keypoints, repeatability "
            << sea.rate() << "\n";
  EXPECT_GE(sea.source, 5u) << detector << " found too few keypoints on the seabed";
  EXPECT_GE(sea.rate(), minRate) << detector << " on the seabed";
  if (!bunny || !std::filesystem::exists(realData("README.md"))) return;
  const Cloud bun = bunny3mm();
  ASSERT_FALSE(bun.empty());
  const FeatureSettings sb = FeatureSettings::scaled(0.003);
  const Repeatability rb = repeatability(bun, detector, sb, 0.003);
  ::testing::Test::RecordProperty("bunny_repeatability_pct", static_cast<int>(100 * rb.rate()));
  std::cout << "[ info ] " << detector << " bunny: " << rb.source << "/" << rb.target << " keypoints, repeatability "
            << rb.rate() << "\n";
  EXPECT_GE(rb.source, 5u) << detector << " found too few keypoints on the bunny";
  EXPECT_GE(rb.rate(), minRate) << detector << " on the bunny";
}

}  // namespace

// A rigid rotation about z keeps the sampling, so rotation-invariant detectors find the same
// points again. Measured (seabed / bunny): ISS 1.0/1.0, Harris3D 0.93/1.0, Noble3D, Lowe3D,
// Tomasi3D 1.0/1.0, Curvature3D 0.99/1.0, Harris6D 0.95 (seabed) / 0.96 (real coloured scan),
// SUSAN3D 1.0/1.0. SIFT3D is recorded with a floor: ~0.27/0.29, because PCL downsamples each
// scale on an axis-aligned voxel grid, which a rotation changes.
TEST(KeypointDetector, IssIsRepeatableUnderVerticalRotation) {
  expectRepeatable("ISS", 0.9);
}
TEST(KeypointDetector, Harris3DIsRepeatableUnderVerticalRotation) {
  expectRepeatable("Harris3D", 0.9);
}
TEST(KeypointDetector, Noble3DIsRepeatableUnderVerticalRotation) {
  expectRepeatable("Noble3D", 0.9);
}
TEST(KeypointDetector, Lowe3DIsRepeatableUnderVerticalRotation) {
  expectRepeatable("Lowe3D", 0.9);
}
TEST(KeypointDetector, Tomasi3DIsRepeatableUnderVerticalRotation) {
  expectRepeatable("Tomasi3D", 0.9);
}
TEST(KeypointDetector, Curvature3DIsRepeatableUnderVerticalRotation) {
  expectRepeatable("Curvature3D", 0.9);
}
TEST(KeypointDetector, Curvature3DRespondsToTheSurfacesCurvature) {
  // PCL's curvature response reads pcl::Normal::curvature. Our shared normals did not carry it,
  // so every response was 0, no point stood out and the "keypoints" were a thinned copy of the
  // cloud (2019 of the 16,868 points of demo lc005). Now: real responses, a few maxima.
  Cloud c = smallSeabed();
  ASSERT_TRUE(estimateNormals(c, 0.15).isOk());
  auto k = detectKeypoints(c, "Curvature3D", FeatureSettings::scaled(0.05));
  ASSERT_TRUE(k.isOk()) << k.status().message();
  ASSERT_GT(k->size(), 0u);
  EXPECT_LT(k->size(), c.size() / 20) << "keypoints should be local maxima, not the cloud";
  const float top = *std::max_element(k->responses.begin(), k->responses.end());
  EXPECT_GT(top, 0.0f);
  // Each keypoint's response is the surface variation where it sits: a rock's flank, not flat sand.
  auto curvature = surfaceCurvature(c, FeatureSettings::scaled(0.05).normals.radiusM);
  ASSERT_TRUE(curvature.isOk());
  std::vector<float> all = *curvature;
  std::sort(all.begin(), all.end());
  const float median = all[all.size() / 2];
  std::size_t above = 0;
  for (float r : k->responses) above += r > median;
  EXPECT_GT(above, k->size() * 3 / 4);
}
TEST(KeypointDetector, Harris6DIsRepeatableUnderVerticalRotation) {
  expectRepeatable("Harris6D", 0.9, false);
}
TEST(KeypointDetector, SusanIsRepeatableUnderVerticalRotation) {
  expectRepeatable("SUSAN3D", 0.9);
}
TEST(KeypointDetector, SiftRepeatsPartlyUnderVerticalRotation) {
  expectRepeatable("SIFT3D", 0.2);
}

TEST(KeypointDetector, Harris6DRepeatsOnTheRealColouredScan) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  auto c = loadCloud(realData("open3d_rgb_pair/cloud_bin_0.pcd"));
  ASSERT_TRUE(c.isOk());
  const double res = estimateResolution(*c);
  const Repeatability r = repeatability(*c, "Harris6D", FeatureSettings::scaled(res), res);
  std::cout << "[ info ] Harris6D open3d: " << r.source << " keypoints, repeatability " << r.rate() << "\n";
  EXPECT_GE(r.source, 5u);
  EXPECT_GE(r.rate(), 0.9);
}

TEST(KeypointDetector, KeypointsAreSortedUniqueSubmapIndices) {
  Cloud c = smallSeabed();
  ASSERT_TRUE(estimateNormals(c, 0.15).isOk());
  for (const auto& d : {"Harris3D", "SIFT3D"}) {  // both move points (refine, voxel centroids)
    auto k = detectKeypoints(c, d, FeatureSettings::scaled(0.05));
    ASSERT_TRUE(k.isOk()) << k.status().message();
    ASSERT_FALSE(k->indices.empty());
    EXPECT_EQ(k->indices.size(), k->responses.size());
    for (std::size_t i = 0; i < k->indices.size(); ++i) {
      EXPECT_GE(k->indices[i], 0);
      EXPECT_LT(static_cast<std::size_t>(k->indices[i]), c.size());
      if (i > 0) {
        EXPECT_LT(k->indices[i - 1], k->indices[i]);
      }
    }
  }
}

// PCL 1.13's Harris6D (parallel response loop) and SUSAN (non-maximum step) gave different
// keypoints from run to run; both are worked around in core. Every detector must be stable.
TEST(KeypointDetector, EveryDetectorGivesTheSameKeypointsTwice) {
  Cloud c = smallSeabed();
  ASSERT_TRUE(estimateNormals(c, 0.15).isOk());
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  for (const auto& d : detectorNames()) {
    auto a = detectKeypoints(c, d, s);
    auto b = detectKeypoints(c, d, s);
    ASSERT_TRUE(a.isOk() && b.isOk()) << d;
    EXPECT_EQ(a->indices, b->indices) << d;
  }
}

TEST(KeypointDetector, MultiThreadedDetectorsMatchSingleThreadedPcl) {
  Cloud c = smallSeabed();
  ASSERT_TRUE(estimateNormals(c, 0.15).isOk());
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;
  for (const auto& d : {"ISS", "Harris3D", "Tomasi3D", "Curvature3D"}) {
    auto par = detectKeypoints(c, d, s, ExecutionMode::Parallel);
    auto ref = detectKeypoints(c, d, s, ExecutionMode::PclSingleThread);
    ASSERT_TRUE(par.isOk() && ref.isOk()) << d;
    EXPECT_EQ(par->indices, ref->indices) << d;
  }
}

/// `detector` as core runs it finds PCL's own class's keypoints and responses, bit for bit.
void expectSameAsPcl(const Cloud& c, const std::string& detector, const FeatureSettings& s, const std::string& what) {
  auto ours = detectKeypoints(c, detector, s, ExecutionMode::Parallel);
  auto pcl = detectKeypoints(c, detector, s, ExecutionMode::PclSingleThread);
  ASSERT_TRUE(ours.isOk() && pcl.isOk()) << what;
  EXPECT_GT(ours->size(), 0u) << what;
  EXPECT_EQ(ours->indices, pcl->indices) << what;
  ASSERT_EQ(ours->responses.size(), pcl->responses.size()) << what;
  EXPECT_EQ(0, std::memcmp(ours->responses.data(), pcl->responses.data(), sizeof(float) * ours->responses.size()))
      << what;
}

// SIFT3D searches with our NanoKdTree instead of the FLANN tree PCL's SIFTKeypoint makes for
// itself (ExecutionMode::PclSingleThread keeps PCL's): the same keypoints and scales, bit for
// bit, on colour intensity, on height and on a real scan.
TEST(KeypointDetector, Sift3dOnOurTreeEqualsSift3dOnPclsOwnTree) {
  auto expectSame = [](const Cloud& c, const FeatureSettings& s, const std::string& what) {
    expectSameAsPcl(c, "SIFT3D", s, what);
  };
  FeatureSettings s = FeatureSettings::scaled(0.05);
  expectSame(smallSeabed(), s, "the seabed, colour intensity");
  s.sift.intensitySource = 2;  // height
  expectSame(smallSeabed(), s, "the seabed, height");
  // An exact grid, bumped: the 25 nearest tie at every octave's regular voxel centres, so the
  // second search of a point is not answered from its first (SiftTree) but searched.
  Cloud grid;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) {
      const float x = 0.05f * static_cast<float>(i), y = 0.05f * static_cast<float>(j);
      grid.points.emplace_back(x, y, 0.2f * std::sin(2.f * x) * std::cos(3.f * y));
    }
  expectSame(grid, s, "an exact grid, height");
  if (!std::filesystem::exists(realData("README.md"))) return;
  expectSame(bunny3mm(), FeatureSettings::scaled(0.003), "the Stanford bunny");
}

// Harris6D estimates its normals and intensity gradients on FlannKdTree, single-threaded,
// instead of on the FLANN trees PCL's HarrisKeypoint6D makes for itself with the gradient
// estimator's OpenMP team (ExecutionMode::PclSingleThread keeps PCL's): the same keypoints and
// responses, bit for bit, with the default settings, without suppression or refinement, and
// on a real coloured scan.
TEST(KeypointDetector, Harris6DOnOurTreesEqualsHarris6DOnPclsOwnTrees) {
  auto expectSame = [](const Cloud& c, const FeatureSettings& s, const std::string& what) {
    expectSameAsPcl(c, "Harris6D", s, what);
  };
  Cloud seabed = smallSeabed();
  ASSERT_TRUE(estimateNormals(seabed, 0.15).isOk());
  FeatureSettings s = FeatureSettings::scaled(0.05);
  expectSame(seabed, s, "the seabed");
  s.harris6d.refine = false;
  expectSame(seabed, s, "the seabed, corners not refined");
  s.harris6d.nonMaxSuppression = false;
  expectSame(seabed, s, "the seabed, every response");
  LOOPSCOPE_REQUIRE_REAL_DATA();
  auto c = loadCloud(realData("open3d_rgb_pair/cloud_bin_0.pcd"));
  ASSERT_TRUE(c.isOk());
  const double res = estimateResolution(*c);
  ASSERT_TRUE(estimateNormals(*c, FeatureSettings::scaled(res).normals.radiusM).isOk());
  expectSame(*c, FeatureSettings::scaled(res), "the Open3D coloured scan");
}
