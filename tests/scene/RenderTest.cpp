// Rendering baselines: fixed camera, 300x300, no text, offscreen (Xvfb + llvmpipe).
#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkMapper.h>
#include <vtkPolyData.h>
#include <vtkProp.h>

#include <cstdlib>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "loopscope/widgets/scene/FeatureScene.hpp"
#include "loopscope/widgets/scene/OffscreenRenderer.hpp"
#include "loopscope/widgets/scene/SceneBuilder.hpp"
#include "support/BatchRunner.hpp"
#include "support/TestData.hpp"

using namespace loopscope;

namespace {
// Compares against tests/baselines/NAME.png; writes actual + diff on mismatch, and regenerates
// the baseline when UPDATE_BASELINES=1.
void expectMatchesBaseline(vtkImageData* actual, const std::string& name) {
  const std::string baseline = test::sourceDir() + "/tests/baselines/" + name + ".png";
  const std::string outDir = std::string(LOOPSCOPE_TEST_OUTPUT_DIR) + "/";
  if (std::getenv("UPDATE_BASELINES") && std::string(std::getenv("UPDATE_BASELINES")) == "1") {
    ASSERT_TRUE(widgets::writePng(actual, baseline));
    GTEST_SKIP() << "baseline regenerated: " << baseline;
  }
  auto expected = widgets::readPng(baseline);
  if (!expected) {
    widgets::writePng(actual, outDir + name + ".actual.png");
    FAIL() << "missing baseline " << baseline << "; actual image written to " << outDir << name
           << ".actual.png (UPDATE_BASELINES=1 regenerates)";
  }
  const auto cmp = widgets::compareImages(actual, expected);
  ASSERT_TRUE(cmp.sameSize);
  // Rasterisation of points may differ by a pixel between Mesa versions: allow a tiny fraction.
  if (cmp.fractionDifferent > 0.002) {
    widgets::writePng(actual, outDir + name + ".actual.png");
    FAIL() << name << ": " << cmp.fractionDifferent * 100 << "% of pixels differ (thresholded error "
           << cmp.thresholdedError << "); actual written to " << outDir << name << ".actual.png";
  }
}
}  // namespace

TEST(Render, RealBunnyScanColouredByElevationMatchesBaseline) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  auto cloud = core::loadCloud(test::realData("stanford_bunny_raw/bun000.ply"));
  ASSERT_TRUE(cloud.isOk()) << cloud.status().message();
  widgets::CloudStyle style;
  style.mode = widgets::ColorMode::Elevation;
  auto actor = widgets::makeCloudActor(*cloud, style);
  widgets::RenderSpec spec;
  const auto b = core::computeBounds(*cloud);
  spec.camera = widgets::cameraLookingAt(b.min.cast<double>(), b.max.cast<double>(), Eigen::Vector3d(0, 0, 1),
                                         Eigen::Vector3d(0, 1, 0));
  auto image = widgets::renderOffscreen({actor.Get()}, spec);
  int dims[3];
  image->GetDimensions(dims);
  ASSERT_EQ(dims[0], 300);
  ASSERT_EQ(dims[1], 300);
  expectMatchesBaseline(image, "bunny_elevation");
}

TEST(Render, ElevationRampRunsFromLowToHigh) {
  const auto low = widgets::elevationColor(0.0);
  const auto high = widgets::elevationColor(1.0);
  EXPECT_LT(low[1], high[1]);  // dark purple at the bottom
  EXPECT_GT(high[0], 200);     // yellow at the top
  EXPECT_EQ(widgets::elevationColor(-5.0), low);
  EXPECT_EQ(widgets::elevationColor(std::nan("")), low);
}

namespace {
// bun045 (source) and bun000 (target) at 3 mm, with the README's ground truth.
struct BunnyPair {
  core::Cloud source, target;
  Eigen::Isometry3d T_target_source;
};
BunnyPair bunnyPair() {
  BunnyPair p;
  p.source = *core::voxelDownsample(*core::loadCloud(test::realData("stanford_bunny_raw/bun045.ply")), 0.003);
  p.target = *core::voxelDownsample(*core::loadCloud(test::realData("stanford_bunny_raw/bun000.ply")), 0.003);
  p.T_target_source = test::bunnyTruth000from045();
  return p;
}
widgets::RenderSpec sceneSpec(const std::vector<vtkProp*>& props, const Eigen::Vector3d& from = {0, 0, 1},
                              const Eigen::Vector3d& up = {0, 1, 0}) {
  // Bounds of everything drawn, seen from the front (+z) with y up.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (auto* p : props) {
    const double* b = p->GetBounds();
    lo = lo.cwiseMin(Eigen::Vector3d(b[0], b[2], b[4]));
    hi = hi.cwiseMax(Eigen::Vector3d(b[1], b[3], b[5]));
  }
  widgets::RenderSpec spec;
  spec.camera = widgets::cameraLookingAt(lo, hi, from, up);
  return spec;
}
}  // namespace

