// The inspection GUI on the simulated demo survey (the fixture.demo_dataset ctest fixture):
// a structured loop closure, ISS + SHOT, every stage through the worker, and what the window
// shows compared with the core called directly.
#include <gtest/gtest.h>

#include <QProcess>
#include <QStatusBar>
#include <filesystem>

#include "GuiTestApp.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/views/RecallPlot.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"

using namespace loopscope;

TEST(GuiDemo, AStructuredDemoLoopClosureRunsEveryStageAndShowsTheCoresCounts) {
  test::guiApp();
  const std::string dir = LOOPSCOPE_DEMO_DATASET;
  ASSERT_TRUE(std::filesystem::exists(dir + "/manifest.json")) << dir << ": run the fixture.demo_dataset test first";
  auto ds = core::Dataset::open(dir);
  ASSERT_TRUE(ds.isOk()) << ds.status().message();
  // The first loop closure of the Shipwreck A section (structured in the simulator).
  const core::LoopClosure* lc = nullptr;
  for (const auto& l : ds->manifest().loopClosures) {
    if (!lc && l.section == "Shipwreck A") lc = &l;
  }
  ASSERT_NE(lc, nullptr);
  const QString id = QString::fromStdString(lc->id);

  widgets::MainWindow w;
  w.resize(1250, 800);
  w.show();
  ASSERT_TRUE(w.openDataset(QString::fromStdString(dir)));
  ASSERT_TRUE(w.selectLoopClosure(id));  // picked while the manifest is still being read
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  ASSERT_TRUE(w.lastError().isEmpty()) << w.lastError().toStdString();
  EXPECT_EQ(w.loopClosures()->visibleCount(), static_cast<int>(ds->manifest().loopClosures.size()));
  EXPECT_EQ(w.loopClosures()->current(), id);
  w.methods()->setDetector("ISS");
  w.methods()->setDescriptor("SHOT");
  w.methods()->setProfile("scaled");
  w.runAll();
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  const core::PipelineSettings s = w.lastRunSettings();

  const core::Cloud source = core::removeNonFinite(*ds->loadSubmap(lc->sourceSubmap));
  const core::Cloud target = core::removeNonFinite(*ds->loadSubmap(lc->targetSubmap));
  auto f = core::matchFeatures(source, target, s.detector, s.descriptor, s.features);
  ASSERT_TRUE(f.isOk()) << f.status().message();
  const auto coarse = core::alignCoarse(core::toPointCorrespondences(*f, source, target), s.coarse);
  auto* r = w.results();
  EXPECT_EQ(r->text("keypoints").toStdString(),
            std::to_string(f->source.keypoints.size()) + " / " + std::to_string(f->target.keypoints.size()));
  EXPECT_EQ(r->text("matches").toStdString(), std::to_string(f->correspondences.size()));
  EXPECT_TRUE(r->text("inliers").startsWith(QString("%1 (").arg(coarse.finalInliers.size())))
      << r->text("inliers").toStdString();
  EXPECT_DOUBLE_EQ(r->recallPlot()->value(widgets::RecallPlot::Final),
                   core::modifiedRecall(coarse.finalInliers.size(), f->correspondences.size()));
  w.inspection()->setLines(widgets::InspectionView::Lines::All);
  EXPECT_EQ(w.inspection()->drawnLines(), static_cast<int>(f->correspondences.size()));
  w.inspection()->setLines(widgets::InspectionView::Lines::Inliers);
  EXPECT_EQ(w.inspection()->drawnLines(), static_cast<int>(coarse.finalInliers.size()));
  // Fine ran (from the coarse estimate or, when matching failed, from the prior) with the truth known.
  EXPECT_GT(r->icpPointsPlotted(), 0);
  EXPECT_TRUE(r->text("fine").contains("vs truth")) << r->text("fine").toStdString();
  EXPECT_EQ(r->timingsMs().size(), 5);
  EXPECT_TRUE(w.inspection()->hasConsistency(widgets::PoseKind::Initial));
  EXPECT_TRUE(w.inspection()->hasConsistency(widgets::PoseKind::Fine));
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("next stage: Done"))
      << w.statusBar()->currentMessage().toStdString();
}

// A new user's first scripted run: the demo dataset with --run but no --lc. There is no pair to
// run, so it ends with 1 and says what to add (it used to wait forever for a run that never
// started).
TEST(GuiDemo, AScriptedRunOnADatasetWithoutLcExitsWithAHint) {
  const std::string dir = LOOPSCOPE_DEMO_DATASET;
  ASSERT_TRUE(std::filesystem::exists(dir + "/manifest.json")) << dir << ": run the fixture.demo_dataset test first";
  QProcess p;
  p.start(LOOPSCOPE_GUI_EXE, {QString::fromStdString(dir), "--run", "--quit"});
  ASSERT_TRUE(p.waitForFinished(60000)) << "the scripted run without --lc hung";
  EXPECT_EQ(p.exitStatus(), QProcess::NormalExit);
  EXPECT_EQ(p.exitCode(), 1);
  const QString err = QString::fromUtf8(p.readAllStandardError());
  EXPECT_TRUE(err.contains("needs --lc ID (one of the ")) << err.toStdString();
}
