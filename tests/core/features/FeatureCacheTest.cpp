// FeatureCache: normals once, keypoints once per detector, same results as matchFeatures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <set>

#include "loopscope/core/features/FeatureCache.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope::core;
using namespace loopscope::test;

namespace {
void expectSameFeatures(const FeatureMatchResult& a, const FeatureMatchResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.source.keypoints.indices, b.source.keypoints.indices);
  EXPECT_EQ(a.target.keypoints.indices, b.target.keypoints.indices);
  EXPECT_EQ(a.source.validDescriptors, b.source.validDescriptors);
  ASSERT_EQ(a.correspondences.size(), b.correspondences.size());
  for (std::size_t i = 0; i < a.correspondences.size(); ++i) {
    EXPECT_EQ(a.correspondences[i].sourceIndex, b.correspondences[i].sourceIndex);
    EXPECT_EQ(a.correspondences[i].targetIndex, b.correspondences[i].targetIndex);
    EXPECT_EQ(a.correspondences[i].distance, b.correspondences[i].distance);
  }
}
}  // namespace

TEST(FeatureCache, ReusedKeypointsGiveTheSameMatchesAsOneShotMatching) {
  const Cloud& c = smallSeabed();
  Cloud moved = c;
  for (auto& p : moved.points) p += Eigen::Vector3f(0.02f, -0.01f, 0.f);
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  FeatureCache cache(c, moved, s);
  auto first = cache.match("ISS", "FPFH");
  auto second = cache.match("ISS", "SHOT");
  auto other = cache.match("Harris3D", "FPFH");
  ASSERT_TRUE(first.isOk() && second.isOk() && other.isOk());
  EXPECT_FALSE(first->timings.normalsShared);
  EXPECT_FALSE(first->timings.detectionShared);
  EXPECT_TRUE(second->timings.normalsShared);
  EXPECT_TRUE(second->timings.detectionShared);
  EXPECT_EQ(second->timings.detectionMs, first->timings.detectionMs);  // reported again, not re-measured
  EXPECT_TRUE(other->timings.normalsShared);
  EXPECT_FALSE(other->timings.detectionShared);
  // totalMs counts the shared stages as if this pair had computed them.
  EXPECT_GE(second->timings.totalMs, second->timings.normalsMs + second->timings.detectionMs);
  for (const auto& [got, det, desc] : {std::tuple{&*first, "ISS", "FPFH"}, std::tuple{&*second, "ISS", "SHOT"},
                                       std::tuple{&*other, "Harris3D", "FPFH"}}) {
    auto once = matchFeatures(c, moved, det, desc, s);
    ASSERT_TRUE(once.isOk());
    SCOPED_TRACE(std::string(det) + "+" + desc);
    EXPECT_GT(once->correspondences.size(), 0u);
    expectSameFeatures(*got, *once);
  }
}

TEST(FeatureCache, BadNamesAreErrorsAndDoNotPoisonTheCache) {
  const Cloud& c = smallSeabed();
  FeatureCache cache(c, c, FeatureSettings::scaled(0.05));
  EXPECT_FALSE(cache.match("Moravec", "FPFH").isOk());
  auto r = cache.match("ISS", "FPFH");
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_GT(r->correspondences.size(), 0u);
}

TEST(FeatureCache, ProgressComesFromInsidePclsLoopsOnTheWorkerThreadsAndResultsAreUnchanged) {
  // The SearchMeter counts the kd-tree's queries wherever they run (TBB chunks of the descriptors,
  // OpenMP normals) and reports through one callback: the tsan stage checks that hand-over.
  const Cloud& c = smallSeabed();
  Cloud moved = c;
  for (auto& p : moved.points) p += Eigen::Vector3f(0.02f, -0.01f, 0.f);
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;
  std::mutex m;
  std::vector<std::pair<double, std::string>> heard;
  const ProgressFn progress = [&](double f, const std::string& what) {
    std::lock_guard<std::mutex> lock(m);
    heard.emplace_back(f, what);
  };
  auto withProgress = matchFeatures(c, moved, "ISS", "SHOT", s, progress);
  auto without = matchFeatures(c, moved, "ISS", "SHOT", s);
  ASSERT_TRUE(withProgress.isOk() && without.isOk());
  expectSameFeatures(*withProgress, *without);
  std::size_t fromLoops = 0;
  for (const auto& [f, what] : heard) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    fromLoops += what.find("neighbour searches") != std::string::npos;
  }
  EXPECT_GT(fromLoops, 10u) << "no progress from inside the loops";
  bool describing = false;
  for (const auto& h : heard) describing = describing || h.second.find("SHOT descriptors:") != std::string::npos;
  EXPECT_TRUE(describing);
  EXPECT_DOUBLE_EQ(heard.back().first, 1.0);
}

