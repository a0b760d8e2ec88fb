#include <gtest/gtest.h>

#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/study/StudyConfig.hpp"

using namespace loopscope::core;

TEST(FeatureSettings, JsonRoundTripKeepsEveryParameter) {
  FeatureSettings s = FeatureSettings::scaled(0.05);
  ASSERT_TRUE(s.setParameter("ISS", "gamma21", 0.8).isOk());
  ASSERT_TRUE(s.setParameter("matching", "mutualOnly", 0).isOk());
  ASSERT_TRUE(s.setParameter("SIFT3D", "octaves", 5).isOk());
  auto back = FeatureSettings::fromJson(s.toJson());
  ASSERT_TRUE(back.isOk()) << back.status().message();
  EXPECT_EQ(back->profile, FeatureProfile::Scaled);
  EXPECT_DOUBLE_EQ(back->resolutionM, 0.05);
  for (const auto& g : FeatureSettings::parameterGroups()) {
    const auto p = s.parameters(g), q = back->parameters(g);
    ASSERT_EQ(p.size(), q.size()) << g;
    ASSERT_FALSE(p.empty()) << g;
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_DOUBLE_EQ(p[i].value, q[i].value) << g << "." << p[i].name;
  }
}

TEST(FeatureSettings, EveryDetectorAndDescriptorHasAParameterGroup) {
  const FeatureSettings s;
  for (const auto& n : detectorNames()) EXPECT_FALSE(s.parameters(n).empty()) << n;
  for (const auto& n : descriptorNames()) EXPECT_FALSE(s.parameters(n).empty()) << n;
  for (const auto& p : s.parameters("ISS")) {
    EXPECT_LE(p.min, p.value) << p.name;
    EXPECT_GE(p.max, p.value) << p.name;
    EXPECT_FALSE(p.description.empty()) << p.name;
  }
}

TEST(FeatureSettings, ScaledRadiiFollowTheResolution) {
  const auto a = FeatureSettings::scaled(0.05), b = FeatureSettings::scaled(0.003);
  EXPECT_DOUBLE_EQ(a.iss.salientRadiusM, 0.30);
  EXPECT_NEAR(a.usc.radiusM / b.usc.radiusM, 0.05 / 0.003, 1e-9);
  EXPECT_EQ(toString(a.profile), "scaled");
  EXPECT_EQ(toString(FeatureSettings::pclDefaults().profile), "pcl-defaults");
  EXPECT_DOUBLE_EQ(FeatureSettings::pclDefaults().iss.salientRadiusM, 0.0001);  // PCL's default
  EXPECT_DOUBLE_EQ(FeatureSettings::pclDefaults().usc.radiusM, 2.0);
}

TEST(FeatureSettings, BadValuesAndNamesAreRejectedWithTheValidChoices) {
  FeatureSettings s;
  const Status range = s.setParameter("ISS", "gamma21", 2.0);
  EXPECT_FALSE(range.isOk());
  EXPECT_NE(range.message().find("outside"), std::string::npos);
  const Status name = s.setParameter("ISS", "gama21", 0.5);
  EXPECT_NE(name.message().find("salientRadiusM"), std::string::npos) << name.message();
  const Status group = s.setParameter("Frob", "x", 0.5);
  EXPECT_NE(group.message().find("USC"), std::string::npos) << group.message();
  EXPECT_FALSE(FeatureSettings::fromJson("{\"profile\": \"huge\"}").isOk());
  EXPECT_FALSE(FeatureSettings::fromJson("{\"ISS\": {\"gamma21\": \"a\"}}").isOk());
  EXPECT_FALSE(FeatureSettings::fromJson("not json").isOk());
  // Found by the asan stage's mutated inputs: a resolution whose scaled radii no parameter takes
  // was read, and the settings written from it were then refused.
  const auto huge = FeatureSettings::fromJson(R"({"profile": "scaled", "resolutionM": 2199023255520.05})");
  ASSERT_FALSE(huge.isOk());
  EXPECT_NE(huge.status().message().find("a resolution is a point spacing in metres"), std::string::npos)
      << huge.status().message();
  EXPECT_TRUE(FeatureSettings::fromJson(R"({"profile": "scaled", "resolutionM": 0.05})").isOk());
  EXPECT_FALSE(study::StudyConfig::fromJson(R"({"resolutionM": 1e12})").isOk());
}
