// SharedNeighbours (core/src/cloud/SharedNeighbours.hpp): neighbour lists made once per cloud and
// radius, answered by every sorted NanoKdTree on the same points inside a scope. The answers are
// the tree's own, the lists are used only where they apply, and the detectors that share them
// find the keypoints they find alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"
#include "cloud/SharedNeighbours.hpp"
#include "features/DetectorNeighbours.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureCache.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope::core;
using loopscope::test::smallSeabed;

namespace {

/// The seabed with one point made NaN (the lists skip it as the tree does).
Cloud seabedWithNaN() {
  Cloud c = smallSeabed();
  c.points[5].x() = std::nanf("");
  return c;
}

/// Lists of `cloud` with every entry replaced by point 0 at squared distance `d2` (42: beyond any
/// radius asked here): whatever a tree answers from them is recognisable.
std::shared_ptr<const SharedNeighbours> markedLists(const Cloud& cloud, double radius, float d2 = 42.f) {
  TreePoints points;
  points.pack(*pcl_convert::toXYZ(cloud), nullptr);
  std::vector<std::size_t> offsets(cloud.size() + 1);
  for (std::size_t i = 0; i <= cloud.size(); ++i) offsets[i] = i;
  return std::make_shared<const SharedNeighbours>(std::move(points), radius, std::move(offsets),
                                                  pcl::Indices(cloud.size(), 0), std::vector<float>(cloud.size(), d2));
}

}  // namespace

TEST(SharedNeighbours, ListsAnswerWhatTheSortedTreeAnswers) {
  const Cloud c = seabedWithNaN();
  const double radius = static_cast<float>(0.2);
  const auto lists = buildSharedNeighbours(c, radius, std::size_t(1) << 30, CancelToken{});
  ASSERT_TRUE(lists);
  EXPECT_EQ(lists->cloudSize(), c.size());
  EXPECT_GT(lists->entries(), 10 * c.size());

  const auto xyz = pcl_convert::toXYZ(c);
  NanoKdTree<pcl::PointXYZ> plain(true);
  plain.setInputCloud(xyz);
  const SharedNeighboursScope scope({lists});
  NanoKdTree<pcl::PointXYZ> shared(true);
  shared.setInputCloud(xyz);
  pcl::Indices a, b;
  std::vector<float> da, db;
  // Its own radius, and smaller ones (a prefix of each list), bounded or not.
  for (double r : {radius, 0.2, 0.15, 0.1, 0.05, 1e-4}) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      for (unsigned maxNn : {0u, 1u, 7u}) {
        const int na = plain.radiusSearch((*xyz)[i], r, a, da, maxNn);
        const int nb = shared.radiusSearch(static_cast<pcl::index_t>(i), r, b, db, maxNn);
        ASSERT_EQ(na, nb) << i << " at " << r;
        ASSERT_EQ(a, b) << i << " at " << r;
        ASSERT_EQ(da, db) << i << " at " << r;
      }
    }
  }
}

TEST(SharedNeighbours, UsedOnlyForTheSamePointsRadiusOrderAndOwnPoints) {
  const Cloud c = smallSeabed();
  const double radius = 0.2;
  const SharedNeighboursScope scope({markedLists(c, radius)});
  const auto xyz = pcl_convert::toXYZ(c);
  pcl::Indices idx;
  std::vector<float> d2;

  NanoKdTree<pcl::PointXYZ> sorted(true);
  sorted.setInputCloud(xyz);
  ASSERT_EQ(1, sorted.radiusSearch(3, radius, idx, d2));  // by index: from the lists
  EXPECT_EQ(42.f, d2[0]);
  ASSERT_EQ(1, sorted.radiusSearch((*xyz)[3], radius, idx, d2));  // a reference into the cloud
  EXPECT_EQ(42.f, d2[0]);

  const pcl::PointXYZ copy = (*xyz)[3];  // the same coordinates elsewhere: searched
  EXPECT_GT(sorted.radiusSearch(copy, radius, idx, d2), 1);
  EXPECT_EQ(0.f, d2[0]);
  EXPECT_EQ(0, sorted.radiusSearch(3, 0.19, idx, d2));  // smaller: the lists' prefix (none below 42)
  EXPECT_GT(sorted.radiusSearch(3, 0.25, idx, d2), 1);  // larger: searched
  EXPECT_EQ(0.f, d2[0]);

  NanoKdTree<pcl::PointXYZ> unsorted(false);
  unsorted.setInputCloud(xyz);
  EXPECT_GT(unsorted.radiusSearch(3, radius, idx, d2), 1);

  Cloud moved = c;
  moved.points[10].z() += 1e-3f;  // other points: the lists do not apply
  const auto other = pcl_convert::toXYZ(moved);
  NanoKdTree<pcl::PointXYZ> elsewhere(true);
  elsewhere.setInputCloud(other);
  EXPECT_GT(elsewhere.radiusSearch(3, radius, idx, d2), 1);

  // A prefix whose last distance is within 1e-4 of the smaller bound: the tree is asked (its float
  // pruning could have dropped that point, SharedNeighbours::copy).
  {
    const auto bound = static_cast<float>(0.19 * 0.19);
    const SharedNeighboursScope nearBound({markedLists(c, radius, bound * (1.f - 1e-5f))});
    NanoKdTree<pcl::PointXYZ> tree(true);
    tree.setInputCloud(xyz);
    EXPECT_GT(tree.radiusSearch(3, 0.19, idx, d2), 1);
    EXPECT_EQ(0.f, d2[0]);
    ASSERT_EQ(1, tree.radiusSearch(3, 0.195, idx, d2));  // farther from that bound: the lists
    EXPECT_EQ(bound * (1.f - 1e-5f), d2[0]);
  }

  // Colour points with the same coordinates: the same tree, so the lists apply.
  NanoKdTree<pcl::PointXYZRGB> coloured(true);
  coloured.setInputCloud(pcl_convert::toXYZRGB(c));
  ASSERT_EQ(1, coloured.radiusSearch(3, radius, idx, d2));
  EXPECT_EQ(42.f, d2[0]);
}

