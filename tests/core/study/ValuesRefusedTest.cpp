// Issue 21, "every value validated": values that used to be accepted silently (and so ran the
// defaults, or nonsense) are refused with a message naming the value.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/study/StudyConfig.hpp"
#include "support/BatchRunner.hpp"
#include "support/TempDir.hpp"

using loopscope::core::study::StudyConfig;
using loopscope::test::runBatch;

namespace {

void expectConfigRefused(const std::string& text, const std::string& words) {
  auto c = StudyConfig::fromJson(text);
  ASSERT_FALSE(c.isOk()) << text;
  EXPECT_NE(c.status().message().find(words), std::string::npos) << text << "\n -> " << c.status().message();
}

TEST(StudyConfigValues, AMisspelledKeyIsAnErrorWithASuggestion) {
  expectConfigRefused(R"({"detector": ["ISS"]})", "unknown key 'detector' (did you mean 'detectors'?)");
  expectConfigRefused(R"({"pipeline": {"enabeld": false}})", "did you mean 'enabled'?");
  expectConfigRefused(R"({"repeatability": {"noiseSigmas": [0.01]}})", "did you mean 'noiseSigmasM'?");
  expectConfigRefused(R"({"zzzzzzzz": 1})", "valid keys: detectors");
}

TEST(StudyConfigValues, GroupsMustBeObjectsAndNumbersInRange) {
  expectConfigRefused(R"({"fine": 5})", "'fine' must be an object");
  expectConfigRefused(R"({"pipeline": "on"})", "'pipeline' must be an object");
  expectConfigRefused(R"({"coarseMinInliers": -5})", "minInliers");
  expectConfigRefused(R"({"pipeline": {"consistencyCellM": 0}})", "consistencyCellM must be a number > 0");
  expectConfigRefused(R"({"repeatability": {"noiseSigmasM": [0.01, -0.02]}})", "noiseSigmasM must be >= 0");
  expectConfigRefused(R"({"repeatability": {"seed": -1}})", "seed must be a whole number");
  expectConfigRefused(R"({"resolutionM": -0.1})", "resolutionM must be a number >= 0");
}

TEST(StudyConfigValues, CommentsAsInTheDocsAreAllowed) {
  auto c = StudyConfig::fromJson(
      "{\n  \"profile\": \"scaled\",  // or \"pcl-defaults\"\n  /* a block */ "
      "\"detectors\": [\"ISS\"]\n}");
  ASSERT_TRUE(c.isOk()) << c.status().message();
  EXPECT_EQ(c->detectors, std::vector<std::string>{"ISS"});
}

TEST(ManifestValues, WideSchemaVersionsAndNonRigidBottomRowsAreRefused) {
  loopscope::test::TempDir tmp;
  const std::string good = R"({"schema_version": 1, "name": "x", "submaps": [
    {"id": "a", "file": "a.pcd", "T_world_submap_est": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}],
    "loop_closures": []})";
  ASSERT_TRUE(loopscope::core::writeFileAtomically(tmp.file("manifest.json"), good).isOk());
  std::ofstream(tmp.file("a.pcd")) << "";  // open checks the file is there, not what it holds
  auto opened = loopscope::core::Dataset::open(tmp.path().string());
  ASSERT_TRUE(opened.isOk()) << opened.status().message();
  const auto refused = [&](const std::string& text, const std::string& words) {
    ASSERT_TRUE(loopscope::core::writeFileAtomically(tmp.file("manifest.json"), text).isOk());
    auto ds = loopscope::core::Dataset::open(tmp.path().string());
    ASSERT_FALSE(ds.isOk()) << text;
    EXPECT_NE(ds.status().message().find(words), std::string::npos) << ds.status().message();
  };
  refused(std::regex_replace(good, std::regex("\"schema_version\": 1"), "\"schema_version\": 4294967297"),
          "is 4294967297");
  refused(std::regex_replace(good, std::regex("\\[0,0,0,1\\]\\]"), "[5,5,5,7]]"), "bottom row");
}

TEST(WrongTypes, AFieldOfTheWrongTypeIsAnErrorNotACrash) {
  // Found by fuzz_manifest and fuzz_settings: nlohmann's value() throws on a type mismatch, and
  // the exception ended the process (info, study, the GUI's open).
  auto m = loopscope::core::parseManifest(
      R"({"schema_version": 1, "submaps": [{"id": "a", "file": "a.pcd", "frame": 1.0}], "loop_closures": []})",
      "m.json");
  ASSERT_FALSE(m.isOk());
  EXPECT_NE(m.status().message().find("m.json: a field has the wrong type"), std::string::npos) << m.status().message();
  auto f = loopscope::core::FeatureSettings::fromJson(R"({"profile": "scaled", "resolutionM": {"x": 1}})");
  ASSERT_FALSE(f.isOk());
  EXPECT_NE(f.status().message().find("feature settings: a field has the wrong type"), std::string::npos)
      << f.status().message();
  expectConfigRefused(R"({"pipeline": {"detector": 7}})", "wrong type");
}

TEST(ReportInput, ADamagedTableIsAnErrorNotAnEmptyReport) {
  loopscope::test::TempDir tmp;
  ASSERT_TRUE(loopscope::core::writeFileAtomically(tmp.file("summary.json"), "{}").isOk());
  std::string noise;
  for (int i = 0; i < 4096; ++i) noise.push_back(static_cast<char>((i * 7919 + 13) % 251));
  ASSERT_TRUE(loopscope::core::writeFileAtomically(tmp.file("features.csv"), noise).isOk());
  const auto r = runBatch("report", tmp.path().string() + " --out " + tmp.file("report.html"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("features.csv: not a study table"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("report.html")));
}

struct CliCase {
  const char* command;
  const char* args;
  const char* option;
};

TEST(CliValues, NanNegativeZeroAndEmptyNumbersAreUsageErrors) {
  loopscope::test::TempDir tmp;
  const std::string dir = std::string(LOOPSCOPE_SOURCE_DIR) + "/tests/data";
  const std::string out = tmp.file("out");
  const std::string build = "--raw " + dir + " --out " + out + " ";
  const std::string pair = dir + " --detector ISS --descriptor SHOT ";
  const std::vector<CliCase> cases = {
      {"build", "--voxel -1", "--voxel"},
      {"build", "--voxel 0", "--voxel"},
      {"build", "--voxel nan", "--voxel"},
      {"build", "--voxel ''", "--voxel"},
      {"build", "--window inf", "--window"},
      {"build", "--hpr-radius nan", "--hpr-radius"},
      {"build", "--jobs -1", "--jobs"},
      {"match", "--ratio nan", "--ratio"},
      {"match", "--voxel -0.1", "--voxel"},
      {"match", "--threads 1.5", "--threads"},
      {"align", "--noise-bound -1", "--noise-bound"},
      {"align", "--noise-bound nan", "--noise-bound"},
      {"align", "--min-inliers 2.5", "--min-inliers"},
      {"simulate", "--seed -1", "--seed"},
      {"study", "--jobs -1", "--jobs"},
  };
  for (const auto& c : cases) {
    const std::string cmd = c.command;
    std::string args;
    if (cmd == "build")
      args = build + c.args;
    else if (cmd == "match" || cmd == "align")
      args = pair + c.args;
    else if (cmd == "simulate")
      args = "--preset tiny --out " + out + " " + c.args;
    else
      args = dir + " --out " + out + " " + c.args;
    const auto r = runBatch(cmd, args);
    EXPECT_EQ(r.rc, 2) << cmd << " " << args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.option), std::string::npos) << cmd << " " << args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << cmd << " " << args;
  }
}

}  // namespace
