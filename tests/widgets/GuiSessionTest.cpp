// The GUI session around the pipeline: a settings change greys what it makes stale and Step
// recomputes from there, clearing later results and plots; Esc stops every stage within half a
// second and shows nothing of it; a failed open leaves the window as it was; a scripted run
// with a bad file exits non-zero with the error on stderr.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QMenu>
#include <QProcess>
#include <QSpinBox>
#include <QStatusBar>
#include <cmath>
#include <fstream>
#include <iostream>

#include "GuiFixture.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/views/RecallPlot.hpp"

using namespace loopscope;
using test::Gui;
using widgets::Stage;

namespace {

void stepAndWait(widgets::MainWindow& w, int times = 1) {
  for (int i = 0; i < times; ++i) {
    w.step();
    ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  }
}

template <class Spin>
Spin* parameter(widgets::MainWindow& w, const char* name) {
  auto* s = w.methods()->findChild<Spin*>(name);
  EXPECT_NE(s, nullptr) << name;
  return s;
}

/// Starts `stage`, lets it run `ms`, presses Cancel; the milliseconds until the window is idle,
/// or -1 when the stage had already finished (nothing measured).
double cancelDuring(widgets::MainWindow& w, Stage stage, int ms = 400) {
  w.runStage(stage);
  QTest::qWait(ms);
  if (!w.isRunning()) return -1.0;
  QElapsedTimer t;
  t.start();
  w.cancel();
  if (!test::waitFor([&] { return !w.isRunning(); }, 30000)) return 1e9;
  return static_cast<double>(t.elapsed());
}

}  // namespace

TEST_F(Gui, AParameterChangeGreysItsStagesAndStepRecomputesFromThere) {
  stepAndWait(*window_, 5);  // Detect .. Fine
  auto* results = window_->results();
  ASSERT_NE(results->text("fine"), "-");
  ASSERT_GT(results->icpPointsPlotted(), 0);
  EXPECT_FALSE(results->isStale("keypoints"));
  // A descriptor parameter: Detect stays current, Describe and later go grey.
  parameter<QDoubleSpinBox>(*window_, "SHOT.radiusM")
      ->setValue(parameter<QDoubleSpinBox>(*window_, "SHOT.radiusM")->value() * 1.25);
  ASSERT_TRUE(test::waitFor([&] { return results->isStale("descriptors"); }, 10000));
  EXPECT_FALSE(results->isStale("keypoints"));
  EXPECT_TRUE(results->isStale("fine"));
  // A detector parameter: everything is stale, and Step runs Detect again.
  auto* salient = parameter<QDoubleSpinBox>(*window_, "ISS.salientRadiusM");
  const QString keypointsBefore = results->text("keypoints");
  salient->setValue(salient->value() * 1.5);
  ASSERT_TRUE(test::waitFor([&] { return results->isStale("keypoints"); }, 10000));
  QStringList seen;
  QObject::connect(window_.get(), &widgets::MainWindow::stageStarted, window_.get(),
                   [&](Stage s) { seen << widgets::stageName(s); });
  stepAndWait(*window_);
  EXPECT_EQ(seen, QStringList{"Detect"});
  EXPECT_FALSE(results->isStale("keypoints"));
  EXPECT_NE(results->text("keypoints"), keypointsBefore);  // a larger radius: other keypoints
  // What came after Detect is gone, plots included, until it is recomputed.
  for (const char* row : {"descriptors", "matches", "inliers", "recall", "coarse", "fine"})
    EXPECT_EQ(results->text(row), "-") << row;
  EXPECT_EQ(results->icpPointsPlotted(), 0);
  EXPECT_TRUE(std::isnan(results->recallPlot()->value(widgets::RecallPlot::Final)));
  EXPECT_FALSE(window_->results()->timingsMs().contains("Fine"));
  // Run all goes on from Describe (not from Detect again).
  seen.clear();
  runAllAndWait();
  EXPECT_EQ(seen, (QStringList{"Describe", "Match", "Coarse", "Fine"}));
  EXPECT_NE(results->text("fine"), "-");
}

