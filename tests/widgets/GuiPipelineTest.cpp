// The pipeline through the GUI beyond the defaults: RANSAC + GICP, the source following ICP in
// every layout with its lines, the recall plot, and error maps at prior, coarse and fine.
#include <gtest/gtest.h>

#include <QComboBox>
#include <cmath>

#include "GuiFixture.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"
#include "loopscope/widgets/panels/ResultsPanel.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/CorrespondenceOverlay.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/views/RecallPlot.hpp"

using namespace loopscope;
using test::Gui;

namespace {
// What the worker sent, captured on the GUI thread after the window has handled it.
struct Captured {
  std::optional<core::CoarseResult> coarse;
  std::vector<Eigen::Isometry3d> icpPoses;         ///< the estimate of each ICP iteration
  std::vector<Eigen::Isometry3d> displayedSource;  ///< where the view drew the source then
  std::vector<std::vector<core::Correspondence>> matches;
  Eigen::Isometry3d coarsePose = Eigen::Isometry3d::Identity();  ///< where ICP starts (the view's pose before)
  Eigen::Isometry3d fineResult = Eigen::Isometry3d::Identity();
};
void capture(widgets::MainWindow& w, Captured& c) {
  auto* worker = w.worker();
  QObject::connect(worker, &widgets::PipelineWorker::coarseReady, &w,
                   [&c](const core::CoarseResult& r, double, const auto&, const auto&) {
                     c.coarse = r;
                     if (r.valid && !r.matchingFailed) c.coarsePose = r.T_target_source;
                   });
  QObject::connect(worker, &widgets::PipelineWorker::fineReady, &w,
                   [&c](const core::FineResult& f, const auto&, const auto&) { c.fineResult = f.T_target_source; });
  QObject::connect(worker, &widgets::PipelineWorker::matchesReady, &w,
                   [&c](const std::vector<core::Correspondence>& m, double) { c.matches.push_back(m); });
  QObject::connect(worker, &widgets::PipelineWorker::icpIteration, &w,
                   [&c, &w](int, double, int, const Eigen::Isometry3d& T) {
                     c.icpPoses.push_back(T);
                     c.displayedSource.push_back(w.inspection()->displayedSourcePose());
                   });
}
core::Cloud loaded(const test::TempDir& tmp, const char* submap) {
  return core::removeNonFinite(*core::Dataset::open(tmp.path().string())->loadSubmap(submap));
}
}  // namespace

TEST_F(Gui, RansacCoarseAndGicpFineRunThroughTheWorker) {
  window_->methods()->findChild<QComboBox*>("coarse")->setCurrentText("RANSAC");
  window_->methods()->findChild<QComboBox*>("fine")->setCurrentText("GICP");
  Captured got;
  capture(*window_, got);
  runAllAndWait();
  const core::PipelineSettings s = window_->lastRunSettings();
  ASSERT_EQ(s.coarse.method, core::CoarseMethod::Ransac);
  ASSERT_TRUE(s.runFine);
  ASSERT_EQ(s.fine.method, core::FineMethod::Gicp);
  ASSERT_TRUE(got.coarse.has_value());
  EXPECT_TRUE(got.coarse->cliqueMembers.empty());  // RANSAC builds no compatibility graph
  EXPECT_TRUE(
      window_->results()->text("inliers").startsWith(QString("%1 (clique 0").arg(got.coarse->finalInliers.size())))
      << window_->results()->text("inliers").toStdString();
  // GICP from the GUI's coarse estimate, called directly with the settings the Fine stage
  // uses (the distance capped for this 0.15 m object): the same iterations and residual.
  const core::Cloud source = loaded(tmp_, "bun045"), target = loaded(tmp_, "bun000");
  const bool coarseOk = got.coarse->valid && !got.coarse->matchingFailed;
  const Eigen::Isometry3d T0 = coarseOk ? got.coarse->T_target_source : Eigen::Isometry3d::Identity();
  const core::FineResult f = core::alignFine(source, target, T0, core::fineSettingsFor(s.fine, target));
  ASSERT_TRUE(f.valid) << f.reason;
  EXPECT_TRUE(window_->results()->text("fine").startsWith(
      QString("%1 iterations, rms %2 m").arg(f.iterations).arg(f.rmsM, 0, 'g', 4)))
      << window_->results()->text("fine").toStdString();
  // GICP reports once, at its end: one plotted point, and the view shows that pose.
  EXPECT_EQ(window_->results()->icpPointsPlotted(), 1);
  ASSERT_EQ(got.icpPoses.size(), 1u);
  EXPECT_TRUE(got.icpPoses.back().isApprox(f.T_target_source, 1e-6));
  // The bunny pair has ground truth: GICP lands on it.
  const auto e = core::poseError(f.T_target_source, test::bunnyTruth000from045());
  EXPECT_LT(e.rotationDeg, 3.0);
  EXPECT_LT(e.translationM, 0.01);
}

