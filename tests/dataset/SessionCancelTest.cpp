// Cancel during each stage of a PipelineSession returns within half a second of the request,
// on a demo loop closure and on the full-resolution bunny scans, and leaves the stage NotRun.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <thread>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "loopscope/core/pipeline/PipelineSession.hpp"
#include "support/TestData.hpp"

using namespace loopscope;
using namespace loopscope::core;

namespace {

using Clock = std::chrono::steady_clock;
double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

/// Every stage once uncancelled (its duration), then again in a fresh session cancelled at half
/// that duration: the time from the request to the return, per stage.
void expectPromptCancel(const Cloud& source, const Cloud& target, const Eigen::Isometry3d& prior,
                        const std::string& what) {
  PipelineSettings s;
  s.detector = "ISS";
  s.descriptor = "USC";
  const double resolution = estimateResolution(source, 5000);
  s.features = FeatureSettings::scaled(resolution);
  applyResolutionDefaults(s, resolution);
  s.computeCovariance = true;
  PipelineSession reference;
  ASSERT_TRUE(reference.setInputs(source, target, prior).isOk());
  reference.setSettings(s);
  for (int k = 0; k < kSessionStageCount; ++k) {
    const auto stage = static_cast<SessionStage>(k);
    const auto t0 = Clock::now();
    ASSERT_TRUE(reference.run(stage).isOk()) << toString(stage);
    const double fullMs = msBetween(t0, Clock::now());

    PipelineSession session;
    ASSERT_TRUE(session.setInputs(source, target, prior).isOk());
    session.setSettings(s);
    if (k > 0) {
      ASSERT_TRUE(session.runThrough(static_cast<SessionStage>(k - 1)).isOk());
    }
    StageCallbacks cb;
    Status st;
    std::thread runner([&] { st = session.run(stage, cb); });
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(0.5 * fullMs));
    const auto asked = Clock::now();
    cb.cancel.cancel();
    runner.join();
    const double latencyMs = msBetween(asked, Clock::now());
    std::cout << what << " " << toString(stage) << ": " << fullMs << " ms uncancelled, returned " << latencyMs
              << " ms after the cancel (" << (st.isOk() ? "had finished" : st.message()) << ")\n";
    EXPECT_LT(latencyMs, 500.0) << what << " " << toString(stage);
    if (!st.isOk()) {
      EXPECT_EQ(st.code(), ErrorCode::Cancelled) << st.message();
      EXPECT_EQ(session.state(stage), StageState::NotRun);
    }
  }
}

}  // namespace

TEST(SessionCancel, EveryStageOfADemoLoopClosure) {
  const char* env = std::getenv("LOOPSCOPE_DEMO_DATASET");
  auto ds = Dataset::open(env ? env : LOOPSCOPE_DEMO_DATASET);
  ASSERT_TRUE(ds.isOk()) << ds.status().message();
  const LoopClosure* lc = ds->manifest().findLoopClosure("lc005");
  ASSERT_NE(lc, nullptr);
  auto src = ds->loadSubmap(lc->sourceSubmap);
  auto tgt = ds->loadSubmap(lc->targetSubmap);
  ASSERT_TRUE(src.isOk() && tgt.isOk());
  expectPromptCancel(*src, *tgt, lc->T_target_source_prior, "demo lc005");
}

TEST(SessionCancel, EveryStageOfTheFullResolutionBunny) {
  LOOPSCOPE_REQUIRE_REAL_DATA();
  auto src = loadCloud(test::realData("stanford_bunny_raw/bun045.ply"));
  auto tgt = loadCloud(test::realData("stanford_bunny_raw/bun000.ply"));
  ASSERT_TRUE(src.isOk() && tgt.isOk());
  expectPromptCancel(*src, *tgt, Eigen::Isometry3d::Identity(), "bunny");
}
