// The inspection GUI end to end: dataset -> loop closure -> ISS + SHOT -> Run all on the
// worker thread, compared with the core called directly; cancel; bad files.
#include <QVTKOpenGLNativeWidget.h>
#include <gtest/gtest.h>
#include <vtkPropCollection.h>
#include <vtkRenderer.h>

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QStatusBar>

#include "GuiFixture.hpp"
#include "GuiTestApp.hpp"
#include "loopscope/core/base/FileLock.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/panels/MethodPanel.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/CorrespondenceOverlay.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/views/PointInfo.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"
#include "support/BatchRunner.hpp"

using namespace loopscope;

using test::Gui;

TEST_F(Gui, RunAllShowsTheCoresKeypointCorrespondenceAndInlierCounts) {
  runAllAndWait();
  const core::PipelineSettings s = window_->lastRunSettings();
  EXPECT_EQ(s.detector, "ISS");
  EXPECT_EQ(s.descriptor, "SHOT");
  EXPECT_EQ(s.features.profile, core::FeatureProfile::Scaled);

  // The same call through the core, on the clouds as the GUI loaded them.
  auto ds = core::Dataset::open(tmp_.path().string());
  ASSERT_TRUE(ds.isOk());
  const core::Cloud source = core::removeNonFinite(*ds->loadSubmap("bun045"));
  const core::Cloud target = core::removeNonFinite(*ds->loadSubmap("bun000"));
  auto f = core::matchFeatures(source, target, s.detector, s.descriptor, s.features);
  ASSERT_TRUE(f.isOk()) << f.status().message();
  ASSERT_GT(f->source.keypoints.size(), 0u);
  ASSERT_GT(f->correspondences.size(), 0u);
  const auto coarse = core::alignCoarse(core::toPointCorrespondences(*f, source, target), s.coarse);

  auto* results = window_->results();
  EXPECT_EQ(results->text("keypoints").toStdString(),
            std::to_string(f->source.keypoints.size()) + " / " + std::to_string(f->target.keypoints.size()));
  EXPECT_EQ(results->text("matches").toStdString(), std::to_string(f->correspondences.size()));
  EXPECT_TRUE(results->text("inliers").startsWith(QString("%1 (").arg(coarse.finalInliers.size())))
      << results->text("inliers").toStdString() << " vs core " << coarse.finalInliers.size();
  EXPECT_EQ(window_->loopClosures()->status("lc1"), coarse.matchingFailed ? widgets::LoopClosurePanel::Status::Failure
                                                                          : widgets::LoopClosurePanel::Status::Success);
  {  // The last result is remembered for the next session.
    widgets::MainWindow next;
    ASSERT_TRUE(next.openDataset(QString::fromStdString(tmp_.path().string())));
    ASSERT_TRUE(test::waitFor([&] { return !next.isRunning(); }));
    EXPECT_EQ(next.loopClosures()->status("lc1"), window_->loopClosures()->status("lc1"));
  }
  // ICP ran: one plotted point per iteration; the lines drawn are the correspondences.
  EXPECT_GT(results->icpPointsPlotted(), 0);
  EXPECT_NE(results->text("fine"), "-");
  EXPECT_EQ(window_->inspection()->drawnLines(), static_cast<int>(f->correspondences.size()));
  EXPECT_EQ(results->timingsMs().size(), 5);
  EXPECT_TRUE(results->text("consistency").contains("final mean")) << results->text("consistency").toStdString();
  EXPECT_TRUE(results->text("consistency").startsWith("prior mean")) << results->text("consistency").toStdString();
  // Point inspection: a matched source keypoint shows its response and descriptor distance.
  const auto& m0 = f->correspondences.front();
  const QString info = window_->inspection()->describePoint(true, m0.sourceIndex);
  EXPECT_TRUE(info.contains("keypoint, response")) << info.toStdString();
  EXPECT_TRUE(info.contains(QString("descriptor distance %1").arg(m0.distance, 0, 'g', 4))) << info.toStdString();
  // Picking on screen: the pixel where a target keypoint is drawn picks a cloud point.
  {
    auto* ren = window_->view()->renderer();
    const auto& p = target.points[static_cast<std::size_t>(m0.targetIndex)];
    ren->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
    ren->WorldToDisplay();
    double d[3];
    ren->GetDisplayPoint(d);
    auto* vtkw = window_->view()->vtkWidget();
    const double dpr = vtkw->devicePixelRatioF();
    EXPECT_TRUE(window_->inspection()->pickAt(static_cast<int>(d[0] / dpr),
                                              static_cast<int>((vtkw->height() * dpr - d[1] - 1) / dpr)));
    EXPECT_TRUE(window_->inspection()->lastPick().contains("point "))
        << window_->inspection()->lastPick().toStdString();
  }
  // Line filters by coarse stage draw exactly that stage's correspondences.
  window_->inspection()->setLines(widgets::InspectionView::Lines::Inliers);
  EXPECT_EQ(window_->inspection()->drawnLines(), static_cast<int>(coarse.finalInliers.size()));
  window_->inspection()->setLines(widgets::InspectionView::Lines::Clique);
  EXPECT_EQ(window_->inspection()->drawnLines(), static_cast<int>(coarse.cliqueMembers.size()));
  window_->inspection()->setLines(widgets::InspectionView::Lines::Outliers);
  EXPECT_EQ(window_->inspection()->drawnLines(),
            static_cast<int>(f->correspondences.size() - coarse.finalInliers.size()));
  window_->inspection()->setShowConsistency(true);
  EXPECT_TRUE(window_->inspection()->showsConsistency());
  // Split layout: target and source in two views with one shared (linked) camera.
  window_->inspection()->setLayoutIndex(3);
  EXPECT_TRUE(window_->inspection()->isSplit());
  EXPECT_TRUE(window_->inspection()->sourceView()->isVisible());
  EXPECT_EQ(window_->inspection()->sourceView()->renderer()->GetActiveCamera(),
            window_->view()->renderer()->GetActiveCamera());
  EXPECT_GT(window_->inspection()->sourceView()->renderer()->GetViewProps()->GetNumberOfItems(), 0);
  // The lines (still the outliers) now cross from the source view to the target view.
  EXPECT_EQ(window_->inspection()->drawnLines(),
            static_cast<int>(f->correspondences.size() - coarse.finalInliers.size()));
  EXPECT_EQ(window_->inspection()->overlay()->segmentCount(), window_->inspection()->drawnLines());
  window_->inspection()->setLayoutIndex(2);
  EXPECT_FALSE(window_->inspection()->sourceView()->isVisible());
  EXPECT_TRUE(actionEnabled("actionRunall"));
  EXPECT_FALSE(actionEnabled("actionCancel"));
}

