// The evaluation study (issue 7) on a tiny synthetic dataset: resume, jobs, shards, config
// mismatch, failed loads, colour methods on geometry-only data, repeatability.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/pipeline/SuccessCriterion.hpp"
#include "loopscope/core/report/StudyReport.hpp"
#include "loopscope/core/study/Repeatability.hpp"
#include "loopscope/core/study/StudyRunner.hpp"
#include "support/StudyFixtures.hpp"

using namespace loopscope::core;
using namespace loopscope::core::study;
using namespace loopscope::test;
using namespace loopscope::core::report;
namespace fs = std::filesystem;

namespace {

StudyRunOptions optionsFor(const TempDir& tmp, const std::string& out, int jobs = 1) {
  StudyRunOptions o;
  o.datasetDir = tmp.file("ds");
  o.outDir = tmp.file(out);
  o.config = loopscope::test::tinyStudyConfig();
  o.jobs = jobs;
  return o;
}

/// The tables that must not depend on how the study was run.
std::string tables(const std::string& dir) {
  return loopscope::test::studyTables(dir);
}

class StudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    loopscope::test::makeTinyStudyDataset(tmp_->file("ds"));
    auto r = runStudy(optionsFor(*tmp_, "reference"));
    ASSERT_TRUE(r.isOk()) << r.status().message();
    ASSERT_TRUE(r->complete);
  }
  static void TearDownTestSuite() { delete tmp_; }
  static TempDir* tmp_;
};
TempDir* StudyTest::tmp_ = nullptr;

}  // namespace

/// A 2 m seabed with six rocks: small enough for a repeatability sweep in a unit test.
static Cloud smallRockySeabed() {
  SeabedSettings s;
  s.sizeM = 2.0;
  s.rocks = 6;
  return makeSyntheticSeabed(s);
}

TEST(Repeatability, DetectorAgainstItselfWithoutPerturbationIsOne) {
  const Cloud cloud = smallRockySeabed();
  const FeatureSettings fs = FeatureSettings::scaled(0.05);
  for (const char* det : {"ISS", "Harris3D"}) {
    auto sweep = measureRepeatability(cloud, det, fs, {{0.0, 0.0}}, 0.01, 7);
    ASSERT_TRUE(sweep.isOk()) << sweep.status().message();
    ASSERT_EQ(sweep->measures.size(), 1u);
    const auto& m = sweep->measures[0];
    EXPECT_GT(m.k1, 0u) << det;
    EXPECT_EQ(m.k1, m.k2) << det;
    EXPECT_DOUBLE_EQ(m.r, 1.0) << det;
  }
}

TEST(Repeatability, HeavyNoiseMakesFewerKeypointsRepeatable) {
  auto sweep = measureRepeatability(smallRockySeabed(), "ISS", FeatureSettings::scaled(0.05), {{0.0, 0.0}, {0.0, 0.05}},
                                    0.01, 7);
  ASSERT_TRUE(sweep.isOk()) << sweep.status().message();
  EXPECT_LT(sweep->measures[1].r, 0.5 * sweep->measures[0].r);
}

TEST(Repeatability, SharedCopiesGiveTheKeypointsOfOneSweepPerDetectorAndABadDetectorStopsOnlyItself) {
  const Cloud cloud = smallRockySeabed();
  const FeatureSettings fs = FeatureSettings::scaled(0.05);
  const std::vector<Perturbation> p{{0.0, 0.0}, {40.0, 0.0}, {0.0, 0.02}};
  const std::vector<std::string> dets{"ISS", "NoSuchDetector", "Harris3D", "SIFT3D"};
  auto all = measureRepeatabilityAll(cloud, dets, fs, p, 0.01, 7);
  ASSERT_EQ(all.size(), dets.size());
  EXPECT_FALSE(all[1].isOk());
  EXPECT_NE(all[1].status().message().find("NoSuchDetector"), std::string::npos) << all[1].status().message();
  for (std::size_t d : {0u, 2u, 3u}) {
    auto one = measureRepeatability(cloud, dets[d], fs, p, 0.01, 7);
    ASSERT_TRUE(one.isOk()) << one.status().message();
    ASSERT_TRUE(all[d].isOk()) << dets[d] << ": " << all[d].status().message();
    ASSERT_EQ(all[d]->measures.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(all[d]->measures[i].k1, one->measures[i].k1) << dets[d] << " " << i;
      EXPECT_EQ(all[d]->measures[i].k2, one->measures[i].k2) << dets[d] << " " << i;
      EXPECT_EQ(all[d]->measures[i].repeatable, one->measures[i].repeatable) << dets[d] << " " << i;
      EXPECT_GT(all[d]->measures[i].detectMs, 0.0);
    }
    EXPECT_GT(all[d]->measures[1].k2, 0u) << dets[d];
  }
}

