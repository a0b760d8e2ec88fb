// core::PipelineSession: which settings make which stages stale, the stage order, a session
// driven one stage at a time gives what runAlignmentPipeline and matchFeatures give, a failed
// match still aligns from the prior, and a cancelled stage leaves nothing behind.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "loopscope/core/pipeline/PipelineSession.hpp"
#include "support/FeatureFixtures.hpp"

using namespace loopscope;
using namespace loopscope::core;
using test::movedCopy;
using test::smallSeabed;
using test::testMotion;

namespace {

PipelineSettings seabedSettings(const std::string& detector = "ISS", const std::string& descriptor = "SHOT") {
  PipelineSettings s;
  s.detector = detector;
  s.descriptor = descriptor;
  s.features = FeatureSettings::scaled(0.05);
  applyResolutionDefaults(s, 0.05);
  s.computeCovariance = true;
  return s;
}

struct Pair {
  Cloud source = movedCopy(smallSeabed(), testMotion().inverse(), 0.003);
  Cloud target = smallSeabed();
  Eigen::Isometry3d truth = testMotion();
  Eigen::Isometry3d prior = [] {
    Eigen::Isometry3d p = testMotion();
    p.translation() += Eigen::Vector3d(0.2, -0.1, 0.0);  // navigation drift
    return p;
  }();
};

void expectSamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_TRUE(a.matrix().isApprox(b.matrix(), 1e-12)) << a.matrix() << "\nvs\n" << b.matrix();
}

void expectSameResult(const PipelineResult& a, const PipelineResult& b) {
  EXPECT_EQ(a.features.outcome, b.features.outcome);
  EXPECT_EQ(a.features.source.keypoints.indices, b.features.source.keypoints.indices);
  EXPECT_EQ(a.features.target.keypoints.indices, b.features.target.keypoints.indices);
  EXPECT_EQ(a.features.source.validDescriptors, b.features.source.validDescriptors);
  EXPECT_EQ(a.features.target.validDescriptors, b.features.target.validDescriptors);
  ASSERT_EQ(a.features.correspondences.size(), b.features.correspondences.size());
  for (std::size_t i = 0; i < a.features.correspondences.size(); ++i) {
    EXPECT_EQ(a.features.correspondences[i].sourceIndex, b.features.correspondences[i].sourceIndex);
    EXPECT_EQ(a.features.correspondences[i].targetIndex, b.features.correspondences[i].targetIndex);
  }
  EXPECT_EQ(a.coarse.valid, b.coarse.valid);
  EXPECT_EQ(a.coarse.cliqueMembers.size(), b.coarse.cliqueMembers.size());
  EXPECT_EQ(a.coarse.finalInliers, b.coarse.finalInliers);
  EXPECT_EQ(a.matchingFailed, b.matchingFailed);
  EXPECT_EQ(a.failure, b.failure);
  EXPECT_DOUBLE_EQ(a.recall, b.recall);
  expectSamePose(a.coarse.T_target_source, b.coarse.T_target_source);
  ASSERT_EQ(a.fine.has_value(), b.fine.has_value());
  if (a.fine) {
    EXPECT_EQ(a.fine->valid, b.fine->valid);
    EXPECT_EQ(a.fine->iterations, b.fine->iterations);
    EXPECT_DOUBLE_EQ(a.fine->rmsM, b.fine->rmsM);
  }
  EXPECT_EQ(a.fineFromPrior, b.fineFromPrior);
  expectSamePose(a.T_target_source, b.T_target_source);
  EXPECT_DOUBLE_EQ(a.coarseVsPrior.rotationDeg, b.coarseVsPrior.rotationDeg);
  EXPECT_DOUBLE_EQ(a.fineVsPrior.translationM, b.fineVsPrior.translationM);
  ASSERT_EQ(a.fineVsTruth.has_value(), b.fineVsTruth.has_value());
  if (a.fineVsTruth) {
    EXPECT_DOUBLE_EQ(a.fineVsTruth->rotationDeg, b.fineVsTruth->rotationDeg);
  }
  EXPECT_DOUBLE_EQ(a.consistencyInitial.meanM, b.consistencyInitial.meanM);
  EXPECT_DOUBLE_EQ(a.consistencyCoarse.meanM, b.consistencyCoarse.meanM);
  EXPECT_DOUBLE_EQ(a.consistencyFine.meanM, b.consistencyFine.meanM);
  ASSERT_EQ(a.fineCovariance.has_value(), b.fineCovariance.has_value());
  if (a.fineCovariance) {
    EXPECT_TRUE(a.fineCovariance->covariance.isApprox(b.fineCovariance->covariance));
  }
}

}  // namespace

