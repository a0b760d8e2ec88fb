// The pose graph on a simulated survey: the simulator's vehicle flies a lawnmower with cross
// lines, its DVL-INS model dead-reckons, submaps every 10 s; loop closures where the true
// track crosses itself, measured with ICP-like noise. Optimising with them lowers the
// submap-pose error against the truth; one wrong closure does not undo that; g2o round-trips.
#include <gtest/gtest.h>

#include <random>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/graph/GraphFormats.hpp"
#include "loopscope/core/graph/TrajectoryCorrection.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"
#include "loopscope/core/sim/Vehicle.hpp"
#include "support/TempDir.hpp"

namespace {
using namespace loopscope;

struct SimulatedSurvey {
  core::Manifest manifest;
  int loops = 0;
};

core::LoopVerdict accepted(const Eigen::Isometry3d& T, double sigmaRad, double sigmaM) {
  core::LoopVerdict v;
  v.alignment.T_target_source = T;
  core::Vector6d d;
  d << Eigen::Vector3d::Constant(sigmaRad * sigmaRad), Eigen::Vector3d::Constant(sigmaM * sigmaM);
  v.alignment.covariance = core::Matrix6d(d.asDiagonal());
  return v;
}

SimulatedSurvey simulate(unsigned seed) {
  std::vector<Eigen::Vector2d> wp;
  for (int i = 0; i < 4; ++i) {  // lines along x, then along y
    const double y = 15.0 * i;
    wp.emplace_back(i % 2 ? 60.0 : 0.0, y);
    wp.emplace_back(i % 2 ? 0.0 : 60.0, y);
  }
  for (int i = 0; i < 4; ++i) {
    const double x = 7.5 + 15.0 * i;
    wp.emplace_back(x, i % 2 ? 0.0 : 45.0);
    wp.emplace_back(x, i % 2 ? 45.0 : 0.0);
  }
  core::sim::VehicleSettings vehicle;
  vehicle.rateHz = 10.0;
  const auto truth = core::sim::flyTrack(wp, -20.0, vehicle, 0.0, seed);
  core::sim::DvlInsErrorModel model;  // dead reckoning from the start fix
  const auto nav = core::sim::estimateDive(truth, model, seed + 1);
  SimulatedSurvey s;
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < truth.size(); i += 100) at.push_back(i);  // a submap every 10 s
  for (std::size_t k = 0; k < at.size(); ++k) {
    core::SubmapEntry e;
    e.id = "s" + std::to_string(k);
    e.file = e.id + ".pcd";
    e.timestamp = truth[at[k]].t;
    e.T_world_submap_est = nav[at[k]].T_world_body;
    e.T_world_submap_true = truth[at[k]].T_world_body;
    s.manifest.submaps.push_back(e);
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const double sr = 0.1 * M_PI / 180.0, st = 0.02;
  std::vector<bool> used(at.size(), false);
  for (std::size_t a = 0; a < at.size(); ++a)
    for (std::size_t b = a + 6; b < at.size(); ++b) {
      const auto& A = s.manifest.submaps[a];
      const auto& B = s.manifest.submaps[b];
      if (used[a] || used[b]) continue;
      if ((A.T_world_submap_true->translation() - B.T_world_submap_true->translation()).head<2>().norm() > 4.0)
        continue;
      used[a] = used[b] = true;
      core::Vector6d xi;
      xi << sr * n(rng), sr * n(rng), sr * n(rng), st * n(rng), st * n(rng), st * n(rng);
      core::LoopClosure lc;
      lc.id = "lc" + std::to_string(s.loops++);
      lc.targetSubmap = A.id;
      lc.sourceSubmap = B.id;
      lc.verdict = accepted(A.T_world_submap_true->inverse() * *B.T_world_submap_true * core::expSE3(xi), sr, st);
      s.manifest.loopClosures.push_back(lc);
    }
  return s;
}

TEST(PoseGraph, ChainsSubmapsInTimeOrderAndAddsAcceptedClosures) {
  SimulatedSurvey s = simulate(11);
  ASSERT_GE(s.loops, 8);
  s.manifest.loopClosures[0].verdict->decision = core::VerdictDecision::Rejected;
  std::reverse(s.manifest.submaps.begin(), s.manifest.submaps.end());
  auto g = core::buildPoseGraph(s.manifest);
  ASSERT_TRUE(g) << g.status().message();
  ASSERT_EQ(g->vertices.size(), s.manifest.submaps.size());
  for (std::size_t i = 1; i < g->vertices.size(); ++i)
    EXPECT_LT(g->vertices[i - 1].timestamp, g->vertices[i].timestamp);
  std::size_t loops = 0;
  for (const auto& e : g->edges) {
    if (e.kind != core::EdgeKind::LoopClosure) {
      EXPECT_EQ(e.to, e.from + 1);
      const Eigen::Isometry3d Z = g->vertices[e.from].T_world.inverse() * g->vertices[e.to].T_world;
      EXPECT_LT((Z.matrix() - e.T_from_to.matrix()).norm(), 1e-9);
      continue;
    }
    ++loops;
    EXPECT_NE(e.label, "lc0") << "a rejected closure is not an edge";
  }
  EXPECT_EQ(loops, std::size_t(s.loops - 1));
}

TEST(PoseGraph, OptimisingWithCorrectClosuresLowersThePoseError) {
  const SimulatedSurvey s = simulate(11);
  auto c = core::correctTrajectory(s.manifest);
  ASSERT_TRUE(c) << c.status().message();
  ASSERT_TRUE(c->before && c->afterAligned);
  EXPECT_EQ(c->gatedEdges(), 0u);
  EXPECT_LT(c->afterAligned->meanTranslationM, 0.5 * c->beforeAligned->meanTranslationM)
      << "before " << c->beforeAligned->meanTranslationM << " m, after " << c->afterAligned->meanTranslationM << " m";
  EXPECT_LT(c->after->meanTranslationM, c->before->meanTranslationM);
}

TEST(PoseGraph, OneWrongClosureDoesNotBendTheMap) {
  const SimulatedSurvey good = simulate(11);
  auto base = core::correctTrajectory(good.manifest);
  ASSERT_TRUE(base);
  SimulatedSurvey bad = good;
  // A false match between two submaps 20 m apart: the closure claims they overlap.
  core::LoopClosure wrong;
  wrong.id = "wrong";
  wrong.targetSubmap = bad.manifest.submaps[3].id;
  wrong.sourceSubmap = bad.manifest.submaps[30].id;
  Eigen::Isometry3d T = core::rotationAboutVertical(0.35);
  T.translation() = Eigen::Vector3d(1.5, -2.0, 0.1);
  wrong.verdict = accepted(T, 0.1 * M_PI / 180.0, 0.02);
  bad.manifest.loopClosures.push_back(wrong);
  auto robust = core::correctTrajectory(bad.manifest);
  ASSERT_TRUE(robust);
  EXPECT_LE(robust->afterAligned->meanTranslationM, 1.1 * base->afterAligned->meanTranslationM);
  EXPECT_EQ(robust->gatedEdges(), 1u);
  EXPECT_EQ(robust->optimised.loops.back().label, "wrong");
  EXPECT_TRUE(robust->optimised.loops.back().gated);
  // Without the defences the same closure does bend it: the test can fail.
  core::OptimiseSettings naive;
  naive.loss = core::RobustLoss::None;
  naive.gateChi2 = 0.0;
  auto bent = core::correctTrajectory(bad.manifest, {}, naive);
  ASSERT_TRUE(bent);
  EXPECT_GT(bent->afterAligned->meanTranslationM, 1.5 * base->afterAligned->meanTranslationM);
}

TEST(PoseGraph, G2oWrittenAndReadBackIsTheSameGraph) {
  SimulatedSurvey s = simulate(12);
  core::PoseGraphSettings gs;
  gs.drift.aidedSigmaM = 0.3;  // with position priors
  auto g = core::buildPoseGraph(s.manifest, gs);
  ASSERT_TRUE(g);
  const std::string text = core::writeG2o(*g);
  EXPECT_NE(text.find("VERTEX_SE3:QUAT 0 "), std::string::npos);
  EXPECT_NE(text.find("EDGE_SE3:QUAT "), std::string::npos);
  auto back = core::parseG2o(text, "graph.g2o");
  ASSERT_TRUE(back) << back.status().message();
  ASSERT_EQ(back->vertices.size(), g->vertices.size());
  ASSERT_EQ(back->edges.size(), g->edges.size());
  for (std::size_t i = 0; i < g->vertices.size(); ++i) {
    EXPECT_EQ(back->vertices[i].id, g->vertices[i].id);
    EXPECT_LT((back->vertices[i].T_world.matrix() - g->vertices[i].T_world.matrix()).norm(), 1e-9);
    ASSERT_TRUE(back->vertices[i].positionPrior.has_value());
  }
  for (std::size_t k = 0; k < g->edges.size(); ++k) {
    const auto &a = g->edges[k], &b = back->edges[k];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_LT((a.T_from_to.matrix() - b.T_from_to.matrix()).norm(), 1e-9);
    EXPECT_LT((a.information - b.information).norm(), 1e-6 * a.information.norm());
  }
  EXPECT_FALSE(core::parseG2o("VERTEX_SE2 0 1 2 3\n", "x.g2o"));
  auto bad = core::parseG2o("VERTEX_SE3:QUAT 0 1 2 3 0 0 0 1\nEDGE_SE3:QUAT 0 7 0 0 0 0 0 0 1\n", "y.g2o");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("y.g2o:2"), std::string::npos);
}