TEST(Repeatability, CountsQueryPointsWithinEpsilonOnly) {
  const std::vector<Eigen::Vector3d> ref{{0, 0, 0}, {1, 0, 0}};
  const std::vector<Eigen::Vector3d> q{{0.005, 0, 0}, {1, 0.02, 0}, {5, 5, 5}};
  EXPECT_EQ(countWithin(q, ref, 0.01), 1u);
  EXPECT_EQ(countWithin(q, ref, 0.03), 2u);
}

TEST(StudyConfig, FineAlignmentSettingsRoundTripAndBadValuesSayWhatIsValid) {
  auto c =
      StudyConfig::fromJson(R"({"fine": {"method": "gicp", "maxIterations": 7, "maxCorrespondenceDistanceM": 0.3}})");
  ASSERT_TRUE(c.isOk()) << c.status().message();
  ASSERT_TRUE(c->alignment.fineMethod.has_value());
  EXPECT_EQ(*c->alignment.fineMethod, FineMethod::Gicp);
  EXPECT_EQ(c->alignment.fine.at("maxIterations"), 7);
  EXPECT_DOUBLE_EQ(c->alignment.fine.at("maxCorrespondenceDistanceM"), 0.3);
  auto again = StudyConfig::fromJson(c->toJson());
  ASSERT_TRUE(again.isOk());
  EXPECT_EQ(again->toJson(), c->toJson());
  // Nothing set: the canonical config carries empty objects (every value follows the resolution).
  EXPECT_NE(StudyConfig::defaults().toJson().find("\"fine\": {}"), std::string::npos);
  auto bad = StudyConfig::fromJson(R"({"fine": {"method": "ndt"}})");
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.status().message().find("icp, gicp"), std::string::npos) << bad.status().message();
  EXPECT_FALSE(StudyConfig::fromJson(R"({"fine": {"maxIterations": 0}})").isOk());
  EXPECT_FALSE(StudyConfig::fromJson(R"({"coarseNoiseBoundM": -1})").isOk());
  auto typo = StudyConfig::fromJson(R"({"coarse": {"noiseBound": 0.1}})");
  ASSERT_FALSE(typo.isOk());
  EXPECT_NE(typo.status().message().find("noiseBoundM"), std::string::npos) << typo.status().message();
}

TEST(StudyConfig, EarlierConfigKeysMeanTheSameStudy) {
  // resources/*.json of earlier versions: 0 = automatic, as before.
  auto legacy = StudyConfig::fromJson(
      R"({"coarseNoiseBoundM": 0, "coarseMinInliers": 10, "fine": {"method": "icp", "maxIterations": 50,
          "maxCorrespondenceDistanceM": 0}})");
  ASSERT_TRUE(legacy.isOk()) << legacy.status().message();
  auto set = StudyConfig::fromJson(R"({"coarseNoiseBoundM": 0.12, "coarseMinInliers": 5})");
  ASSERT_TRUE(set.isOk()) << set.status().message();
  EXPECT_DOUBLE_EQ(set->alignment.coarse.at("noiseBoundM"), 0.12);
  EXPECT_DOUBLE_EQ(set->alignment.success.at("minInliers"), 5);
  auto modern = StudyConfig::fromJson(R"({"coarse": {"noiseBoundM": 0.12}, "success": {"minInliers": 5}})");
  ASSERT_TRUE(modern.isOk());
  EXPECT_EQ(modern->toJson(), set->toJson());
}

