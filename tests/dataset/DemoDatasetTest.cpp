// The demo survey end to end: simulate -> build -> open. Built once by the demo_dataset fixture.
#include <gtest/gtest.h>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"

using namespace loopscope::core;

namespace {
/// LOOPSCOPE_DEMO_DATASET (environment) points these tests at another built dataset.
std::string datasetDir() {
  const char* env = std::getenv("LOOPSCOPE_DEMO_DATASET");
  return env ? env : LOOPSCOPE_DEMO_DATASET;
}
}  // namespace

TEST(DemoDataset, OpensWithEveryLoopClosureSectionAndCategory) {
  auto ds = Dataset::open(datasetDir());
  ASSERT_TRUE(ds.isOk()) << ds.status().message();
  const auto& m = ds->manifest();
  EXPECT_EQ(m.loopClosures.size(), 12u);
  std::set<std::string> sections;
  std::set<SceneCategory> refs;
  for (const auto& lc : m.loopClosures) {
    sections.insert(lc.section);
    ASSERT_TRUE(lc.referenceCategory.has_value());
    refs.insert(*lc.referenceCategory);
    EXPECT_EQ(lc.category, SceneCategory::Uncategorised);  // the user's category starts empty
    EXPECT_TRUE(lc.T_target_source_true.has_value());
  }
  EXPECT_EQ(sections.size(), 4u);
  EXPECT_EQ(refs.size(), 3u);
  auto cloud = ds->loadSubmap(m.loopClosures[0].targetSubmap);
  ASSERT_TRUE(cloud.isOk());
  EXPECT_TRUE(cloud->hasNormals());
  EXPECT_TRUE(cloud->hasColor());
  // 5 m x 5 m at 0.05 m voxels: on the order of 10^4 points. With the paper's laser (~30 noisy
  // returns per 5 cm column) range noise and relief fill a second voxel layer, so neighbours are
  // half a voxel to a voxel apart (docs/study.md, "Sensor sampling").
  EXPECT_GT(cloud->size(), 5000u);
  EXPECT_LT(cloud->size(), 30000u);
  const double r = estimateResolution(*cloud, 2000);
  EXPECT_GT(r, 0.015);
  EXPECT_LT(r, 0.055);
  const auto b = computeBounds(*cloud);
  EXPECT_LE(b.extent().x(), 5.01f);
  EXPECT_LE(b.extent().y(), 5.01f);
}

TEST(DemoDataset, GroundTruthAlignsTheSubmapsOfEveryLoopClosure) {
  auto ds = Dataset::open(datasetDir());
  ASSERT_TRUE(ds.isOk()) << ds.status().message();
  int priorWorse = 0;
  for (const auto& lc : ds->manifest().loopClosures) {
    SCOPED_TRACE(lc.id + " (" + lc.section + ")");
    auto target = ds->loadSubmap(lc.targetSubmap);
    auto source = ds->loadSubmap(lc.sourceSubmap);
    ASSERT_TRUE(target.isOk() && source.isOk());
    const auto withTruth = nearestDistances(transformCloud(*source, *lc.T_target_source_true), *target);
    const auto withPrior = nearestDistances(transformCloud(*source, lc.T_target_source_prior), *target);
    // Only the overlap counts: points of the source that land near the target at all.
    auto overlapMedian = [](std::vector<float> d) {
      std::vector<float> near;
      for (float x : d)
        if (x < 0.25f) near.push_back(x);
      return near.size() > d.size() / 4 ? median(near) : 1.0;
    };
    // Nearest-neighbour distances between two clouds voxelised at 5 cm are ~2 cm even when
    // perfectly aligned (the sampling, measured with truth navigation: 2.1-2.6 cm), so the
    // surface distance is what shows alignment: point to the target's local plane.
    const auto surface = pointToPlaneDistances(transformCloud(*source, *lc.T_target_source_true), *target, 0.15f);
    ASSERT_GT(surface.size(), source->size() / 4) << "too little overlap";
    EXPECT_LT(median(surface), 0.02);
    EXPECT_LT(overlapMedian(withTruth), 0.035);  // and the plain NN distance stays near that floor
    // The navigation prior is off by the drift between the passes: centimetres to metres.
    const auto e = poseError(lc.T_target_source_prior, *lc.T_target_source_true);
    EXPECT_GT(e.translationM, 0.005);
    EXPECT_LT(e.translationM, 3.0);
    priorWorse += median(withPrior) > median(withTruth) ? 1 : 0;
  }
  EXPECT_GE(priorWorse, 10);
}

TEST(DemoDataset, MostPointsAreColouredAndColoursAreNotBlack) {
  auto ds = Dataset::open(datasetDir());
  ASSERT_TRUE(ds.isOk());
  std::size_t colored = 0, total = 0, black = 0;
  for (const auto& s : ds->manifest().submaps) {
    auto c = ds->loadSubmap(s.id);
    ASSERT_TRUE(c.isOk());
    for (std::size_t i = 0; i < c->size(); ++i) {
      ++total;
      if (!c->isColored(i)) continue;
      ++colored;
      black += (c->colors[i][0] + c->colors[i][1] + c->colors[i][2]) < 6 ? 1 : 0;
    }
  }
  EXPECT_GT(double(colored) / total, 0.7);
  EXPECT_LT(double(black) / colored, 0.01);
}