TEST(PoseGraph, G2oInformationIsOfTheTranslationAndQuaternionError) {
  // One edge with rotation sigma 0.01 rad and translation sigma 0.1 m: g2o's [t; q.xyz] has
  // information 100 on t and 4 / 0.01^2 on q.xyz (q.xyz = phi / 2).
  core::PoseGraph g;
  g.vertices.resize(2);
  g.vertices[0].id = "a";
  g.vertices[1].id = "b";
  core::GraphEdge e;
  e.from = 0;
  e.to = 1;
  core::Vector6d d;
  d << 1e4, 1e4, 1e4, 100, 100, 100;
  e.information = d.asDiagonal();
  g.edges.push_back(e);
  const std::string text = core::writeG2o(g);
  const auto pos = text.find("EDGE_SE3:QUAT 0 1 ");
  ASSERT_NE(pos, std::string::npos);
  std::istringstream in(text.substr(pos + 18));
  double v[28];
  for (double& x : v) in >> x;
  EXPECT_NEAR(v[7], 100.0, 1e-9);     // I(0,0): t.x
  EXPECT_NEAR(v[7 + 15], 4e4, 1e-6);  // I(3,3): q.x
}

}  // namespace

TEST(PoseGraph, TheDatasetsNavigationRecordSetsTheDriftModel) {
  core::Manifest m = simulate(13).manifest;
  EXPECT_EQ(core::poseGraphSettingsFor(m).drift.aidedSigmaM, 0.0) << "no record: dead reckoning";
  core::setNavigationAiding(m, 0.3, 120.0);
  auto back = core::parseManifest(core::serializeManifest(m), "manifest.json");
  ASSERT_TRUE(back);
  const core::PoseGraphSettings s = core::poseGraphSettingsFor(*back);
  EXPECT_DOUBLE_EQ(s.drift.aidedSigmaM, 0.3);
  EXPECT_DOUBLE_EQ(s.drift.aidedTauS, 120.0);
  auto g = core::buildPoseGraph(*back, s);
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->vertices.front().positionPrior.has_value());
}