TEST(StudyConfig, RoundTripsAndRejectsUnknownMethods) {
  StudyConfig c = loopscope::test::tinyStudyConfig();
  auto back = StudyConfig::fromJson(c.toJson());
  ASSERT_TRUE(back.isOk()) << back.status().message();
  EXPECT_EQ(back->toJson(), c.toJson());
  auto bad = StudyConfig::fromJson(R"({"detectors": ["Frobnicate3D"]})");
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.status().message().find("ISS"), std::string::npos) << bad.status().message();
  auto d = StudyConfig::fromJson("{}");
  ASSERT_TRUE(d.isOk());
  EXPECT_EQ(d->detectors.size() * d->descriptors.size(), 48u);
  EXPECT_EQ(d->repeatability.rotationsDeg.size(), 19u);
  EXPECT_EQ(d->repeatability.noiseSigmasM.size(), 11u);
}

TEST_F(StudyTest, WritesOneRowPerLoopClosureAndPairAndRecordsTheSettings) {
  const std::string dir = tmp_->file("reference");
  const std::string features = readText(fs::path(dir) / "features.csv");
  EXPECT_EQ(std::count(features.begin(), features.end(), '\n'), 1 + 3);
  EXPECT_NE(features.find("lc1,B,structured,structured,ISS,FPFH,scaled,0.05,"), std::string::npos) << features;
  const std::string summary = readText(fs::path(dir) / "summary.json");
  for (const char* key : {"\"checksum\"", "\"PCL\"", "\"featureSettings\"", "\"wallSeconds\"", "\"stageMs\"",
                          "\"repeatabilityNoise\"", "\"salientRadiusM\""}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  }
  EXPECT_TRUE(fs::exists(fs::path(dir) / "cells" / "lc0.csv"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "topdown" / "lc0.csv"));
  // Automatic alignment settings resolved from the 0.05 m resolution: noise bound 4 r, ICP
  // correspondences up to max(0.5, 10 r).
  const auto s = nlohmann::json::parse(summary);
  EXPECT_DOUBLE_EQ(s["alignment"]["coarseNoiseBoundM"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(s["alignment"]["fineMaxCorrespondenceDistanceM"].get<double>(), 0.5);
  EXPECT_EQ(s["alignment"]["fineMethod"], "icp");
  EXPECT_EQ(s["alignment"]["fineMaxIterations"], 50);
  // 2 submaps x 1 detector x (2 rotations + 1 noise level)
  const std::string rep = readText(fs::path(dir) / "repeatability.csv");
  EXPECT_EQ(std::count(rep.begin(), rep.end(), '\n'), 1 + 6);
}

TEST_F(StudyTest, FindsTheKnownPoseOnTheSyntheticLoopClosures) {
  const std::string pipeline = readText(fs::path(tmp_->file("reference")) / "pipeline.csv");
  EXPECT_NE(pipeline.find(",ok,"), std::string::npos) << pipeline;
}

TEST_F(StudyTest, ResumeAfterCancelEqualsAnUninterruptedRun) {
  StudyRunOptions o = optionsFor(*tmp_, "resumed");
  CancelToken cancel;
  int finished = 0;  // stop after two units, as a crash or Ctrl-C would
  auto first = runStudy(
      o,
      [&](double, const std::string& m) {
        if (m.find("last ") != std::string::npos && ++finished == 2) cancel.cancel();
      },
      cancel);
  ASSERT_TRUE(first.isOk()) << first.status().message();
  EXPECT_TRUE(first->cancelled);
  EXPECT_FALSE(first->complete);
  EXPECT_EQ(first->unitsRun, 2u);
  EXPECT_LT(first->unitsRun, first->unitsInShard);
  auto second = runStudy(o);
  ASSERT_TRUE(second.isOk()) << second.status().message();
  EXPECT_TRUE(second->complete);
  EXPECT_EQ(second->unitsResumed, first->unitsRun);
  EXPECT_EQ(tables(o.outDir), tables(tmp_->file("reference")));
  // A crash that lost part files: the rerun redoes just those.
  fs::remove(fs::path(o.outDir) / "parts" / "lc-0001-lc1.json");
  fs::remove(fs::path(o.outDir) / "parts" / "submap-0000-sm0.json");
  auto third = runStudy(o);
  ASSERT_TRUE(third.isOk());
  EXPECT_EQ(third->unitsRun, 2u);
  EXPECT_EQ(tables(o.outDir), tables(tmp_->file("reference")));
}

TEST_F(StudyTest, TwoJobsGiveTheSameTablesAsOne) {
  auto r = runStudy(optionsFor(*tmp_, "jobs2", 2));
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_EQ(tables(tmp_->file("jobs2")), tables(tmp_->file("reference")));
}

TEST_F(StudyTest, ShardsMergeToTheUnshardedResult) {
  std::vector<std::string> dirs;
  for (int k = 1; k <= 2; ++k) {
    StudyRunOptions o = optionsFor(*tmp_, "shard" + std::to_string(k));
    o.shardIndex = k;
    o.shardCount = 2;
    auto r = runStudy(o);
    ASSERT_TRUE(r.isOk()) << r.status().message();
    EXPECT_TRUE(r->complete);
    EXPECT_EQ(r->unitsInShard, k == 1 ? 3u : 2u);  // lc0, lc2, sm0 | lc1, sm2
    dirs.push_back(o.outDir);
  }
  EXPECT_NE(tables(dirs[0]), tables(tmp_->file("reference")));
  auto merged = mergeStudies(dirs, tmp_->file("merged"));
  ASSERT_TRUE(merged.isOk()) << merged.status().message();
  EXPECT_TRUE(merged->complete);
  EXPECT_EQ(tables(tmp_->file("merged")), tables(tmp_->file("reference")));
}

TEST_F(StudyTest, ADifferentConfigRefusesToResumeUnlessForced) {
  StudyRunOptions o = optionsFor(*tmp_, "mismatch");
  ASSERT_TRUE(runStudy(o).isOk());
  ASSERT_TRUE(o.config.alignment.set("success", "minInliers", 7).isOk());
  auto refused = runStudy(o);
  ASSERT_FALSE(refused.isOk());
  EXPECT_NE(refused.status().message().find("--force"), std::string::npos) << refused.status().message();
  EXPECT_NE(refused.status().message().find("config differs"), std::string::npos) << refused.status().message();
  o.force = true;
  auto forced = runStudy(o);
  ASSERT_TRUE(forced.isOk()) << forced.status().message();
  EXPECT_EQ(forced->unitsResumed, 0u);
  EXPECT_TRUE(forced->complete);
}

TEST(Study, SubmapThatFailsToLoadIsReportedAndTheRestContinue) {
  TempDir tmp;
  loopscope::test::makeTinyStudyDataset(tmp.file("ds"));
  { std::ofstream(tmp.file("ds/submaps/sm3.pcd"), std::ios::trunc) << "not a point cloud\n"; }
  StudyRunOptions o = optionsFor(tmp, "out");
  o.config.pipelineEnabled = false;
  o.config.repeatability.enabled = false;
  auto r = runStudy(o);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_EQ(r->loadFailures, 1u);
  const std::string features = readText(fs::path(o.outDir) / "features.csv");
  EXPECT_NE(features.find("lc1,B,structured,structured,ISS,FPFH,scaled,0.05,load_failed,"), std::string::npos)
      << features;
  EXPECT_NE(features.find("lc0,A,unstructured,unstructured,ISS,FPFH,scaled,0.05,ok,"), std::string::npos) << features;
  EXPECT_NE(readText(fs::path(o.outDir) / "summary.json").find("sm3.pcd"), std::string::npos);
}

TEST(Study, ColourMethodOnAGeometryOnlyDatasetIsARowNotACrash) {
  TempDir tmp;
  loopscope::test::makeTinyStudyDataset(tmp.file("ds"), /*colored=*/false);
  StudyRunOptions o = optionsFor(tmp, "out");
  o.config.descriptors = {"PFHRGB"};
  o.config.pipelineEnabled = false;
  o.config.repeatability.enabled = false;
  auto r = runStudy(o);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  const std::string features = readText(fs::path(o.outDir) / "features.csv");
  EXPECT_NE(features.find("lc0,A,unstructured,unstructured,ISS,PFHRGB,scaled,0.05,unsupported,"), std::string::npos)
      << features;
}

TEST(Study, BadShardIsRefused) {
  EXPECT_FALSE(parseShard("3/2").isOk());
  EXPECT_FALSE(parseShard("1").isOk());
  auto ok = parseShard("2/4");
  ASSERT_TRUE(ok.isOk());
  EXPECT_EQ(ok->first, 2);
  EXPECT_EQ(ok->second, 4);
}

TEST_F(StudyTest, ReportRendersEveryTableAndPlot) {
  auto path = writeStudyReport(tmp_->file("reference"));
  ASSERT_TRUE(path.isOk()) << path.status().message();
  const std::string html = readText(*path);
  for (const char* id : {"study", "missing", "dataset-summary", "detector-time", "success-grid", "success-category",
                         "feature-time", "repeatability", "iss-errors", "consistency", "top-down", "gt-errors",
                         "beside-the-paper", "success-sensitivity"}) {
    EXPECT_NE(html.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
  }
  EXPECT_NE(html.find("Results complete."), std::string::npos);
  EXPECT_GE(std::count(html.begin(), html.end(), '<'), 100);
  // Core has no plotting: without a renderer every figure is listed by its caption, undrawn
  // (tests/report draws them with loopscope_report).
  std::size_t figures = 0;
  for (auto p = html.find("<p class=\"warn\">Figure "); p != std::string::npos;
       p = html.find("<p class=\"warn\">Figure ", p + 1)) {
    ++figures;
  }
  EXPECT_EQ(figures, 12u);  // sensitivity x2, repeatability x2, ISS x3, consistency, top-down x2, ground truth x2
  EXPECT_NE(html.find("not drawn: no plot renderer"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing external
}

namespace {
/// features.csv as header -> column index plus rows (the tiny study's messages hold no commas).
struct Table {
  std::map<std::string, std::size_t> col;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(std::size_t r, const std::string& name) const { return rows[r].at(col.at(name)); }
};
Table readTable(const fs::path& p) {
  std::istringstream in(readText(p));
  Table t;
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream ss(s);
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.emplace_back();
    return out;
  };
  std::getline(in, line);
  const auto header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) t.col[header[i]] = i;
  while (std::getline(in, line)) {
    t.rows.push_back(split(line));
    t.rows.back().resize(header.size());
  }
  return t;
}
}  // namespace

TEST_F(StudyTest, RowsCarryGroundTruthDiagnosticsWhenTheTruthIsKnown) {
  // Source = target moved rigidly (same samples): everything overlaps, every keypoint repeats.
  const Table t = readTable(fs::path(tmp_->file("reference")) / "features.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    EXPECT_GT(std::stod(t.at(r, "overlap_true")), 0.95) << r;
    EXPECT_GT(std::stod(t.at(r, "keypoint_repeatability_true")), 0.9) << r;
    const auto matches = std::stoul(t.at(r, "correspondences")), trueMatches = std::stoul(t.at(r, "true_matches"));
    EXPECT_LE(trueMatches, matches);
    EXPECT_LE(std::stoul(t.at(r, "true_matches_2r")), trueMatches);
    EXPECT_LE(std::stoul(t.at(r, "true_inliers")), std::stoul(t.at(r, "inliers")));
    if (t.at(r, "success") == "1") {
      // A correct estimate: its inliers are true matches, and its pose error is what the errors say.
      EXPECT_GE(std::stoul(t.at(r, "true_inliers")), 10u);
      EXPECT_LT(std::stod(t.at(r, "coarse_trans_vs_truth_m")), 0.05);
    }
    // The estimate's errors are kept whenever the solver made one, accepted or not.
    EXPECT_EQ(t.at(r, "coarse_estimated") == "1", !t.at(r, "coarse_trans_vs_prior_m").empty()) << r;
  }
}

TEST(SuccessCriterion, InlierCountAndPriorGateEachRejectWithAReason) {
  SuccessCriterion c;
  EXPECT_TRUE(c.accepts(10, {1.0, 5.0}));  // no gate by default: only the inliers count
  EXPECT_FALSE(c.accepts(9, {0.0, 0.0}));
  EXPECT_NE(c.rejection(9, {}).find("fewer than the minimum 10"), std::string::npos);
  c.maxRotationVsPriorDeg = 5.0;
  c.maxTranslationVsPriorM = 1.0;
  EXPECT_TRUE(c.accepts(12, {4.9, 0.99}));
  EXPECT_FALSE(c.accepts(12, {5.1, 0.1}));
  EXPECT_FALSE(c.accepts(12, {0.1, 1.1}));
  EXPECT_NE(c.rejection(12, {0.1, 1.1}).find("from the navigation prior"), std::string::npos);
  EXPECT_NE(c.describe().find("5 deg / 1 m"), std::string::npos) << c.describe();
  EXPECT_FALSE(setParameter(c, "minInliers", 2).isOk());
  EXPECT_TRUE(setParameter(c, "minInliers", 3).isOk());
  EXPECT_EQ(c.minInliers, 3u);
}