namespace {
bool sameBits(const Descriptors& a, const Descriptors& b) {
  return a.keypointIndices == b.keypointIndices && a.invalid == b.invalid && a.requested == b.requested &&
         a.data.rows() == b.data.rows() && a.data.cols() == b.data.cols() &&
         std::equal(a.data.data(), a.data.data() + a.data.size(), b.data.data(),
                    [](float x, float y) { return std::memcmp(&x, &y, sizeof(float)) == 0; });
}
}  // namespace

TEST(FeatureCache, DescriptorsReusedAcrossDetectorsAreBitIdenticalToFreshOnes) {
  const Cloud& c = smallSeabed();
  const Cloud moved = movedCopy(c, testMotion(), 0.005);
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  FeatureCache shared(c, moved, s);
  const std::set<std::string> reusable = {"PFH", "PFHRGB", "FPFH", "SHOT", "CSHOT", "USC"};
  int reusedPairs = 0;
  for (const char* det : {"Harris3D", "Noble3D", "ISS"}) {
    FeatureCache fresh(c, moved, s);  // describes every keypoint of this detector itself
    for (const char* desc : {"PFH", "PFHRGB", "FPFH", "SHOT", "CSHOT", "3DSC", "USC"}) {
      SCOPED_TRACE(std::string(det) + "+" + desc);
      auto r = shared.detect(det, desc);
      auto rf = fresh.detect(det, desc);
      ASSERT_TRUE(r.isOk() && rf.isOk());
      auto ds = shared.describe(*r, s);
      auto df = fresh.describe(*rf, s);
      ASSERT_TRUE(ds.isOk() && df.isOk());
      EXPECT_FALSE(rf->timings.descriptionShared);
      for (int k = 0; k < 2; ++k) EXPECT_TRUE(sameBits((*ds)[k], (*df)[k])) << (k == 0 ? "source" : "target");
      EXPECT_EQ(r->source.invalidDescriptors, rf->source.invalidDescriptors);
      if (r->timings.descriptionShared) {
        ++reusedPairs;
        EXPECT_TRUE(reusable.count(desc)) << "a descriptor that depends on the other keypoints was reused";
        EXPECT_LE(r->timings.descriptionWorkMs, r->timings.descriptionMs);
      } else {
        EXPECT_EQ(r->timings.descriptionWorkMs, r->timings.descriptionMs);
      }
    }
  }
  // Harris3D and Noble3D share most keypoints, so the second detector reuses every reusable descriptor.
  EXPECT_GE(reusedPairs, 5);
  // Other descriptor parameters are other descriptors: nothing reused, and the result is the fresh one.
  FeatureSettings wider = s;
  wider.shot.radiusM *= 1.2;
  auto r = shared.detect("Harris3D", "SHOT");
  ASSERT_TRUE(r.isOk());
  auto ds = shared.describe(*r, wider);
  ASSERT_TRUE(ds.isOk());
  EXPECT_FALSE(r->timings.descriptionShared);
  FeatureCache fresh(c, moved, s);
  auto rf = fresh.detect("Harris3D", "SHOT");
  ASSERT_TRUE(rf.isOk());
  auto df = fresh.describe(*rf, wider);
  ASSERT_TRUE(df.isOk());
  EXPECT_TRUE(sameBits((*ds)[0], (*df)[0]));
}
