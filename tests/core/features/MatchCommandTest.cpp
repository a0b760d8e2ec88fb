// `loopscope-batch match` on a tiny dataset made here from two real bunny scans.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "support/BatchRunner.hpp"
#include "support/TempDir.hpp"
#include "support/TestData.hpp"

using namespace loopscope::core;
using loopscope::test::realData;
using loopscope::test::TempDir;

using loopscope::test::BatchRun;
using loopscope::test::makeBunnyDataset;

namespace {
loopscope::test::BatchRun runBatch(const std::string& args) {
  return loopscope::test::runBatch("match", args);
}
}  // namespace

TEST(MatchCommand, MatchesARealScanPairAndWritesCorrespondences) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  TempDir tmp;
  makeBunnyDataset(tmp);
  const std::string csv = tmp.file("corr.csv"), json = tmp.file("corr.json");
  const BatchRun r = runBatch(tmp.path().string() + " --lc lc1 --detector ISS --descriptor FPFH --profile scaled " +
                              "--voxel 0.003 --out " + csv);
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("ISS + FPFH, profile scaled"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("matches"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("correct"), std::string::npos) << r.out;
  std::ifstream in(csv);
  std::string bound, header, line;
  ASSERT_TRUE(std::getline(in, bound));
  EXPECT_EQ(bound.rfind("# noise_bound_m=", 0), 0u) << bound;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header.rfind("source_index,target_index,descriptor_distance", 0), 0u);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_GT(rows, 5);
  const BatchRun j = runBatch(tmp.path().string() + " --lc lc1 --detector iss --descriptor SHOT --profile scaled " +
                              "--voxel 0.003 --ratio 0.9 --out " + json);
  ASSERT_EQ(j.rc, 0) << j.out;
  std::ifstream jin(json);
  const std::string text((std::istreambuf_iterator<char>(jin)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"timingsMs\""), std::string::npos);
  EXPECT_NE(text.find("\"profile\": \"scaled\""), std::string::npos);
}

// match --out, then coarse on that file alone: align's coarse result (the file carries align's
// noise bound), where the plain 5 cm default would be another solve.
TEST(MatchCommand, CoarseOnItsCsvGivesAlignsCoarseResult) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  TempDir tmp;
  makeBunnyDataset(tmp);
  const std::string csv = tmp.file("corr.csv");
  const std::string args = tmp.path().string() + " --lc lc1 --detector ISS --descriptor FPFH --voxel 0.003";
  ASSERT_EQ(runBatch(args + " --out " + csv).rc, 0);
  const BatchRun a = loopscope::test::runBatch("align", args + " --fine none --json");
  ASSERT_TRUE(a.rc == 0 || a.rc == 3) << a.out;
  const auto aligned = nlohmann::json::parse(a.out.substr(a.out.find('{')));
  const BatchRun c = loopscope::test::runBatch("coarse", csv + " --json");
  ASSERT_TRUE(c.rc == 0 || c.rc == 3) << c.out;
  const auto coarse = nlohmann::json::parse(c.out);
  EXPECT_EQ(coarse["noise_bound_from"], "the file");
  EXPECT_NEAR(coarse["noise_bound_m"].get<double>(), aligned["noise_bound_m"].get<double>(), 1e-7);
  EXPECT_EQ(coarse["correspondences"], aligned["correspondences"]);
  EXPECT_EQ(coarse["clique"], aligned["coarse"]["clique"]);
  EXPECT_EQ(coarse["final_inliers"].size(), aligned["coarse"]["inliers"].get<std::size_t>());
  EXPECT_EQ(coarse["matching_failed"], aligned["matching_failed"]);
  EXPECT_GE(coarse["clique"].get<int>(), 3) << "the bunny pair should give a clique to compare";
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(coarse["T_target_source"][i][k].get<double>(),
                  aligned["coarse"]["T_target_source"][i][k].get<double>(), 1e-6)
          << i << "," << k;
}

TEST(MatchCommand, BadNamesAndColourNeedsAreClearErrors) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  TempDir tmp;
  makeBunnyDataset(tmp);
  const BatchRun unknown = runBatch(tmp.path().string() + " --lc lc1 --detector Moravec --descriptor FPFH");
  EXPECT_EQ(unknown.rc, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("valid: ISS, Harris3D"), std::string::npos) << unknown.out;
  const BatchRun colour =
      runBatch(tmp.path().string() + " --lc lc1 --detector ISS --descriptor PFHRGB --profile scaled");
  EXPECT_EQ(colour.rc, 1) << colour.out;
  EXPECT_NE(colour.out.find("PFHRGB needs colour"), std::string::npos) << colour.out;
  const BatchRun lc = runBatch(tmp.path().string() + " --lc nope --detector ISS --descriptor FPFH");
  EXPECT_EQ(lc.rc, 1) << lc.out;
  EXPECT_NE(lc.out.find("lc1"), std::string::npos) << lc.out;
  const BatchRun none =
      runBatch(tmp.path().string() + " --lc lc1 --detector ISS --descriptor FPFH --profile pcl-defaults");
  EXPECT_EQ(none.rc, 3) << none.out;
  EXPECT_NE(none.out.find("0 keypoints"), std::string::npos) << none.out;
  // The default profile is "scaled": it finds keypoints where PCL's own radii find none.
  const BatchRun byDefault = runBatch(tmp.path().string() + " --lc lc1 --detector ISS --descriptor FPFH --voxel 0.003");
  EXPECT_EQ(byDefault.rc, 0) << byDefault.out;
  EXPECT_NE(byDefault.out.find("profile scaled"), std::string::npos) << byDefault.out;
}