TEST_F(Gui, AnOpenDatasetCannotBeReplacedByABuildForce) {
  // The window holds the dataset's lock shared; `build --force` needs it exclusively.
  const std::string lock = core::datasetLockPath(tmp_.path().string());
  EXPECT_FALSE(core::FileLock::acquire(lock, "dataset").isOk()) << "the open window holds no lock";
  EXPECT_TRUE(core::FileLock::acquire(lock, "dataset", core::FileLock::Mode::Shared).isOk()) << "a second window";
  window_.reset();
  EXPECT_TRUE(core::FileLock::acquire(lock, "dataset").isOk()) << "the closed window still holds the lock";
}

TEST_F(Gui, StagesRunOneAtATimeWithStep) {
  window_->step();  // Detect
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  EXPECT_NE(window_->results()->text("keypoints"), "-");
  EXPECT_EQ(window_->results()->text("matches"), "-");
  window_->runStage(widgets::Stage::Coarse);  // needs Describe and Match first: a message, not a crash
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  EXPECT_TRUE(window_->lastError().contains("run Describe first")) << window_->lastError().toStdString();
  window_->step();  // Describe
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  window_->step();  // Match
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  EXPECT_NE(window_->results()->text("matches"), "-");
  EXPECT_EQ(window_->results()->text("inliers"), "-");
}

