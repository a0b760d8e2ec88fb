// NanoKdTree (core/src/NanoKdTree.hpp), the search tree every stage uses, answers exactly what
// PCL's FLANN tree answers: the same neighbours with the same squared distances, on a cloud
// with NaN points, on a subset given by indices, for k-NN, radius and bounded radius search.
#include <gtest/gtest.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <map>
#include <random>

#include "cloud/FlannKdTree.hpp"
#include "cloud/NanoKdTree.hpp"

using loopscope::core::NanoKdTree;

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr randomCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  auto c = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (std::size_t i = 0; i < n; ++i) {
    // A grid-ish part (many equal distances) and a random part.
    if (i % 3 == 0)
      c->push_back(pcl::PointXYZ(0.05f * static_cast<float>(i % 20), 0.05f * static_cast<float>((i / 20) % 20), 0.f));
    else
      c->push_back(pcl::PointXYZ(u(rng), u(rng), 0.2f * u(rng)));
  }
  for (std::size_t i = 7; i < n; i += 101) (*c)[i].x = std::nanf("");
  c->is_dense = false;
  return c;
}

/// index -> squared distance, for an order-free comparison.
std::map<int, float> asMap(const pcl::Indices& idx, const std::vector<float>& d2) {
  std::map<int, float> m;
  for (std::size_t i = 0; i < idx.size(); ++i) m[idx[i]] = d2[i];
  return m;
}

void expectSameAnswers(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const pcl::IndicesConstPtr& subset) {
  pcl::search::KdTree<pcl::PointXYZ> flann(false);
  NanoKdTree<pcl::PointXYZ> nano(false);
  flann.setInputCloud(cloud, subset);
  nano.setInputCloud(cloud, subset);
  pcl::Indices a, b;
  std::vector<float> da, db;
  std::size_t nonEmpty = 0;
  for (std::size_t q = 0; q < cloud->size(); q += 13) {
    const auto& p = (*cloud)[q];
    if (!std::isfinite(p.x)) {
      EXPECT_EQ(nano.radiusSearch(p, 0.2, b, db), 0);  // a NaN query finds nothing
      continue;
    }
    for (double r : {0.03, 0.11, 0.4}) {
      flann.radiusSearch(p, r, a, da);
      nano.radiusSearch(p, r, b, db);
      EXPECT_EQ(asMap(a, da), asMap(b, db)) << "radius " << r << " around point " << q;
      nonEmpty += a.empty() ? 0 : 1;
    }
    for (int k : {1, 5, 40}) {
      flann.nearestKSearch(p, k, a, da);
      nano.nearestKSearch(p, k, b, db);
      ASSERT_EQ(a.size(), b.size()) << "k " << k;
      EXPECT_EQ(da, db) << "k " << k << " around point " << q;  // ascending, so equal as lists
      for (std::size_t i = 1; i < db.size(); ++i) EXPECT_LE(db[i - 1], db[i]);
    }
    // Bounded radius search: the max_nn closest (both trees), as sets of distances.
    flann.radiusSearch(p, 0.4, a, da, 7);
    nano.radiusSearch(p, 0.4, b, db, 7);
    std::sort(da.begin(), da.end());
    std::sort(db.begin(), db.end());
    EXPECT_EQ(da, db) << "max_nn around point " << q;
  }
  EXPECT_GT(nonEmpty, 20u);
}

}  // namespace

TEST(NanoKdTree, AnswersWhatPclsFlannTreeAnswersOnACloudWithNans) {
  expectSameAnswers(randomCloud(3000, 1), nullptr);
}

TEST(NanoKdTree, AnswersWhatPclsFlannTreeAnswersOnASubsetByIndices) {
  auto cloud = randomCloud(3000, 2);
  auto subset = pcl::make_shared<pcl::Indices>();
  for (int i = 0; i < 3000; i += 2) subset->push_back(i);
  expectSameAnswers(cloud, subset);
  NanoKdTree<pcl::PointXYZ> nano;
  nano.setInputCloud(cloud, subset);
  pcl::Indices b;
  std::vector<float> db;
  ASSERT_GT(nano.radiusSearch((*cloud)[10], 0.5, b, db), 0);
  for (int i : b) EXPECT_EQ(i % 2, 0) << "an index outside the subset";
}

TEST(NanoKdTree, SortedRadiusResultsAscendAndAnEmptyTreeFindsNothing) {
  auto cloud = randomCloud(2000, 3);
  NanoKdTree<pcl::PointXYZ> sorted(true);
  sorted.setInputCloud(cloud);
  pcl::Indices b;
  std::vector<float> db;
  ASSERT_GT(sorted.radiusSearch((*cloud)[0], 0.5, b, db), 10);
  for (std::size_t i = 1; i < db.size(); ++i) EXPECT_LE(db[i - 1], db[i]);
  NanoKdTree<pcl::PointXYZ> empty;
  empty.setInputCloud(pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>());
  EXPECT_EQ(empty.radiusSearch(pcl::PointXYZ(0, 0, 0), 1.0, b, db), 0);
  EXPECT_EQ(empty.nearestKSearch(pcl::PointXYZ(0, 0, 0), 3, b, db), 0);
  EXPECT_TRUE(b.empty());
}

