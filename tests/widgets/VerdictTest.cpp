// Verdicts in the main window: A / X on the alignment on screen, a rule's proposal confirmed,
// undo, and the trajectory view re-optimising with the accepted closures.
#include <gtest/gtest.h>

#include <QUndoStack>

#include "GuiTestApp.hpp"
#include "SmallDataset.hpp"
#include "loopscope/widgets/categorise/CategorisationController.hpp"
#include "loopscope/widgets/categorise/CategoryPanel.hpp"
#include "loopscope/widgets/views/TrajectoryView.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"

using namespace loopscope;

namespace {

std::optional<core::LoopVerdict> verdictOnDisk(const test::TempDir& tmp, const char* id) {
  auto ds = core::Dataset::open(tmp.path().string());
  if (!ds) return std::nullopt;
  const auto* lc = ds->manifest().findLoopClosure(id);
  return lc ? lc->verdict : std::nullopt;
}

}  // namespace

TEST(GuiVerdict, KeysAcceptTheAlignmentOnScreenAndUndoRestores) {
  test::guiApp();
  test::TempDir tmp;
  test::makeSmallDataset(tmp, 3);
  widgets::MainWindow w;
  w.resize(1100, 750);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QApplication::setActiveWindow(&w);
  ASSERT_TRUE(w.openDataset(QString::fromStdString(tmp.path().string())));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  ASSERT_TRUE(w.selectLoopClosure("lc0"));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  // Nothing aligned yet: A refuses and says what to do.
  EXPECT_FALSE(w.categories()->decideCurrent(core::VerdictDecision::Accepted));
  EXPECT_FALSE(verdictOnDisk(tmp, "lc0").has_value());
  w.runAll();
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }, 120000));
  QTest::keyClick(&w, Qt::Key_A);
  auto v = verdictOnDisk(tmp, "lc0");
  ASSERT_TRUE(v.has_value()) << "A did not store a verdict";
  EXPECT_EQ(v->decision, core::VerdictDecision::Accepted);
  EXPECT_TRUE(v->reviewed);
  EXPECT_EQ(v->decidedBy, "engineer");
  EXPECT_FALSE(v->alignment.detector.empty());
  EXPECT_TRUE(v->alignment.fineValid);
  EXPECT_TRUE(v->alignment.covariance.has_value());
  EXPECT_TRUE(v->alignment.T_target_source.matrix().allFinite());
  QTest::keyClick(&w, Qt::Key_X);
  EXPECT_EQ(verdictOnDisk(tmp, "lc0")->decision, core::VerdictDecision::Rejected);
  w.categories()->controller()->undoStack()->undo();
  EXPECT_EQ(verdictOnDisk(tmp, "lc0")->decision, core::VerdictDecision::Accepted);
  w.categories()->controller()->undoStack()->undo();
  EXPECT_FALSE(verdictOnDisk(tmp, "lc0").has_value());
}

TEST(GuiVerdict, ARuleProposalIsConfirmedAndTheTrajectoryFollows) {
  test::guiApp();
  test::TempDir tmp;
  test::makeSmallDataset(tmp, 3);
  {
    auto ds = core::Dataset::open(tmp.path().string());
    ASSERT_TRUE(ds);
    core::LoopVerdict rule;
    rule.decision = core::VerdictDecision::Accepted;
    rule.decidedBy = "rule: inliers >= 10";
    rule.reviewed = false;
    const auto& lc = ds->manifest().loopClosures[1];
    rule.alignment.T_target_source = lc.T_target_source_true.value_or(lc.T_target_source_prior);
    ASSERT_TRUE(core::applyVerdict(ds->manifest(), lc.id, rule));
    ASSERT_TRUE(ds->save());
  }
  widgets::MainWindow w;
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QApplication::setActiveWindow(&w);
  ASSERT_TRUE(w.openDataset(QString::fromStdString(tmp.path().string())));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  ASSERT_TRUE(w.trajectory()->correction().has_value());
  EXPECT_EQ(w.trajectory()->correction()->loopEdges(), 1u);
  ASSERT_TRUE(w.selectLoopClosure("lc1"));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_TRUE(w.categories()->verdictText("lc1").contains("proposed by rule"));
  EXPECT_EQ(w.trajectory()->focused(), "lc1") << "the trajectory view follows the selection";
  // X overturns the proposal: the engineer's verdict, on the rule's alignment; the edge leaves the graph.
  QTest::keyClick(&w, Qt::Key_X);
  auto v = verdictOnDisk(tmp, "lc1");
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->decision, core::VerdictDecision::Rejected);
  EXPECT_TRUE(v->reviewed);
  EXPECT_EQ(w.trajectory()->correction()->loopEdges(), 0u);
  const QImage img = w.trajectory()->render(QSize(400, 300));
  EXPECT_EQ(img.size(), QSize(400, 300));
}