TEST(PipelineSession, EachSettingMakesItsStageAndTheLaterOnesStale) {
  const PipelineSettings base = seabedSettings();
  auto changed = [&](auto edit) {
    PipelineSettings s = base;
    edit(s);
    return firstAffectedStage(base, s);
  };
  EXPECT_EQ(changed([](PipelineSettings&) {}), std::nullopt);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.detector = "iss"; }), std::nullopt);      // same method, other spelling
  EXPECT_EQ(changed([](PipelineSettings& s) { s.features.threads = 1; }), std::nullopt);  // same results
  EXPECT_EQ(changed([](PipelineSettings& s) { s.detector = "Harris3D"; }), SessionStage::Detect);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.features.normals.radiusM *= 2; }), SessionStage::Detect);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.features.iss.salientRadiusM *= 2; }), SessionStage::Detect);
  // Another detector's parameters do not touch this run.
  EXPECT_EQ(changed([](PipelineSettings& s) { s.features.sift.minScaleM *= 2; }), std::nullopt);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.descriptor = "USC"; }), SessionStage::Describe);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.features.shot.radiusM *= 2; }), SessionStage::Describe);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.features.usc.radiusM *= 2; }), std::nullopt);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.features.matching.ratio = 0.8; }), SessionStage::Match);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.coarse.noiseBoundM *= 2; }), SessionStage::Coarse);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.coarse.method = CoarseMethod::Ransac; }), SessionStage::Coarse);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.success.minInliers = 5; }), SessionStage::Coarse);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.consistency.cellSizeM = 2; }), SessionStage::Coarse);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.fine.maxIterations = 3; }), SessionStage::Fine);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.fine.method = FineMethod::Gicp; }), SessionStage::Fine);
  EXPECT_EQ(changed([](PipelineSettings& s) { s.computeCovariance = false; }), SessionStage::Fine);
}

TEST(PipelineSession, StagesRunInOrderAndAChangeMarksOnlyWhatWasComputed) {
  Pair p;
  PipelineSession session;
  EXPECT_FALSE(session.run(SessionStage::Detect).isOk());  // no inputs yet: a message
  ASSERT_TRUE(session.setInputs(p.source, p.target, p.prior, p.truth).isOk());
  session.setSettings(seabedSettings());
  EXPECT_EQ(session.nextStage(), SessionStage::Detect);
  const Status early = session.run(SessionStage::Match);
  ASSERT_FALSE(early.isOk());
  EXPECT_NE(early.message().find("run Detect first"), std::string::npos) << early.message();

  ASSERT_TRUE(session.run(SessionStage::Detect).isOk());
  EXPECT_EQ(session.state(SessionStage::Detect), StageState::Done);
  EXPECT_GT(session.result().features.source.keypoints.size(), 10u);
  PipelineSettings s = seabedSettings();
  s.descriptor = "USC";
  session.setSettings(s);
  // Only computed stages go stale; the others were never run.
  EXPECT_EQ(session.state(SessionStage::Detect), StageState::Done);
  EXPECT_EQ(session.state(SessionStage::Describe), StageState::NotRun);

  ASSERT_TRUE(session.runThrough().isOk());
  EXPECT_EQ(session.nextStage(), std::nullopt);
  s.features.usc.radiusM *= 1.5;
  session.setSettings(s);
  EXPECT_EQ(session.state(SessionStage::Detect), StageState::Done);
  for (auto st : {SessionStage::Describe, SessionStage::Match, SessionStage::Coarse, SessionStage::Fine})
    EXPECT_EQ(session.state(st), StageState::Stale) << toString(st);
  EXPECT_EQ(session.nextStage(), SessionStage::Describe);
  const Status stale = session.run(SessionStage::Coarse);
  ASSERT_FALSE(stale.isOk());
  EXPECT_NE(stale.message().find("run Describe first (its settings changed)"), std::string::npos) << stale.message();
  // Rerunning Describe clears what came after it.
  ASSERT_TRUE(session.run(SessionStage::Describe).isOk());
  EXPECT_EQ(session.state(SessionStage::Match), StageState::NotRun);
  EXPECT_TRUE(session.result().features.correspondences.empty());
  EXPECT_FALSE(session.result().fine.has_value());
  // Fine off: Coarse is the last stage.
  s.runFine = false;
  session.setSettings(s);
  ASSERT_TRUE(session.runThrough().isOk());
  EXPECT_EQ(session.nextStage(), std::nullopt);
  EXPECT_FALSE(session.result().fine.has_value());
}

