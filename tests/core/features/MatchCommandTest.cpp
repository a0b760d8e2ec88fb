// `loopscope-batch match` on a tiny dataset made here from two real bunny scans.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>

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
  std::string header, line;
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