TEST_F(Gui, CancelMidRunLeavesTheWindowUsable) {
  // Cancel from inside ICP's first iteration (a direct connection runs on the worker thread,
  // cancel() is thread-safe), so the run is cancelled mid-stage, every time.
  auto* worker = window_->worker();
  auto c = QObject::connect(
      worker, &widgets::PipelineWorker::icpIteration, worker,
      [worker](int, double, int, const Eigen::Isometry3d&) { worker->cancel(); }, Qt::DirectConnection);
  runAllAndWait();
  QObject::disconnect(c);
  EXPECT_TRUE(window_->statusBar()->currentMessage().startsWith("Cancelled"))
      << window_->statusBar()->currentMessage().toStdString();
  EXPECT_TRUE(window_->lastError().contains("cancelled")) << window_->lastError().toStdString();
  EXPECT_NE(window_->results()->text("matches"), "-");  // the stages before ICP finished
  EXPECT_EQ(window_->results()->text("fine"), "-");     // ICP did not
  EXPECT_TRUE(actionEnabled("actionRunall"));
  EXPECT_TRUE(actionEnabled("actionDetect"));
  EXPECT_FALSE(actionEnabled("actionCancel"));
  EXPECT_TRUE(window_->methods()->isEnabled());

  runAllAndWait();  // another run works
  EXPECT_TRUE(window_->lastError().isEmpty() || !window_->lastError().contains("cancelled"))
      << window_->lastError().toStdString();
  EXPECT_NE(window_->results()->text("fine"), "-");
  EXPECT_GT(window_->results()->icpPointsPlotted(), 1);
}

TEST_F(Gui, PauseStopsAfterTheCurrentStageAndResumeFinishesTheRun) {
  auto* worker = window_->worker();
  auto c = QObject::connect(
      worker, &widgets::PipelineWorker::keypointsReady, worker,
      [worker](const widgets::KeypointPair&) { worker->pause(); }, Qt::DirectConnection);
  runAllAndWait();
  QObject::disconnect(c);
  EXPECT_NE(window_->results()->text("keypoints"), "-");
  EXPECT_EQ(window_->results()->text("descriptors"), "-");  // paused after Detect
  EXPECT_TRUE(window_->statusBar()->currentMessage().contains("next stage: Describe"))
      << window_->statusBar()->currentMessage().toStdString();
  window_->resume();
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  EXPECT_NE(window_->results()->text("matches"), "-");
  EXPECT_NE(window_->results()->text("fine"), "-");
}

TEST_F(Gui, ZeroKeypointsIsAMessageNotACrash) {
  window_->methods()->setProfile("pcl-defaults");  // ISS's 0.1 mm radii find nothing on a 3 mm bunny
  runAllAndWait();
  EXPECT_TRUE(window_->lastError().contains("0 keypoints")) << window_->lastError().toStdString();
  EXPECT_TRUE(window_->statusBar()->currentMessage().contains("0 keypoints"));
  EXPECT_EQ(window_->results()->text("descriptors"), "-");
  EXPECT_TRUE(actionEnabled("actionRunall"));
  window_->methods()->setProfile("scaled");
  runAllAndWait();
  EXPECT_NE(window_->results()->text("fine"), "-");
}

TEST_F(Gui, PickingMethodsChangesTheRunSettingsAndResetRestoresDefaults) {
  auto* spin = window_->methods()->findChild<QDoubleSpinBox*>("ISS.salientRadiusM");
  ASSERT_NE(spin, nullptr) << "no editor for ISS.salientRadiusM";
  const double def = spin->value();
  spin->setValue(def * 2);
  EXPECT_DOUBLE_EQ(window_->methods()->settings().features.iss.salientRadiusM, spin->value());
  window_->methods()->resetToDefaults();
  spin = window_->methods()->findChild<QDoubleSpinBox*>("ISS.salientRadiusM");
  ASSERT_NE(spin, nullptr);
  EXPECT_NEAR(window_->methods()->settings().features.iss.salientRadiusM, def, 1e-6);  // shown with 6 decimals
  window_->methods()->findChild<QComboBox*>("coarse")->setCurrentText("RANSAC");
  window_->methods()->findChild<QComboBox*>("fine")->setCurrentText("none");
  const auto s = window_->methods()->settings();
  EXPECT_EQ(s.coarse.method, core::CoarseMethod::Ransac);
  EXPECT_FALSE(s.runFine);
  // Remembered for this dataset: a new window restores it.
  widgets::MainWindow other;
  ASSERT_TRUE(other.openDataset(QString::fromStdString(tmp_.path().string())));
  ASSERT_TRUE(test::waitFor([&] { return !other.isRunning(); }));
  EXPECT_EQ(other.methods()->settings().coarse.method, core::CoarseMethod::Ransac);
  EXPECT_EQ(other.methods()->settings().detector, "ISS");
}