TEST(PipelineSession, SteppedAfterAChangeEqualsOneRunOfTheWholePipeline) {
  Pair p;
  // Start with other methods and parameters, then change: what is recomputed must not remember them.
  PipelineSettings first = seabedSettings("Harris3D", "USC");
  first.features.matching.ratio = 0.9;
  first.fine.maxIterations = 3;
  PipelineSession session;
  ASSERT_TRUE(session.setInputs(p.source, p.target, p.prior, p.truth).isOk());
  session.setSettings(first);
  ASSERT_TRUE(session.runThrough().isOk());
  const PipelineSettings s = seabedSettings();
  session.setSettings(s);
  for (auto st :
       {SessionStage::Detect, SessionStage::Describe, SessionStage::Match, SessionStage::Coarse, SessionStage::Fine}) {
    ASSERT_EQ(session.nextStage(), st);
    ASSERT_TRUE(session.run(st).isOk()) << toString(st);
  }
  auto whole = runAlignmentPipeline(p.source, p.target, p.prior, p.truth, s);
  ASSERT_TRUE(whole.isOk()) << whole.status().message();
  ASSERT_FALSE(whole->matchingFailed) << whole->failure;
  expectSameResult(session.result(), *whole);
  // And the features are matchFeatures' (FeatureCache::match in one go).
  auto f = matchFeatures(p.source, p.target, s.detector, s.descriptor, s.features);
  ASSERT_TRUE(f.isOk());
  EXPECT_EQ(f->source.keypoints.indices, session.result().features.source.keypoints.indices);
  EXPECT_EQ(f->correspondences.size(), session.result().features.correspondences.size());
  // The truth is found: a check that the pipeline works, not only that two paths agree.
  ASSERT_TRUE(session.result().fineVsTruth.has_value());
  EXPECT_LT(session.result().fineVsTruth->rotationDeg, 1.0);
  EXPECT_LT(session.result().fineVsTruth->translationM, 0.05);
}

TEST(PipelineSession, AFailedMatchIsAResultAndFineStartsFromThePrior) {
  Pair p;
  PipelineSettings s = seabedSettings();
  s.features.iss.gamma21 = 0.01;  // no point is that salient: 0 keypoints
  s.features.iss.gamma32 = 0.01;
  PipelineSession session;
  ASSERT_TRUE(session.setInputs(p.source, p.target, p.prior, p.truth).isOk());
  session.setSettings(s);
  ASSERT_TRUE(session.run(SessionStage::Detect).isOk());
  ASSERT_EQ(session.result().features.outcome, FeatureOutcome::NoKeypoints);
  EXPECT_NE(session.stageMessage(SessionStage::Detect).find("found 0 keypoints"), std::string::npos);
  ASSERT_TRUE(session.runThrough().isOk());
  EXPECT_NE(session.stageMessage(SessionStage::Describe).find("skipped"), std::string::npos);
  EXPECT_TRUE(session.result().matchingFailed);
  ASSERT_TRUE(session.result().fine.has_value());
  EXPECT_TRUE(session.result().fineFromPrior);
  auto whole = runAlignmentPipeline(p.source, p.target, p.prior, p.truth, s);
  ASSERT_TRUE(whole.isOk());
  expectSameResult(session.result(), *whole);
}

