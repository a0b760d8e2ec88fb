// Our SHOT, CSHOT and FPFH kernels (ShotKernel.hpp, FpfhKernel.hpp) against PCL's single-threaded
// classes, bit for bit: on an exact grid with duplicated points (ties in every distance, frame
// coordinates exactly zero, coincident points, NaN normals), on real scans, with too small a
// support (PCL's NaN rows), and with the colours of CSHOT mattering.
#include <gtest/gtest.h>

#include "loopscope/core/features/FeatureMatching.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope::core;
using loopscope::test::doubledGrid;
using loopscope::test::everyNth;
using loopscope::test::expectDescriptorsEqualPcl;
using loopscope::test::realData;

namespace {

constexpr const char* kOurs[] = {"SHOT", "CSHOT", "FPFH"};

}  // namespace

TEST(OwnKernels, EqualPclOnDuplicatePointsAnExactGridAndOddNormals) {
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;
  const Cloud c = doubledGrid(s);
  ASSERT_FALSE(c.empty());
  std::vector<int> kp;
  for (std::size_t i = 0; i < c.size(); i += 7) kp.push_back(static_cast<int>(i));
  for (const char* d : kOurs) expectDescriptorsEqualPcl(c, kp, d, s, "the doubled grid", 0.5);
}

TEST(OwnKernels, EqualPclWhereSupportsAreTooSmall) {
  // At 1.5 voxels most supports hold fewer than 5 points (PCL's NaN SHOT rows) and FPFH's
  // neighbours have almost no neighbours of their own.
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;
  s.shot.radiusM = s.cshot.radiusM = s.fpfh.radiusM = 0.075;
  s.shot.lrfRadiusM = s.cshot.lrfRadiusM = 0.0;
  const Cloud c = doubledGrid(s);
  ASSERT_FALSE(c.empty());
  std::vector<int> kp;
  for (std::size_t i = 0; i < c.size(); i += 5) kp.push_back(static_cast<int>(i));
  for (const char* d : kOurs) expectDescriptorsEqualPcl(c, kp, d, s, "the doubled grid at 1.5 voxels");
}

TEST(OwnKernels, CshotReadsTheColours) {
  // The same points in other colours: CSHOT's colour half changes, its shape half does not, and
  // both still equal PCL's.
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.threads = 2;
  const Cloud c = doubledGrid(s);
  ASSERT_FALSE(c.empty());
  Cloud grey = c;
  for (auto& rgb : grey.colors) rgb = {128, 128, 128};
  const std::vector<int> kp = everyNth(c.size(), 80);
  expectDescriptorsEqualPcl(grey, kp, "CSHOT", s, "the grey grid", 0.5);
  auto a = computeDescriptors(c, kp, "CSHOT", s);
  auto b = computeDescriptors(grey, kp, "CSHOT", s);
  ASSERT_TRUE(a.isOk() && b.isOk());
  ASSERT_EQ(a->size(), b->size());
  ASSERT_GT(a->size(), 0u);
  // Normalised over all 1344 bins, so compare the shape half up to a scale: its argmax bins agree.
  std::size_t colourDiffers = 0, shapeArgmaxSame = 0;
  for (Eigen::Index r = 0; r < a->data.rows(); ++r) {
    colourDiffers += (a->data.row(r).tail(992) - b->data.row(r).tail(992)).cwiseAbs().maxCoeff() > 1e-3f;
    Eigen::Index ia, ib;
    a->data.row(r).head(352).maxCoeff(&ia);
    b->data.row(r).head(352).maxCoeff(&ib);
    shapeArgmaxSame += ia == ib;
  }
  EXPECT_EQ(colourDiffers, a->size());
  EXPECT_EQ(shapeArgmaxSame, a->size());
}

TEST(OwnKernels, EqualPclOnRealScans) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  const Cloud bunny = loopscope::test::bunny3mm();
  ASSERT_FALSE(bunny.empty());
  FeatureSettings sb = FeatureSettings::scaled(0.003);
  sb.threads = 2;
  Cloud withN = bunny;
  ASSERT_TRUE(estimateNormals(withN, sb.normals.radiusM).isOk());
  for (const char* d : {"SHOT", "FPFH"})
    expectDescriptorsEqualPcl(withN, everyNth(withN.size(), 150), d, sb, "the Stanford bunny (bun000, 3 mm)", 0.5);

  auto rgbd = loadCloud(realData("open3d_rgb_pair/cloud_bin_0.pcd"));
  ASSERT_TRUE(rgbd.isOk()) << rgbd.status().message();
  FeatureSettings sr = FeatureSettings::scaled(estimateResolution(*rgbd));
  sr.threads = 2;
  Cloud c = *rgbd;
  ASSERT_TRUE(estimateNormals(c, sr.normals.radiusM).isOk());
  for (const char* d : kOurs) expectDescriptorsEqualPcl(c, everyNth(c.size(), 150), d, sr, "Open3D's cloud_bin_0", 0.5);
}
