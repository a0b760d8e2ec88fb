// The matchFeatures entry point: bad input is reported clearly, zero keypoints is a result,
// the pipeline works end to end on real and synthetic data.
#include <gtest/gtest.h>

#include "loopscope/core/features/FeatureMatching.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope::core;
using namespace loopscope::test;

TEST(FeatureMatching, ColourMethodsRejectGeometryOnlyCloudsNamingMethodAndField) {
  Cloud grey = smallSeabed();
  grey.colors.clear();
  const FeatureSettings s = FeatureSettings::scaled(0.05);
  for (const auto& [det, desc, culprit] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"Harris6D", "FPFH", "Harris6D"}, {"ISS", "PFHRGB", "PFHRGB"}, {"ISS", "CSHOT", "CSHOT"}}) {
    auto r = matchFeatures(grey, grey, det, desc, s);
    ASSERT_FALSE(r.isOk()) << det << "+" << desc << " outcome " << (r.isOk() ? r->message : "");
    EXPECT_EQ(r.status().code(), ErrorCode::Unsupported);
    EXPECT_NE(r.status().message().find(culprit), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find("colour"), std::string::npos) << r.status().message();
  }
  FeatureSettings colourSift = s;
  colourSift.sift.intensitySource = 1;
  auto r = matchFeatures(grey, grey, "SIFT3D", "FPFH", colourSift);
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.status().message().find("SIFT3D"), std::string::npos) << r.status().message();
  auto d = computeDescriptors(grey, {1, 2}, "CSHOT", s);
  EXPECT_EQ(d.status().code(), ErrorCode::Unsupported);
}

TEST(FeatureMatching, UnknownNamesListTheValidOnes) {
  const Cloud& c = smallSeabed();
  auto a = matchFeatures(c, c, "Moravec", "FPFH", FeatureSettings{});
  ASSERT_FALSE(a.isOk());
  for (const auto& n : detectorNames()) EXPECT_NE(a.status().message().find(n), std::string::npos) << n;
  auto b = matchFeatures(c, c, "ISS", "SpinImage", FeatureSettings{});
  ASSERT_FALSE(b.isOk());
  for (const auto& n : descriptorNames()) EXPECT_NE(b.status().message().find(n), std::string::npos) << n;
  EXPECT_EQ(*canonicalDetectorName("lowe"), "Lowe3D");
  EXPECT_EQ(*canonicalDescriptorName("SHOTColor"), "CSHOT");
}

TEST(FeatureMatching, ZeroKeypointsIsReportedNotCrashed) {
  // PCL's default ISS salient radius (0.1 mm) sees no neighbours on a 5 cm seabed.
  auto r = matchFeatures(smallSeabed(), smallSeabed(), "ISS", "FPFH", FeatureSettings::pclDefaults());
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_EQ(r->outcome, FeatureOutcome::NoKeypoints);
  EXPECT_FALSE(r->ok());
  EXPECT_NE(r->message.find("0 keypoints"), std::string::npos) << r->message;
  EXPECT_TRUE(r->correspondences.empty());
  EXPECT_EQ(r->profile, "pcl-defaults");
}

TEST(FeatureMatching, ZeroValidDescriptorsIsReported) {
  FeatureSettings s = FeatureSettings::scaled(0.05);
  s.shot.radiusM = 1e-4;
  auto r = matchFeatures(smallSeabed(), smallSeabed(), "ISS", "SHOT", s);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_EQ(r->outcome, FeatureOutcome::NoValidDescriptors);
  EXPECT_GT(r->source.keypoints.size(), 0u);
  EXPECT_EQ(r->source.invalidDescriptors, r->source.keypoints.size());
}

TEST(FeatureMatching, EmptyCloudIsAnError) {
  auto r = matchFeatures(Cloud{}, smallSeabed(), "ISS", "FPFH", FeatureSettings{});
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.status().code(), ErrorCode::Empty);
  EXPECT_NE(r.status().message().find("source"), std::string::npos);
}

