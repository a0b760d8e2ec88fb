// JSON nested beyond any loopscope file (100,000 levels crashed every reader by recursion) is
// refused before parsing, naming the file and the limit; ordinary depth still reads.
#include <gtest/gtest.h>

#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/study/StudyConfig.hpp"

using namespace loopscope::core;
using loopscope::core::study::StudyConfig;

namespace {
std::string nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') + std::string(static_cast<std::size_t>(depth), ']');
}
std::string manifestWith(const std::string& unknown) {
  return R"({"schema_version": 1, "name": "deep", "submaps": [], "loop_closures": [], "x_kept": )" + unknown + "}";
}
}  // namespace

TEST(DeepJson, AManifestNestedTooDeepIsRefusedNamingTheFile) {
  auto deep = parseManifest(manifestWith(nested(100000)), "/data/ds/manifest.json");
  ASSERT_FALSE(deep.isOk());
  EXPECT_NE(deep.status().message().find("/data/ds/manifest.json"), std::string::npos) << deep.status().message();
  EXPECT_NE(deep.status().message().find("nested more than 256 levels"), std::string::npos);
  // Brackets inside strings are text, not nesting.
  auto quoted = parseManifest(manifestWith("\"" + nested(1000) + "\""), "m.json");
  EXPECT_TRUE(quoted.isOk()) << quoted.status().message();
  // Unknown fields of ordinary depth are still kept.
  auto ok = parseManifest(manifestWith(nested(200)), "m.json");
  EXPECT_TRUE(ok.isOk()) << ok.status().message();
}

TEST(DeepJson, StudyConfigAndFeatureSettingsToo) {
  auto config = StudyConfig::fromJson(R"({"featureSettings": )" + nested(100000) + "}");
  ASSERT_FALSE(config.isOk());
  EXPECT_NE(config.status().message().find("study config"), std::string::npos) << config.status().message();
  EXPECT_NE(config.status().message().find("nested more than 256"), std::string::npos);
  auto features = FeatureSettings::fromJson(nested(50000));
  ASSERT_FALSE(features.isOk());
  EXPECT_NE(features.status().message().find("nested more than 256"), std::string::npos);
}