TEST_F(Gui, CancelStopsEveryStageWithinHalfASecondAndShowsNothingOfIt) {
  // Detect: normals over half the bunny (tens of thousands of neighbours a point), about 0.4 s
  // since their sorted lists are bucket sorted (2026-12-24): cancelled after 150 ms.
  auto* normals = parameter<QDoubleSpinBox>(*window_, "normals.radiusM");
  const double normalRadius = normals->value();
  normals->setValue(0.08);
  const double detectMs = cancelDuring(*window_, Stage::Detect, 150);
  ASSERT_GE(detectMs, 0.0) << "Detect finished before the cancel";
  EXPECT_LT(detectMs, 500.0);
  EXPECT_EQ(window_->results()->text("keypoints"), "-");

  normals->setValue(normalRadius);
  stepAndWait(*window_);  // Detect
  // Describe: PFH (every pair of neighbours) over a third of the bunny: seconds.
  window_->methods()->setDescriptor("PFH");
  parameter<QDoubleSpinBox>(*window_, "PFH.radiusM")->setValue(0.05);
  const double describeMs = cancelDuring(*window_, Stage::Describe);
  ASSERT_GE(describeMs, 0.0) << "Describe finished before the cancel";
  EXPECT_LT(describeMs, 500.0);
  EXPECT_EQ(window_->results()->text("descriptors"), "-");

  // Match and Coarse take milliseconds here: done long before half a second.
  parameter<QDoubleSpinBox>(*window_, "PFH.radiusM")->setValue(0.01);
  QElapsedTimer t;
  t.start();
  stepAndWait(*window_, 3);  // Describe, Match, Coarse
  EXPECT_LT(window_->results()->timingsMs().value("Match"), 500.0);
  EXPECT_LT(window_->results()->timingsMs().value("Coarse"), 500.0);

  // Fine: ICP that never converges (no epsilon, 100000 iterations).
  parameter<QDoubleSpinBox>(*window_, "fine.transformEpsilon")->setValue(0.0);
  parameter<QSpinBox>(*window_, "fine.maxIterations")->setValue(100000);
  const Eigen::Isometry3d before = window_->inspection()->displayedSourcePose();
  const double fineMs = cancelDuring(*window_, Stage::Fine);
  ASSERT_GE(fineMs, 0.0) << "Fine finished before the cancel";
  EXPECT_LT(fineMs, 500.0);
  EXPECT_EQ(window_->results()->text("fine"), "-");
  EXPECT_EQ(window_->results()->icpPointsPlotted(), 0);
  // The source is back where Coarse left it, not at an interim ICP pose.
  EXPECT_TRUE(window_->inspection()->displayedSourcePose().isApprox(before, 1e-9));
  EXPECT_TRUE(window_->statusBar()->currentMessage().startsWith("Cancelled"))
      << window_->statusBar()->currentMessage().toStdString();
  std::cout << "cancel latency (ms): Detect " << detectMs << ", Describe " << describeMs << ", Fine " << fineMs
            << "; Match " << window_->results()->timingsMs().value("Match") << " and Coarse "
            << window_->results()->timingsMs().value("Coarse") << " ms in all\n";
}

TEST_F(Gui, AFailedOpenLeavesTheWindowAsItWas) {
  stepAndWait(*window_);  // Detect
  const QString keypoints = window_->results()->text("keypoints");
  const int listed = window_->loopClosures()->visibleCount();
  auto* recent = window_->findChild<QMenu*>("recentMenu");
  const int recentBefore = recent->actions().size();
  const std::string bad = tmp_.file("notes.txt");
  std::ofstream(bad) << "not a point cloud\n";
  ASSERT_TRUE(window_->openClouds({QString::fromStdString(bad)}));
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  EXPECT_TRUE(window_->lastLoadFailed());
  EXPECT_TRUE(window_->lastError().contains("notes.txt")) << window_->lastError().toStdString();
  // The dataset, its list, the loop closure and its results stay; nothing new in Open recent.
  EXPECT_EQ(window_->loopClosures()->visibleCount(), listed);
  EXPECT_EQ(window_->loopClosures()->current(), "lc1");
  EXPECT_EQ(window_->results()->text("keypoints"), keypoints);
  EXPECT_EQ(recent->actions().size(), recentBefore);
  for (auto* a : recent->actions()) EXPECT_FALSE(a->text().contains("notes.txt"));
  // And the pair on screen still runs: Describe goes on from the Detect above.
  stepAndWait(*window_);
  EXPECT_NE(window_->results()->text("descriptors"), "-");
  // A dataset that is not one: the same.
  ASSERT_TRUE(window_->openDataset(QString::fromStdString(tmp_.file("no-such-dataset"))));
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  EXPECT_TRUE(window_->lastLoadFailed());
  EXPECT_EQ(window_->loopClosures()->visibleCount(), listed);
  EXPECT_EQ(window_->loopClosures()->current(), "lc1");
}

TEST(GuiScripted, ABadFileExitsNonZeroWithTheErrorOnStderrNotADialog) {
  test::TempDir tmp;
  // A header that claims a billion vertices in a few bytes: refused before reading.
  const std::string bad = tmp.file("lies.ply");
  std::ofstream(bad) << "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n";
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.remove("LOOPSCOPE_NO_DIALOGS");  // scripted mode itself must keep dialogs away
  p.setProcessEnvironment(env);
  QElapsedTimer t;
  t.start();
  p.start(LOOPSCOPE_GUI_EXE, {QString::fromStdString(bad), "--run", "--quit"});
  ASSERT_TRUE(p.waitForFinished(20000)) << "the scripted run hung (a modal dialog?)";
  EXPECT_LT(t.elapsed(), 5000);
  EXPECT_EQ(p.exitStatus(), QProcess::NormalExit);
  EXPECT_EQ(p.exitCode(), 1);
  const QString err = QString::fromUtf8(p.readAllStandardError());
  EXPECT_TRUE(err.contains("loopscope: error:") && err.contains("lies.ply") && err.contains("1000000000"))
      << err.toStdString();
}