TEST_F(Gui, TheSourceMovesWithEveryIcpIterationInEveryLayoutAndItsLinesFollow) {
  window_->methods()->findChild<QComboBox*>("fine")->setCurrentText("ICP");
  Captured got;
  capture(*window_, got);
  runAllAndWait();
  ASSERT_FALSE(got.matches.empty());
  const auto matches = got.matches.back();
  const core::Cloud source = loaded(tmp_, "bun045"), target = loaded(tmp_, "bun000");
  auto* view = window_->inspection();
  view->setLines(widgets::InspectionView::Lines::All);
  const auto sb = core::computeBounds(source), tb = core::computeBounds(target);
  const Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();  // the bunny dataset has no navigation
  for (int layout = 0; layout < 4; ++layout) {
    SCOPED_TRACE("layout " + std::to_string(layout));
    view->setLayoutIndex(layout);
    got.icpPoses.clear();
    got.displayedSource.clear();
    window_->runStage(widgets::Stage::Fine);
    ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
    ASSERT_GE(got.icpPoses.size(), 2u);
    // Split: the source view shows the source mapped by the estimate (layout "overlaid").
    const auto l = layout == 3 ? widgets::Layout::Overlaid : static_cast<widgets::Layout>(layout);
    // The view redraws the latest iterate at most every 40 ms (a fast ICP must not queue up
    // redraws ahead of the user's Esc): each pose drawn is where Fine started or an iterate that
    // had arrived by then, never a stale or invented one.
    const auto drawnAt = [&](const Eigen::Isometry3d& T) {
      return widgets::layoutTransforms(l, sb, tb, T, prior).T_display_source;
    };
    for (std::size_t i = 0; i < got.icpPoses.size(); ++i) {
      bool known = got.displayedSource[i].isApprox(drawnAt(got.coarsePose), 1e-9);
      for (std::size_t j = 0; j <= i && !known; ++j)
        known = got.displayedSource[i].isApprox(drawnAt(got.icpPoses[j]), 1e-9);
      EXPECT_TRUE(known) << "iteration " << i;
    }
    // When Fine ends the source is drawn at its result, away from where ICP started.
    EXPECT_TRUE(view->displayedSourcePose().isApprox(drawnAt(got.fineResult), 1e-9));
    EXPECT_FALSE(view->displayedSourcePose().isApprox(drawnAt(got.coarsePose), 1e-9));
    // Every match is drawn from its source keypoint, where the source is drawn, to its target keypoint.
    ASSERT_EQ(view->drawnLines(), static_cast<int>(matches.size()));
    const Eigen::Isometry3d T = view->displayedSourcePose();
    for (int k : {0, static_cast<int>(matches.size()) - 1}) {
      const auto line = view->drawnLine(k);
      ASSERT_TRUE(line.has_value());
      const auto& m = matches[static_cast<std::size_t>(k)];
      EXPECT_LT((line->first - T * source.points[static_cast<std::size_t>(m.sourceIndex)].cast<double>()).norm(), 1e-5);
      EXPECT_LT((line->second - target.points[static_cast<std::size_t>(m.targetIndex)].cast<double>()).norm(), 1e-5);
    }
    if (layout == 3) {
      // Across the two views: each line starts in the source view and ends in the target view.
      auto* overlay = view->overlay();
      const auto line = overlay->projected(0);
      ASSERT_TRUE(line.has_value());
      const QRect targetRect(window_->view()->mapTo(overlay->parentWidget(), QPoint(0, 0)), window_->view()->size());
      const QRect sourceRect(view->sourceView()->mapTo(overlay->parentWidget(), QPoint(0, 0)),
                             view->sourceView()->size());
      EXPECT_TRUE(sourceRect.contains(line->p1().toPoint())) << line->p1().x() << "," << line->p1().y();
      EXPECT_TRUE(targetRect.contains(line->p2().toPoint())) << line->p2().x() << "," << line->p2().y();
    }
  }
}