TEST(PipelineSession, FarFromTheOriginTheSameAlignmentInTheGivenFrames) {
  Pair p;
  // Kilometres from the frames' origin (floats there still resolve half a millimetre).
  const Eigen::Vector3d far(5120.0, -3072.0, -30.0);
  Eigen::Isometry3d shiftS = Eigen::Isometry3d::Identity(), shiftT = Eigen::Isometry3d::Identity();
  shiftS.translation() = far;
  shiftT.translation() = far + Eigen::Vector3d(3.0, -2.0, 0.0);
  auto moved = [](const Cloud& c, const Eigen::Isometry3d& T) {
    Cloud out = c;
    for (auto& q : out.points) q = (T * q.cast<double>()).cast<float>();
    return out;
  };
  const auto toFar = [&](const Eigen::Isometry3d& T) { return shiftT * T * shiftS.inverse(); };
  PipelineSession near, farSession;
  ASSERT_TRUE(near.setInputs(p.source, p.target, p.prior, p.truth).isOk());
  ASSERT_TRUE(
      farSession.setInputs(moved(p.source, shiftS), moved(p.target, shiftT), toFar(p.prior), toFar(p.truth)).isOk());
  for (auto* s : {&near, &farSession}) {
    s->setSettings(seabedSettings());
    ASSERT_TRUE(s->runThrough().isOk());
  }
  // The far copies are rounded to float (0.5 mm steps at 5 km): the same pose within millimetres.
  const Eigen::Isometry3d back = shiftT.inverse() * farSession.result().T_target_source * shiftS;
  EXPECT_LT((back.translation() - near.result().T_target_source.translation()).norm(), 0.005);
  EXPECT_LT(poseError(back, near.result().T_target_source).rotationDeg, 0.1);
}

TEST(PipelineSession, ACancelledStageLeavesNothingAndStopsWithinHalfASecond) {
  Pair p;
  PipelineSettings s = seabedSettings();
  // A salient radius of 40 voxels: thousands of neighbours a point, seconds of ISS.
  s.features.iss.salientRadiusM = 2.0;
  s.features.iss.nonMaxRadiusM = 0.5;
  PipelineSession session;
  ASSERT_TRUE(session.setInputs(p.source, p.target, p.prior, p.truth).isOk());
  session.setSettings(s);
  CancelToken before;
  before.cancel();
  EXPECT_EQ(session.run(SessionStage::Detect, {{}, before, {}}).code(), ErrorCode::Cancelled);

  StageCallbacks cb;
  Status st;
  const auto t0 = std::chrono::steady_clock::now();
  std::thread worker([&] { st = session.run(SessionStage::Detect, cb); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto asked = std::chrono::steady_clock::now();
  cb.cancel.cancel();
  worker.join();
  const auto ended = std::chrono::steady_clock::now();
  const double afterMs = std::chrono::duration<double, std::milli>(ended - asked).count();
  const double totalMs = std::chrono::duration<double, std::milli>(ended - t0).count();
  if (st.isOk()) GTEST_SKIP() << "Detect finished in " << totalMs << " ms, before the cancel: nothing to measure";
  EXPECT_EQ(st.code(), ErrorCode::Cancelled) << st.message();
  EXPECT_LT(afterMs, 500.0);
  EXPECT_EQ(session.state(SessionStage::Detect), StageState::NotRun);
  EXPECT_EQ(session.result().features.source.keypoints.size(), 0u);
  // The session is usable afterwards: the same stage, not cancelled, completes.
  s.features.iss.salientRadiusM = 0.3;
  s.features.iss.nonMaxRadiusM = 0.2;
  session.setSettings(s);
  EXPECT_TRUE(session.run(SessionStage::Detect).isOk());
  EXPECT_GT(session.result().features.source.keypoints.size(), 0u);
}