// Sorted radius results equal PCL's sorted tree as lists: ascending distance, equal distances by
// index (the grid part of the cloud has many), so sums over them follow the same order.
TEST(NanoKdTree, SortedRadiusResultsAreInPclsSortedOrderTiesIncluded) {
  auto cloud = randomCloud(3000, 4);
  pcl::search::KdTree<pcl::PointXYZ> flann(true);
  NanoKdTree<pcl::PointXYZ> nano(true);
  flann.setInputCloud(cloud);
  nano.setInputCloud(cloud);
  pcl::Indices a, b;
  std::vector<float> da, db;
  std::size_t ties = 0;
  for (std::size_t q = 0; q < cloud->size(); q += 7) {
    if (!std::isfinite((*cloud)[q].x)) continue;
    for (double r : {0.06, 0.21}) {
      flann.radiusSearch((*cloud)[q], r, a, da);
      nano.radiusSearch((*cloud)[q], r, b, db);
      ASSERT_EQ(a, b) << "radius " << r << " around point " << q;
      ASSERT_EQ(da, db);
      for (std::size_t i = 1; i < da.size(); ++i) ties += da[i] == da[i - 1] ? 1 : 0;
    }
  }
  EXPECT_GT(ties, 100u);  // the order of equal distances was exercised
}

// FlannKdTree (core/src/cloud/FlannKdTree.hpp) is PCL's tree without the OpenMP region: the same
// neighbours in the same order, unsorted (the order a PCL feature's own tree gives) and sorted,
// bounded radius and k-NN included, on a cloud with NaN points and on a subset by indices.
TEST(FlannKdTree, AnswersInTheOrderOfPclsTree) {
  auto cloud = randomCloud(3000, 5);
  auto subset = pcl::make_shared<pcl::Indices>();
  for (int i = 2999; i >= 0; i -= 3) subset->push_back(i);  // descending: a mapping that is not the identity
  for (const pcl::IndicesConstPtr& indices : {pcl::IndicesConstPtr(), pcl::IndicesConstPtr(subset)}) {
    for (bool sorted : {false, true}) {
      pcl::search::KdTree<pcl::PointXYZ> pclTree(sorted);
      loopscope::core::FlannKdTree<pcl::PointXYZ> ours(sorted);
      pclTree.setInputCloud(cloud, indices);
      ours.setInputCloud(cloud, indices);
      pcl::Indices a, b;
      std::vector<float> da, db;
      std::size_t found = 0;
      for (std::size_t q = 0; q < cloud->size(); q += 11) {
        const auto& p = (*cloud)[q];
        if (!std::isfinite(p.x)) {
          EXPECT_EQ(ours.radiusSearch(p, 0.2, b, db), 0);
          continue;
        }
        for (unsigned maxNn : {0u, 5u}) {
          for (double r : {0.05, 0.3}) {
            EXPECT_EQ(pclTree.radiusSearch(p, r, a, da, maxNn), ours.radiusSearch(p, r, b, db, maxNn));
            ASSERT_EQ(a, b) << "radius " << r << " max_nn " << maxNn << " sorted " << sorted << " point " << q;
            ASSERT_EQ(da, db);
            found += a.size();
          }
        }
        for (int k : {1, 9, 300}) {
          pclTree.nearestKSearch(p, k, a, da);
          ours.nearestKSearch(p, k, b, db);
          ASSERT_EQ(a, b) << "k " << k << " point " << q;
          ASSERT_EQ(da, db);
        }
      }
      EXPECT_GT(found, 1000u);
    }
  }
  loopscope::core::FlannKdTree<pcl::PointXYZ> empty;
  empty.setInputCloud(pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>());
  pcl::Indices b;
  std::vector<float> db;
  EXPECT_EQ(empty.radiusSearch(pcl::PointXYZ(0, 0, 0), 1.0, b, db), 0);
  EXPECT_EQ(empty.nearestKSearch(pcl::PointXYZ(0, 0, 0), 3, b, db), 0);
}

// The bucket sort of radius results (NeighbourKeys.hpp) orders keys exactly as std::sort does,
// whatever the spread of the distances: even, all in one bucket, ties, zeros, just below the bound.
TEST(NeighbourKeys, BucketSortOrdersAsStdSortForAnySpread) {
  using loopscope::core::neighbourKey;
  std::mt19937 rng(11);
  const float bound = 0.04f;
  auto check = [&](std::vector<std::uint64_t> keys, const char* what) {
    std::vector<std::uint64_t> expected = keys;
    std::sort(expected.begin(), expected.end());
    loopscope::core::sortNeighbourKeys(keys, 0, bound);
    EXPECT_EQ(expected, keys) << what;
  };
  for (std::size_t n : {1u, 31u, 32u, 33u, 160u, 1000u, 5000u}) {
    std::uniform_real_distribution<float> even(0.f, bound);
    std::uniform_int_distribution<std::uint32_t> index(0, 100000);
    std::vector<std::uint64_t> a, b, c, d;
    for (std::size_t i = 0; i < n; ++i) {
      a.push_back(neighbourKey(even(rng), index(rng)));                          // even
      b.push_back(neighbourKey(1e-9f * even(rng), index(rng)));                  // one bucket
      c.push_back(neighbourKey(static_cast<float>(i % 3) * 0.01f, index(rng)));  // ties, zeros
      d.push_back(neighbourKey(std::nextafter(bound, 0.f) - 1e-9f * static_cast<float>(i % 2),
                               static_cast<std::uint32_t>(n - i)));  // at the bound
    }
    check(a, "even");
    check(b, "one bucket");
    check(c, "ties and zeros");
    check(d, "just below the bound");
  }
}