TEST(PoseGraph, ARawSurveyCarriesItsNavigationAidingAndRefusesNonsense) {
  test::TempDir tmp;
  core::raw::SurveyMeta meta;
  meta.navigationAidedSigmaM = 0.3;
  meta.navigationAidedTauS = 120.0;
  ASSERT_TRUE(core::raw::writeSurveyMeta(tmp.path().string(), meta));
  auto back = core::raw::readSurveyMeta(tmp.path().string());
  ASSERT_TRUE(back) << back.status().message();
  EXPECT_DOUBLE_EQ(back->navigationAidedSigmaM, 0.3);
  EXPECT_DOUBLE_EQ(back->navigationAidedTauS, 120.0);
  meta.navigationAidedSigmaM = -1.0;
  meta.navigationAidedTauS = 5.0;
  // Written as given only when > 0; a hand-edited negative value is refused on read.
  ASSERT_TRUE(core::raw::writeSurveyMeta(tmp.path().string(), core::raw::SurveyMeta{}));
  auto text = core::readWholeFile(tmp.file("survey.json"));
  ASSERT_TRUE(text);
  std::string edited = *text;
  edited.insert(edited.find('{') + 1, "\"navigation\": {\"aided_sigma_m\": -1, \"aided_tau_s\": 5},");
  ASSERT_TRUE(core::writeFileAtomically(tmp.file("survey.json"), edited));
  auto bad = core::raw::readSurveyMeta(tmp.path().string());
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("navigation"), std::string::npos) << bad.status().message();
}