TEST(Render, KeypointsViewMatchesBaseline) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  const auto pair = bunnyPair();
  widgets::CloudStyle style;
  style.mode = widgets::ColorMode::Uniform;
  style.uniform = {150, 150, 150};
  auto cloud = widgets::makeCloudActor(pair.target, style);
  std::vector<int> keys;
  for (std::size_t i = 0; i < pair.target.size(); i += 97) keys.push_back(static_cast<int>(i));
  auto dots = widgets::makeKeypointActor(pair.target, keys, Eigen::Isometry3d::Identity());
  const std::vector<vtkProp*> props{cloud.Get(), dots.Get()};
  auto image = widgets::renderOffscreen(props, sceneSpec(props));
  // Red dots drawn over grey points: the image must contain keypoint red.
  int dims[3];
  image->GetDimensions(dims);
  int red = 0;
  for (int y = 0; y < dims[1]; ++y) {
    for (int x = 0; x < dims[0]; ++x) {
      const auto* px = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      red += px[0] > 180 && px[1] < 80 && px[2] < 80;
    }
  }
  EXPECT_GT(red, 50);
  expectMatchesBaseline(image, "keypoints_view");
}

TEST(Render, CorrespondencesViewMatchesBaseline) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  const auto pair = bunnyPair();
  // Ground-truth correspondences: each sampled source point with its nearest target point
  // under the true pose; every other one is replaced by a wrong partner (an outlier).
  std::vector<core::Correspondence> matches;
  const core::Cloud moved = core::transformCloud(pair.source, pair.T_target_source);
  for (std::size_t i = 0; i < pair.source.size(); i += 150) {
    int best = 0;
    float bestD = 1e30f;
    for (std::size_t j = 0; j < pair.target.size(); ++j) {
      const float d = (pair.target.points[j] - moved.points[i]).squaredNorm();
      if (d < bestD) bestD = d, best = static_cast<int>(j);
    }
    matches.push_back({static_cast<int>(i), best, 0.f});
  }
  std::vector<int> inliers;
  for (std::size_t k = 0; k < matches.size(); ++k) {
    if (k % 2 == 0)
      inliers.push_back(static_cast<int>(k));
    else
      matches[k].targetIndex = static_cast<int>((k * 7919) % pair.target.size());
  }
  const auto lt = widgets::layoutTransforms(widgets::Layout::VerticallySeparated, core::computeBounds(pair.source),
                                            core::computeBounds(pair.target), pair.T_target_source);
  widgets::CloudStyle style;
  style.mode = widgets::ColorMode::Elevation;
  auto target = widgets::makeCloudActor(pair.target, style);
  auto source = widgets::makeCloudActor(pair.source, style);
  widgets::setActorTransform(source, lt.T_display_source);
  auto good = widgets::makeCorrespondenceActor(pair.source, pair.target, matches, inliers, lt, {40, 220, 60});
  auto bad = widgets::makeCorrespondenceActor(pair.source, pair.target, matches,
                                              widgets::complementOf(inliers, matches.size()), lt, {230, 40, 40});
  EXPECT_EQ(widgets::complementOf(inliers, matches.size()).size() + inliers.size(), matches.size());
  const std::vector<vtkProp*> props{target.Get(), source.Get(), good.Get(), bad.Get()};
  // From the side with z up, so the vertical separation and the lines across it show.
  auto image = widgets::renderOffscreen(props, sceneSpec(props, {1, 0.2, 0}, {0, 0, 1}));
  expectMatchesBaseline(image, "correspondences_view");
}

