// Issue 16's walk-through on the demo survey, as a user does it: open the dataset, ISS + USC
// step by step, change the profile (the stages go stale), step (Detect again), cancel during
// ICP, open a bad file. With LOOPSCOPE_WALKTHROUGH_DIR set, the window is saved there at each
// step (walk-1-stepped.png .. walk-5-bad-open.png) for a person to look at.
#include <gtest/gtest.h>

#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QSpinBox>
#include <QStatusBar>
#include <filesystem>
#include <fstream>

#include "GuiTestApp.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"
#include "support/TempDir.hpp"

using namespace loopscope;
using widgets::Stage;

namespace {
void shot(widgets::MainWindow& w, const char* name) {
  const char* dir = std::getenv("LOOPSCOPE_WALKTHROUGH_DIR");
  if (!dir) return;
  QTest::qWait(300);  // queued replots land
  w.view()->render();
  w.grab().save(QString(dir) + "/" + name, "PNG");
}
void stepAndWait(widgets::MainWindow& w) {
  w.step();
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
}
}  // namespace

TEST(GuiDemo, WalkThroughStepChangeProfileStepCancelBadFile) {
  test::guiApp();
  const std::string dir = LOOPSCOPE_DEMO_DATASET;
  ASSERT_TRUE(std::filesystem::exists(dir + "/manifest.json")) << dir << ": run the fixture.demo_dataset test first";
  widgets::MainWindow w;
  w.resize(1500, 950);
  w.show();
  ASSERT_TRUE(w.openDataset(QString::fromStdString(dir)));
  ASSERT_TRUE(w.selectLoopClosure("lc005"));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  w.methods()->setDetector("ISS");
  w.methods()->setDescriptor("USC");
  w.methods()->setProfile("scaled");
  auto* results = w.results();
  for (int i = 0; i < 3; ++i) stepAndWait(w);  // Detect, Describe, Match
  ASSERT_NE(results->text("matches"), "-");
  EXPECT_EQ(results->text("inliers"), "-");
  shot(w, "walk-1-stepped.png");

  // The profile changes: every result is stale (greyed), Detect is next.
  w.methods()->setProfile("pcl-defaults");
  ASSERT_TRUE(test::waitFor([&] { return results->isStale("keypoints"); }, 10000));
  EXPECT_TRUE(results->isStale("matches"));
  shot(w, "walk-2-stale.png");
  // Step runs Detect again, with PCL's own radii: 0 keypoints, said as such, nothing stale left.
  stepAndWait(w);
  EXPECT_FALSE(results->isStale("keypoints"));
  EXPECT_EQ(results->text("keypoints"), "0 / 0");
  EXPECT_EQ(results->text("matches"), "-");
  EXPECT_TRUE(w.lastError().contains("found 0 keypoints")) << w.lastError().toStdString();
  shot(w, "walk-3-pcl-defaults.png");

  // Back to scaled, every stage, then ICP that would run for minutes: Esc stops it at once.
  w.methods()->setProfile("scaled");
  w.methods()->findChild<QDoubleSpinBox*>("fine.transformEpsilon")->setValue(0.0);
  w.methods()->findChild<QSpinBox*>("fine.maxIterations")->setValue(100000);
  for (int i = 0; i < 4; ++i) stepAndWait(w);  // Detect .. Coarse
  w.runStage(Stage::Fine);
  QTest::qWait(700);
  ASSERT_TRUE(w.isRunning()) << results->text("fine").toStdString() << " | " << w.lastError().toStdString() << " | "
                             << w.lastRunSettings().fine.maxIterations;
  EXPECT_GT(results->icpPointsPlotted(), 0);
  QElapsedTimer t;
  t.start();
  w.cancel();
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }, 10000));
  // Gui.CancelStopsEveryStage... holds each stage to 0.5 s; here, beside other tests, a margin.
  EXPECT_LT(t.elapsed(), 1000);
  EXPECT_EQ(results->text("fine"), "-");
  EXPECT_TRUE(w.statusBar()->currentMessage().startsWith("Cancelled"));
  shot(w, "walk-4-cancelled-icp.png");

  // A file that is not a cloud: the window stays as it was.
  test::TempDir tmp;
  const std::string bad = tmp.file("survey-notes.txt");
  std::ofstream(bad) << "dive 12, camera off at 14:02\n";
  const QString coarseBefore = results->text("coarse");
  ASSERT_TRUE(w.openClouds({QString::fromStdString(bad)}));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_TRUE(w.lastLoadFailed());
  EXPECT_EQ(w.loopClosures()->current(), "lc005");
  EXPECT_EQ(results->text("coarse"), coarseBefore);
  shot(w, "walk-5-bad-open.png");
}