TEST(SharedNeighbours, CancelledOrTooLargeMakesNoLists) {
  const Cloud c = smallSeabed();
  CancelToken cancelled;
  cancelled.cancel();
  EXPECT_FALSE(buildSharedNeighbours(c, 0.2, std::size_t(1) << 30, cancelled));
  EXPECT_FALSE(buildSharedNeighbours(c, 0.2, 100, CancelToken{}));
  EXPECT_FALSE(buildSharedNeighbours(Cloud{}, 0.2, std::size_t(1) << 30, CancelToken{}));
}

// The normals and every detector give the same normals, keypoints and responses inside a scope
// holding the lists they share, as alone: what lets the repeatability protocol share them.
TEST(SharedNeighbours, DetectorsSharingListsFindWhatTheyFindAlone) {
  Cloud c = seabedWithNaN();
  ASSERT_TRUE(estimateNormals(c, 0.15).isOk());
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  const auto lists = features::shareDetectorNeighbours(c, detectorNames(), s, false, CancelToken{});
  ASSERT_EQ(1u, lists.size());
  EXPECT_EQ(s.iss.salientRadiusM, lists.front()->radius());  // the largest: answers the others
  // The normals too (the study makes them inside the scope).
  Cloud withLists = c;
  {
    const SharedNeighboursScope scope(lists);
    ASSERT_TRUE(estimateNormals(withLists, 0.15).isOk());
  }
  ASSERT_EQ(c.normals.size(), withLists.normals.size());
  EXPECT_EQ(0, std::memcmp(c.normals.data(), withLists.normals.data(), sizeof(Eigen::Vector3f) * c.normals.size()));
  for (const auto& d : detectorNames()) {
    auto alone = detectKeypoints(c, d, s);
    const SharedNeighboursScope scope(lists);
    auto shared = detectKeypoints(c, d, s);
    ASSERT_TRUE(alone.isOk() && shared.isOk()) << d;
    EXPECT_GT(alone->size(), 0u) << d;
    EXPECT_EQ(alone->indices, shared->indices) << d;
    EXPECT_EQ(alone->responses, shared->responses) << d;
  }
}

// A FeatureCache told its detectors (as the study's loop-closure unit tells it) shares each
// side's lists among them and its normals: every pair's keypoints and matches are those of a
// cache that searches alone.
TEST(SharedNeighbours, FeatureCacheSharingListsMatchesAsWithout) {
  const Cloud source = seabedWithNaN();
  const Cloud target = loopscope::test::movedCopy(source, loopscope::test::testMotion(), 0.002);
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  FeatureCache alone(source, target, s), sharing(source, target, s);
  sharing.shareNeighbours(detectorNames());
  for (const auto& d : detectorNames()) {
    auto a = alone.match(d, "FPFH");
    auto b = sharing.match(d, "FPFH");
    ASSERT_EQ(a.isOk(), b.isOk()) << d;
    if (!a) continue;
    EXPECT_EQ(a->source.keypoints.indices, b->source.keypoints.indices) << d;
    EXPECT_EQ(a->target.keypoints.indices, b->target.keypoints.indices) << d;
    ASSERT_EQ(a->correspondences.size(), b->correspondences.size()) << d;
    for (std::size_t i = 0; i < a->correspondences.size(); ++i) {
      EXPECT_EQ(a->correspondences[i].sourceIndex, b->correspondences[i].sourceIndex) << d;
      EXPECT_EQ(a->correspondences[i].targetIndex, b->correspondences[i].targetIndex) << d;
      EXPECT_EQ(a->correspondences[i].distance, b->correspondences[i].distance) << d;
    }
  }
}