TEST_F(Gui, RecallPlotShowsEachCoarseStageAndUpdatesWhileIcpRuns) {
  Captured got;
  capture(*window_, got);
  std::vector<double> icpRecall;  // the ICP bar as each iteration arrived
  std::vector<int> icpInliers;
  auto* plot = window_->results()->recallPlot();
  QObject::connect(window_->worker(), &widgets::PipelineWorker::icpIteration, window_.get(),
                   [&](int, double, int inliers, const Eigen::Isometry3d&) {
                     icpRecall.push_back(plot->value(widgets::RecallPlot::Icp));
                     icpInliers.push_back(inliers);
                   });
  runAllAndWait();
  ASSERT_TRUE(got.coarse && !got.matches.empty());
  const double n = static_cast<double>(got.matches.back().size());
  EXPECT_DOUBLE_EQ(plot->value(widgets::RecallPlot::Clique), got.coarse->cliqueMembers.size() / n);
  EXPECT_DOUBLE_EQ(plot->value(widgets::RecallPlot::Rotation), got.coarse->rotationInliers.size() / n);
  EXPECT_DOUBLE_EQ(plot->value(widgets::RecallPlot::Translation), got.coarse->translationInliers.size() / n);
  EXPECT_DOUBLE_EQ(plot->value(widgets::RecallPlot::Final), got.coarse->finalInliers.size() / n);
  EXPECT_EQ(window_->results()->text("recall"), QString::number(got.coarse->finalInliers.size() / n, 'f', 4));
  // Live: the ICP bar is that iteration's inliers over the source points, at every iteration.
  const double points = static_cast<double>(loaded(tmp_, "bun045").size());
  ASSERT_GE(icpRecall.size(), 2u);
  for (std::size_t i = 0; i < icpRecall.size(); ++i) EXPECT_DOUBLE_EQ(icpRecall[i], icpInliers[i] / points) << i;
  // A new run starts from an empty plot.
  window_->runAll();
  EXPECT_TRUE(std::isnan(plot->value(widgets::RecallPlot::Final)));
  EXPECT_TRUE(std::isnan(plot->value(widgets::RecallPlot::Icp)));
  window_->cancel();
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
}

TEST_F(Gui, ErrorMapsAtThePriorAfterCoarseAndAfterFineCanBePicked) {
  auto* view = window_->inspection();
  // Loading alone computes the prior's map.
  ASSERT_TRUE(view->hasConsistency(widgets::PoseKind::Initial));
  EXPECT_FALSE(view->hasConsistency(widgets::PoseKind::Coarse));
  view->setErrorMap(widgets::PoseKind::Initial);
  EXPECT_TRUE(view->showsConsistency());
  view->setErrorMap(widgets::PoseKind::Fine);
  EXPECT_FALSE(view->showsConsistency());  // not computed yet: nothing drawn
  // The same numbers as the core, for the prior (identity here) and after the run.
  const core::Cloud source = loaded(tmp_, "bun045"), target = loaded(tmp_, "bun000");
  Captured got;
  capture(*window_, got);
  runAllAndWait();
  ASSERT_TRUE(got.coarse.has_value());
  const auto s = window_->lastRunSettings();
  const auto prior = core::selfConsistencyError(target, source, Eigen::Isometry3d::Identity(), s.consistency);
  const QString row = window_->results()->text("consistency");
  EXPECT_TRUE(
      row.startsWith(QString("prior mean %1 m over %2 cells").arg(prior.meanM, 0, 'f', 4).arg(prior.cells.size())))
      << row.toStdString();
  EXPECT_TRUE(view->hasConsistency(widgets::PoseKind::Fine));
  EXPECT_TRUE(view->showsConsistency());  // the fine map, selected before, is drawn now
  if (got.coarse->valid && !got.coarse->matchingFailed) {
    const auto coarse = core::selfConsistencyError(target, source, got.coarse->T_target_source, s.consistency);
    EXPECT_TRUE(row.contains(QString("coarse mean %1 m").arg(coarse.meanM, 0, 'f', 4))) << row.toStdString();
    view->setErrorMap(widgets::PoseKind::Coarse);
    EXPECT_TRUE(view->showsConsistency());
  }
  view->setErrorMap(std::nullopt);
  EXPECT_FALSE(view->showsConsistency());
  // The prior's map outlives a new run; the others are cleared by it.
  window_->runAll();
  EXPECT_TRUE(view->hasConsistency(widgets::PoseKind::Initial));
  EXPECT_FALSE(view->hasConsistency(widgets::PoseKind::Fine));
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
}