TEST(FeatureScene, ComplementListsTheOutliersInOrder) {
  EXPECT_EQ(widgets::complementOf({1, 3}, 5), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(widgets::complementOf({}, 2), (std::vector<int>{0, 1}));
  EXPECT_TRUE(widgets::complementOf({0, 1}, 2).empty());
}

TEST(FeatureScene, VerticallySeparatedLiftsTheMappedSourceAboveTheTarget) {
  core::Bounds b;
  b.min = {0, 0, 0};
  b.max = {10, 5, 1};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1, 2, 0);
  const auto v = widgets::layoutTransforms(widgets::Layout::VerticallySeparated, b, b, T);
  EXPECT_NEAR(v.T_display_source.translation().z(), 6.0, 1e-9);
  EXPECT_NEAR(v.T_display_source.translation().x(), 1.0, 1e-9);
  const auto o = widgets::layoutTransforms(widgets::Layout::Overlaid, b, b, T);
  EXPECT_TRUE(o.T_display_source.isApprox(T));
  const auto s = widgets::layoutTransforms(widgets::Layout::SideBySide, b, b, T);
  EXPECT_GT(s.T_display_source.translation().x(), 10.0);  // beside, not on top
  // Mapped by T, the sphere around the source's box sits a tenth of the largest extent right of
  // the target, so no rotation of the estimate brings a corner back over it.
  const Eigen::Vector3d centre(5, 2.5, 0.5);
  const double radius = 0.5 * std::sqrt(10.0 * 10.0 + 5.0 * 5.0 + 1.0);
  EXPECT_NEAR((s.T_display_source * T.inverse() * (T * centre)).x() - radius, b.max.x() + 1.0, 1e-9);
  // A square source turned 45 deg reaches 0.2 of its side further than its box did: the margin
  // (a tenth) alone would not keep it off the target.
  core::Bounds sq;
  sq.min = {0, 0, 0};
  sq.max = {10, 10, 1};
  const Eigen::Vector3d mid(5, 5, 0.5);
  for (double deg : {30.0, 45.0, 90.0, 135.0}) {
    // An estimate turned about the source's centre (where the two submaps overlap) from T.
    const Eigen::Isometry3d turned = T * Eigen::Translation3d(mid) *
                                     Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                                     Eigen::Translation3d(-mid);
    const auto st = widgets::layoutTransforms(widgets::Layout::SideBySide, sq, b, turned, T);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner(k & 1 ? 10 : 0, k & 2 ? 10 : 0, k & 4 ? 1 : 0);
      EXPECT_GT((st.T_display_source * corner).x(), b.max.x()) << deg << " deg, corner " << k;
    }
  }
}

TEST(FeatureScene, SideBySideSourceFollowsTheEstimateWithAFixedShift) {
  core::Bounds b;
  b.min = {0, 0, 0};
  b.max = {10, 5, 1};
  const Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), c = Eigen::Isometry3d::Identity();
  a.translation() = Eigen::Vector3d(0.3, -0.2, 0.1);
  c.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto la = widgets::layoutTransforms(widgets::Layout::SideBySide, b, b, a, prior);
  const auto lc = widgets::layoutTransforms(widgets::Layout::SideBySide, b, b, c, prior);
  // Same shift (from the prior), different estimates: the drawn source moves exactly as the estimate.
  const Eigen::Isometry3d shiftA = la.T_display_source * a.inverse(), shiftC = lc.T_display_source * c.inverse();
  EXPECT_TRUE(shiftA.isApprox(shiftC, 1e-12));
  EXPECT_TRUE(shiftA.linear().isIdentity(1e-12));
  EXPECT_FALSE(la.T_display_source.isApprox(lc.T_display_source, 1e-6));
  EXPECT_TRUE(la.T_display_target.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(FeatureScene, ConsistencyMapHasOneColouredSquarePerCell) {
  core::SelfConsistencyResult r;
  r.valid = true;
  for (int i = 0; i < 3; ++i) {
    core::SelfConsistencyCell c;
    c.center = Eigen::Vector2d(i, 0);
    c.errorM = 0.01 * i;
    r.cells.push_back(c);
  }
  r.maxM = 0.02;
  auto lut = widgets::makeErrorLookupTable(r.maxM);
  auto actor = widgets::makeConsistencyActor(r, 1.0, 2.0, lut);
  auto* poly = vtkPolyData::SafeDownCast(actor->GetMapper()->GetInput());
  ASSERT_NE(poly, nullptr);
  EXPECT_EQ(poly->GetNumberOfPolys(), 3);
  EXPECT_DOUBLE_EQ(poly->GetBounds()[4], 2.0);  // drawn at the requested height
  // Low error maps to the ramp's start, high error to its end.
  double lo[3], hi[3];
  lut->GetColor(0.0, lo);
  lut->GetColor(0.02, hi);
  EXPECT_LT(lo[1], hi[1]);
}