TEST(FeatureMatching, IssUscFindsCorrectMatchesOnTheRotatedSeabedWithTimings) {
  const Eigen::Isometry3d T = testMotion();
  const Cloud b = movedCopy(smallSeabed(), T, 0.005);
  auto r = matchFeatures(smallSeabed(), b, "ISS", "USC", FeatureSettings::scaled(0.05));
  ASSERT_TRUE(r.isOk()) << r.status().message();
  ASSERT_TRUE(r->ok()) << r->message;
  EXPECT_EQ(r->profile, "scaled");
  std::size_t good = 0;
  for (const auto& c : r->correspondences) {
    const Eigen::Vector3d p = T * smallSeabed().points[static_cast<std::size_t>(c.sourceIndex)].cast<double>();
    good += (p - b.points[static_cast<std::size_t>(c.targetIndex)].cast<double>()).norm() < 0.1;
  }
  std::cout << "[ info ] ISS+USC: " << r->source.keypoints.size() << " keypoints, " << r->correspondences.size()
            << " matches, " << good << " correct\n";
  EXPECT_GE(static_cast<double>(good), 0.5 * static_cast<double>(r->correspondences.size()));
  EXPECT_GT(r->timings.detectionMs, 0.0);
  EXPECT_GT(r->timings.descriptionMs, 0.0);
  EXPECT_GT(r->timings.normalsMs, 0.0);
  EXPECT_GE(r->timings.totalMs, r->timings.descriptionMs);
}

TEST(FeatureMatching, CancelledBeforeStartReturnsCancelled) {
  CancelToken cancel;
  cancel.cancel();
  auto r = matchFeatures(smallSeabed(), smallSeabed(), "ISS", "FPFH", FeatureSettings::scaled(0.05), {}, cancel);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.status().code(), ErrorCode::Cancelled);
}

// A cancelled description is an error, never rows: the chunked descriptors leave a stopped chunk's
// rows unwritten (they are not zeroed first), so returning them would hand out garbage.
TEST(FeatureMatching, CancelledDescriptionReturnsCancelledForEveryDescriptor) {
  CancelToken cancel;
  cancel.cancel();
  const Cloud cloud = smallSeabed();
  std::vector<int> keypoints;
  for (int i = 0; i < static_cast<int>(cloud.size()); i += 7) keypoints.push_back(i);
  for (const char* d : {"PFH", "PFHRGB", "SHOT", "CSHOT", "3DSC", "USC"}) {
    auto r = computeDescriptors(cloud, keypoints, d, FeatureSettings::scaled(0.05), ExecutionMode::Parallel, cancel);
    ASSERT_FALSE(r.isOk()) << d << " returned " << r->size() << " rows after a cancel";
    EXPECT_EQ(r.status().code(), ErrorCode::Cancelled) << d << ": " << r.status().message();
  }
}

TEST(FeatureMatching, ProgressRisesToOneAndResultRoundTripsToJson) {
  std::vector<double> seen;
  auto r = matchFeatures(smallSeabed(), smallSeabed(), "Harris3D", "SHOT", FeatureSettings::scaled(0.05),
                         [&](double f, const std::string&) { seen.push_back(f); });
  ASSERT_TRUE(r.isOk()) << r.status().message();
  ASSERT_TRUE(r->ok()) << r->message;
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  // Matching a cloud with itself: every mutual match is the point itself.
  for (const auto& c : r->correspondences) EXPECT_EQ(c.sourceIndex, c.targetIndex);
  const std::string json = featureResultToJson(*r, smallSeabed(), smallSeabed());
  EXPECT_NE(json.find("\"detector\": \"Harris3D\""), std::string::npos);
  EXPECT_NE(json.find("\"outcome\": \"ok\""), std::string::npos);
  const std::string csv = correspondencesToCsv(*r, smallSeabed(), smallSeabed());
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), r->correspondences.size() + 1);
}
