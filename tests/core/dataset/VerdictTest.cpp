// Verdicts in the manifest: stored with their alignment, round-tripped, merged like labels.
#include <gtest/gtest.h>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/dataset/ManifestFile.hpp"
#include "support/TempDir.hpp"

namespace {
using namespace loopscope;

core::Manifest twoLoops() {
  core::Manifest m;
  for (const char* id : {"a", "b", "c"}) {
    core::SubmapEntry s;
    s.id = id;
    s.file = std::string(id) + ".pcd";
    m.submaps.push_back(s);
  }
  for (const char* id : {"lc1", "lc2"}) {
    core::LoopClosure lc;
    lc.id = id;
    lc.sourceSubmap = "a";
    lc.targetSubmap = id == std::string("lc1") ? "b" : "c";
    m.loopClosures.push_back(lc);
  }
  return m;
}

core::LoopVerdict sample() {
  core::LoopVerdict v;
  v.decision = core::VerdictDecision::Accepted;
  v.decidedAt = "2026-12-17T16:00:00Z";
  v.alignment.T_target_source.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  v.alignment.detector = "ISS";
  v.alignment.descriptor = "USC";
  v.alignment.coarseInliers = 27;
  v.alignment.consistencyErrorM = 0.012;
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  C(0, 3) = C(3, 0) = 2e-5;
  v.alignment.covariance = C;
  v.alignment.settingsJson = R"({"noise_bound_m":0.2})";
  return v;
}

TEST(Verdict, RoundTripsThroughTheManifest) {
  core::Manifest m = twoLoops();
  ASSERT_TRUE(core::applyVerdict(m, "lc1", sample()));
  auto back = core::parseManifest(core::serializeManifest(m), "manifest.json");
  ASSERT_TRUE(back) << back.status().message();
  ASSERT_TRUE(back->loopClosures[0].verdict.has_value());
  EXPECT_EQ(*back->loopClosures[0].verdict, sample());
  EXPECT_FALSE(back->loopClosures[1].verdict.has_value());
  const auto p = core::verdictProgress(*back);
  EXPECT_EQ(p.accepted, 1);
  EXPECT_EQ(p.total, 2);
  EXPECT_FALSE(core::applyVerdict(m, "nope", sample()));
}

TEST(Verdict, BadVerdictsNameTheField) {
  core::Manifest m = twoLoops();
  ASSERT_TRUE(core::applyVerdict(m, "lc1", sample()));
  std::string text = core::serializeManifest(m);
  const auto at = text.find("\"accepted\"");
  ASSERT_NE(at, std::string::npos);
  std::string bad = text;
  bad.replace(at, 10, "\"maybe\"");
  auto r = core::parseManifest(bad, "m.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.status().message().find("loop_closures[0].verdict"), std::string::npos) << r.status().message();
  std::string asym = text;
  const auto c = asym.find("2e-05");
  ASSERT_NE(c, std::string::npos) << text;
  asym.replace(c, 5, "9e-05");  // the first of the two symmetric entries only
  EXPECT_FALSE(core::parseManifest(asym, "m.json"));
}

TEST(Verdict, MergeCarriesThisSessionsVerdictsOntoAnotherWritersFile) {
  test::TempDir tmp;
  core::Dataset ds = core::Dataset::create(tmp.path().string(), "v");
  ds.manifest() = twoLoops();
  for (const char* f : {"a.pcd", "b.pcd", "c.pcd"}) ASSERT_TRUE(core::writeFileAtomically(tmp.file(f), "x"));
  ASSERT_TRUE(ds.save());
  auto mine = core::ManifestFile::open(tmp.path().string());
  auto theirs = core::ManifestFile::open(tmp.path().string());
  ASSERT_TRUE(mine && theirs);
  ASSERT_TRUE(theirs->setLabel("lc2", {core::SceneCategory::Structured, "wreck"}));
  ASSERT_TRUE(theirs->save());
  ASSERT_TRUE(mine->setVerdict("lc1", sample()));
  auto saved = mine->save();
  ASSERT_TRUE(saved);
  EXPECT_EQ(*saved, core::SaveOutcome::Conflict);
  ASSERT_TRUE(mine->resolve(core::ConflictChoice::Merge));
  auto reread = core::Dataset::open(tmp.path().string());
  ASSERT_TRUE(reread);
  EXPECT_EQ(reread->manifest().loopClosures[1].category, core::SceneCategory::Structured);
  ASSERT_TRUE(reread->manifest().loopClosures[0].verdict.has_value());
  EXPECT_EQ(reread->manifest().loopClosures[0].verdict->alignment.coarseInliers, 27u);
}

}  // namespace
