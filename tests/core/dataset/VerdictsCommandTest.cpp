// `loopscope-batch verdicts`: pre-filled verdicts, saved one by one, so kill -9 loses only the
// loop closure being aligned and a rerun finishes the rest; engineer verdicts are never replaced.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "loopscope/core/io/CloudIO.hpp"
#include "support/BatchRunner.hpp"
#include "support/SyntheticSeabed.hpp"
#include "support/TempDir.hpp"

namespace {
using namespace loopscope;

void makeDataset(const test::TempDir& tmp, int loops) {
  const core::Cloud c = test::makeSyntheticSeabed();
  ASSERT_TRUE(core::saveCloudPcd(tmp.file("a.pcd"), c).isOk());
  ASSERT_TRUE(core::saveCloudPcd(tmp.file("b.pcd"), c).isOk());
  core::Dataset ds = test::twoSubmapDataset(tmp.path().string(), "v", "s0", "a.pcd", "s1", "b.pcd");
  ds.manifest().submaps[1].timestamp = 10.0;
  for (int i = 0; i < loops; ++i) {
    core::LoopClosure lc;
    lc.id = "lc" + std::to_string(i);
    lc.sourceSubmap = "s0";
    lc.targetSubmap = "s1";
    lc.T_target_source_prior.translation() = Eigen::Vector3d(0.1, -0.05, 0.0);
    ds.manifest().loopClosures.push_back(lc);
  }
  ASSERT_TRUE(ds.save());
}

int verdicts(const test::TempDir& tmp) {
  auto ds = core::Dataset::open(tmp.path().string());
  if (!ds) return -1;
  int n = 0;
  for (const auto& lc : ds->manifest().loopClosures) n += lc.verdict.has_value();
  return n;
}

TEST(VerdictsCommand, DecidesEveryLoopClosureAndKeepsTheEngineersVerdicts) {
  test::TempDir tmp;
  makeDataset(tmp, 3);
  {
    auto ds = core::Dataset::open(tmp.path().string());
    core::LoopVerdict mine;
    mine.decision = core::VerdictDecision::Rejected;
    ASSERT_TRUE(core::applyVerdict(ds->manifest(), "lc1", mine));
    ASSERT_TRUE(ds->save());
  }
  const auto r = test::runBatch("verdicts", tmp.path().string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("2 loop closure(s) to decide"), std::string::npos) << r.out;
  auto ds = core::Dataset::open(tmp.path().string());
  ASSERT_TRUE(ds);
  const auto& lcs = ds->manifest().loopClosures;
  ASSERT_TRUE(lcs[0].verdict && lcs[2].verdict);
  EXPECT_EQ(lcs[0].verdict->decision, core::VerdictDecision::Accepted) << r.out;
  EXPECT_FALSE(lcs[0].verdict->reviewed);
  EXPECT_TRUE(lcs[0].verdict->alignment.covariance.has_value());
  EXPECT_EQ(lcs[1].verdict->decision, core::VerdictDecision::Rejected) << "the engineer's verdict was replaced";
  EXPECT_TRUE(lcs[1].verdict->reviewed);
  // export-graph and optimise on the result.
  const auto g = test::runBatch("export-graph", tmp.path().string() + " --out " + tmp.file("g.g2o"));
  ASSERT_EQ(g.rc, 0) << g.out;
  EXPECT_NE(g.out.find("2 loop-closure edges"), std::string::npos) << g.out;
  const auto o = test::runBatch("optimise", tmp.path().string());
  ASSERT_EQ(o.rc, 0) << o.out;
  EXPECT_TRUE(std::ifstream(tmp.file("trajectory-optimised.tum")).good());
  EXPECT_NE(test::runBatch("optimise", tmp.path().string() + " --aided-sigma nan").rc, 0);
}

TEST(VerdictsCommand, AKillLosesOnlyTheLoopClosureInProgress) {
  test::TempDir tmp;
  makeDataset(tmp, 25);
  const std::string log = tmp.file("log.txt");
  // Start, wait for the second verdict to be saved, kill -9.
  const std::string cmd = std::string(LOOPSCOPE_BATCH_EXE) + " verdicts " + tmp.path().string() + " > " + log +
                          " 2>&1 & pid=$!; for i in $(seq 600); do grep -q '^\\[2/' " + log +
                          " 2>/dev/null && break; sleep 0.05; done; kill -9 $pid; wait $pid 2>/dev/null; true";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const int after = verdicts(tmp);
  EXPECT_GE(after, 2) << "the saved verdicts were lost";
  EXPECT_LT(after, 25) << "the run finished before the kill; the test did not test";
  const auto r = test::runBatch("verdicts", tmp.path().string());
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find(std::to_string(25 - after) + " loop closure(s) to decide"), std::string::npos) << r.out;
  EXPECT_EQ(verdicts(tmp), 25);
}

}  // namespace