TEST(GuiErrors, ABadFileShowsItsErrorAndTheWindowStaysUsable) {
  test::guiApp();
  widgets::MainWindow w;
  w.show();
  const QString corrupt = QString::fromStdString(test::sourceDir() + "/tests/data/corrupt.pcd");
  ASSERT_TRUE(w.openClouds({corrupt, corrupt}));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_TRUE(w.lastError().contains("corrupt.pcd")) << w.lastError().toStdString();
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("corrupt.pcd"));
  w.runAll();  // nothing loaded: a message, no run
  EXPECT_FALSE(w.isRunning());
  EXPECT_TRUE(w.lastError().contains("first"));
  LOOPSCOPE_REQUIRE_REAL_DATA();
  const QString a = QString::fromStdString(test::realData("stanford_bunny_raw/bun000.ply"));
  ASSERT_TRUE(w.openClouds({a, a}));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_TRUE(w.lastError().isEmpty()) << w.lastError().toStdString();
  EXPECT_TRUE(w.statusBar()->currentMessage().startsWith("Loaded"));
}

TEST(GuiPanels, LoopClosureFiltersBySectionCategoryAndStatus) {
  test::guiApp();
  core::Manifest m;
  for (int i = 0; i < 4; ++i) {
    core::LoopClosure lc;
    lc.id = "lc" + std::to_string(i);
    lc.section = i < 2 ? "Wreck" : "Pipeline";
    lc.category = i % 2 ? core::SceneCategory::Structured : core::SceneCategory::Unstructured;
    m.loopClosures.push_back(lc);
  }
  widgets::LoopClosurePanel panel;
  panel.setManifest(m);
  EXPECT_EQ(panel.visibleCount(), 4);
  panel.setFilters("Wreck", "", "");
  EXPECT_EQ(panel.visibleCount(), 2);
  panel.setFilters("Wreck", QString::fromStdString(toString(core::SceneCategory::Structured)), "");
  EXPECT_EQ(panel.visibleCount(), 1);
  panel.setStatus("lc2", widgets::LoopClosurePanel::Status::Failure);
  panel.setFilters("", "", "failure");
  EXPECT_EQ(panel.visibleCount(), 1);
  panel.setFilters("", "", "not run");
  EXPECT_EQ(panel.visibleCount(), 3);
  EXPECT_TRUE(panel.select("lc1"));
  EXPECT_EQ(panel.current(), "lc1");
  EXPECT_FALSE(panel.select("nope"));
}

namespace loopscope::widgets {
namespace {
TEST(PointInfo, ShowsTheOriginalFrameOfAShiftedDataset) {
  PipelineInputs in;
  in.source.points = {Eigen::Vector3f(1.5f, 2.25f, -0.5f)};
  in.target.points = in.source.points;
  EXPECT_FALSE(describePoint(in, std::nullopt, {}, std::nullopt, true, 0).contains("original frame"));
  in.sourceOffset = Eigen::Vector3d(512345.0, 6012345.0, -30.0);
  const QString text = describePoint(in, std::nullopt, {}, std::nullopt, true, 0);
  EXPECT_TRUE(text.contains("in the original frame (512346.500, 6012347.250, -30.500) m")) << text.toStdString();
}
}  // namespace
}  // namespace loopscope::widgets
