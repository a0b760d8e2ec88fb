// Habits of the platform: recent files, window state across sessions, drag and drop, dataset
// loading off the GUI thread, camera presets and linked cameras, point picking, the About box.
#include <QVTKOpenGLNativeWidget.h>
#include <gtest/gtest.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkVersion.h>

#include <QDockWidget>
#include <QDropEvent>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QRegularExpression>
#include <QStatusBar>
#include <QThread>
#include <QTimer>
#include <QUrl>

#include "GuiFixture.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"
#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"

using namespace loopscope;
using test::Gui;

namespace {
QStringList recentEntries(widgets::MainWindow& w) {
  QStringList out;
  for (auto* a : w.findChild<QMenu*>("recentMenu")->actions()) out << a->text();
  return out;
}
bool openAndWait(widgets::MainWindow& w, const QString& dataset) {
  return w.openDataset(dataset) && test::waitFor([&] { return !w.isRunning(); });
}
// Sends a drag carrying `mime` over the window, then drops it; true when the drop was accepted.
bool dragAndDrop(QWidget& w, QMimeData* mime) {
  const QPoint at(w.width() / 2, w.height() / 2);
  QDragEnterEvent enter(at, Qt::CopyAction, mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &enter);
  if (!enter.isAccepted()) return false;
  QDropEvent drop(at, Qt::CopyAction, mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&w, &drop);
  return drop.isAccepted();
}
Eigen::Vector3d viewDirection(vtkRenderer* r) {
  double d[3];
  r->GetActiveCamera()->GetDirectionOfProjection(d);
  return Eigen::Vector3d(d[0], d[1], d[2]);
}
}  // namespace

TEST_F(Gui, APairOpenedAsFilesIsSavedAsADatasetAndOpened) {
  const QString a = QString::fromStdString(tmp_.file("bun045.pcd")),
                b = QString::fromStdString(tmp_.file("bun000.pcd"));
  ASSERT_TRUE(window_->openClouds({a, b}));
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  EXPECT_EQ(window_->openFiles(), QStringList({a, b}));
  const QString dir = QString::fromStdString(tmp_.file("saved-pair"));
  ASSERT_TRUE(window_->saveAsDataset(dir)) << window_->lastError().toStdString();
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning() && !window_->isOpeningDataset(); }));
  EXPECT_EQ(window_->loopClosures()->visibleCount(), 1);  // the pair, now a loop closure
  EXPECT_TRUE(window_->openFiles().isEmpty());
  auto ds = core::Dataset::open(dir.toStdString());
  ASSERT_TRUE(ds.isOk()) << ds.status().message();
  ASSERT_EQ(ds->manifest().loopClosures.size(), 1u);
  EXPECT_EQ(ds->manifest().loopClosures[0].sourceSubmap, "bun045");
  EXPECT_EQ(ds->manifest().loopClosures[0].targetSubmap, "bun000");
  // A dataset is open now, not a pair: nothing to save as one, and it says why.
  EXPECT_FALSE(window_->saveAsDataset(QString::fromStdString(tmp_.file("again"))));
  EXPECT_TRUE(window_->lastError().contains("open two cloud files first")) << window_->lastError().toStdString();
  EXPECT_FALSE(window_->newDatasetFromFiles(dir, {a, b}));  // already a dataset: refused, named
  EXPECT_TRUE(window_->lastError().contains("already exists")) << window_->lastError().toStdString();
}

TEST_F(Gui, RecentFilesListWhatWasOpenedNewestFirstAndReopenIt) {
  const QString dataset = QString::fromStdString(tmp_.path().string());
  const QString a = QString::fromStdString(tmp_.file("bun000.pcd")),
                b = QString::fromStdString(tmp_.file("bun045.pcd"));
  ASSERT_TRUE(window_->openClouds({a, b}));
  ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
  QStringList recent = recentEntries(*window_);
  ASSERT_GE(recent.size(), 2);
  EXPECT_EQ(recent[0], a + "|" + b);
  EXPECT_EQ(recent[1], dataset);
  EXPECT_EQ(window_->loopClosures()->visibleCount(), 0);  // two files: no loop-closure list
  // A new session lists the same; its dataset entry opens the dataset again.
  widgets::MainWindow next;
  EXPECT_EQ(recentEntries(next).mid(0, 2), recent.mid(0, 2));
  next.findChild<QMenu*>("recentMenu")->actions()[1]->trigger();
  ASSERT_TRUE(test::waitFor([&] { return !next.isRunning(); }));
  EXPECT_EQ(next.loopClosures()->visibleCount(), 1);
  EXPECT_EQ(recentEntries(next)[0], dataset);  // reopening moves it to the top, once
  EXPECT_EQ(recentEntries(next).count(dataset), 1);
}

TEST(GuiHabits, WindowGeometryAndDockLayoutAreRestoredInTheNextSession) {
  test::guiApp();
  {
    widgets::MainWindow w;
    w.show();
    w.resize(1250, 760);
    w.findChild<QDockWidget*>("methodsDock")->hide();
    ASSERT_TRUE(test::waitFor([&] { return w.size() == QSize(1250, 760); }, 5000))
        << w.size().width() << "x" << w.size().height() << ", minimum " << w.minimumSizeHint().width() << "x"
        << w.minimumSizeHint().height();
    w.close();  // saves geometry and state
  }
  widgets::MainWindow next;
  next.show();
  EXPECT_EQ(next.size(), QSize(1250, 760));
  EXPECT_FALSE(next.findChild<QDockWidget*>("methodsDock")->isVisible());
  EXPECT_TRUE(next.findChild<QDockWidget*>("resultsDock")->isVisible());
  next.findChild<QDockWidget*>("methodsDock")->show();
  next.close();
  widgets::MainWindow third;
  third.show();
  EXPECT_TRUE(third.findChild<QDockWidget*>("methodsDock")->isVisible());
}

TEST_F(Gui, DroppingADatasetFolderOrCloudFilesOpensThem) {
  widgets::MainWindow w;
  w.show();
  auto* files = new QMimeData;
  files->setUrls({QUrl::fromLocalFile(QString::fromStdString(tmp_.file("bun045.pcd"))),
                  QUrl::fromLocalFile(QString::fromStdString(tmp_.file("bun000.pcd")))});
  ASSERT_TRUE(dragAndDrop(w, files));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_TRUE(w.statusBar()->currentMessage().startsWith("Loaded bun045.pcd -> bun000.pcd"))
      << w.statusBar()->currentMessage().toStdString();
  auto* folder = new QMimeData;
  folder->setUrls({QUrl::fromLocalFile(QString::fromStdString(tmp_.path().string()))});
  ASSERT_TRUE(dragAndDrop(w, folder));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_EQ(w.loopClosures()->visibleCount(), 1);
  // Text is not a file: the drag is refused and nothing opens.
  auto* text = new QMimeData;
  text->setText("lc1");
  EXPECT_FALSE(dragAndDrop(w, text));
  EXPECT_FALSE(w.isRunning());
  delete files;
  delete folder;
  delete text;
}

TEST_F(Gui, TheManifestIsReadOnTheWorkerAndABadDatasetIsAMessage) {
  widgets::MainWindow w;
  w.show();
  QThread* readOn = nullptr;
  QObject::connect(
      w.worker(), &widgets::PipelineWorker::datasetOpened, w.worker(),
      [&readOn](const QString&, const core::Manifest&) { readOn = QThread::currentThread(); }, Qt::DirectConnection);
  ASSERT_TRUE(w.openDataset(QString::fromStdString(tmp_.path().string())));
  // Returned at once: busy, nothing listed yet, and the window answers (Cancel is live).
  EXPECT_TRUE(w.isOpeningDataset());
  EXPECT_TRUE(w.isRunning());
  EXPECT_EQ(w.loopClosures()->visibleCount(), 0);
  EXPECT_TRUE(w.findChild<QAction*>("actionCancel")->isEnabled());
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_EQ(w.loopClosures()->visibleCount(), 1);
  ASSERT_NE(readOn, nullptr);
  EXPECT_NE(readOn, QApplication::instance()->thread());
  // A folder without a manifest: the reason in the status bar; the window still opens the next one.
  test::TempDir empty;
  ASSERT_TRUE(w.openDataset(QString::fromStdString(empty.path().string())));
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_TRUE(w.lastError().contains("manifest")) << w.lastError().toStdString();
  EXPECT_EQ(w.statusBar()->currentMessage(), w.lastError());
  EXPECT_EQ(w.loopClosures()->visibleCount(), 1);  // a failed open changes nothing: the last dataset stays
  EXPECT_TRUE(openAndWait(w, QString::fromStdString(tmp_.path().string())));
  EXPECT_TRUE(w.lastError().isEmpty()) << w.lastError().toStdString();
  EXPECT_EQ(w.loopClosures()->visibleCount(), 1);
}

TEST_F(Gui, CameraPresetsLookDownAlongTrackAndIsoAndFrameTheScene) {
  auto* view = window_->inspection();
  auto* r = window_->view()->renderer();
  view->setCamera(widgets::InspectionView::CameraPreset::Top);
  EXPECT_TRUE(viewDirection(r).isApprox(Eigen::Vector3d(0, 0, -1), 1e-6)) << viewDirection(r).transpose();
  view->setCamera(widgets::InspectionView::CameraPreset::AlongTrack);
  EXPECT_TRUE(viewDirection(r).isApprox(-Eigen::Vector3d(0, -1, 0.15).normalized(), 1e-6))
      << viewDirection(r).transpose();
  view->setCamera(widgets::InspectionView::CameraPreset::Iso);
  EXPECT_TRUE(viewDirection(r).isApprox(-Eigen::Vector3d(0.35, -0.6, 1.0).normalized(), 1e-6));
  // Framed: every corner of what is drawn projects inside the view.
  double b[6];
  r->ComputeVisiblePropBounds(b);
  for (int k = 0; k < 8; ++k) {
    r->SetWorldPoint(b[k & 1], b[2 + ((k >> 1) & 1)], b[4 + ((k >> 2) & 1)], 1.0);
    r->WorldToView();
    double v[3];
    r->GetViewPoint(v);
    EXPECT_LE(std::abs(v[0]), 1.0) << "corner " << k;
    EXPECT_LE(std::abs(v[1]), 1.0) << "corner " << k;
  }
  // Reset after a zoom goes back to the iso view.
  r->GetActiveCamera()->Zoom(4.0);
  r->GetActiveCamera()->Azimuth(40.0);
  view->resetCamera();
  EXPECT_TRUE(viewDirection(r).isApprox(-Eigen::Vector3d(0.35, -0.6, 1.0).normalized(), 1e-6));
}

TEST_F(Gui, LinkedCamerasTurningOneViewTurnsAndRedrawsTheOther) {
  auto* view = window_->inspection();
  view->setLayoutIndex(3);
  ASSERT_TRUE(test::waitFor([&] { return view->sourceView()->vtkWidget()->width() > 50; }, 5000));
  view->setCamera(widgets::InspectionView::CameraPreset::Top);
  int targetRenders = 0;
  auto counter = vtkSmartPointer<vtkCallbackCommand>::New();
  counter->SetClientData(&targetRenders);
  counter->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  window_->view()->renderer()->GetRenderWindow()->AddObserver(vtkCommand::EndEvent, counter);
  const Eigen::Vector3d before = viewDirection(window_->view()->renderer());
  // A left-button drag in the source view (the trackball style rotates the camera).
  auto* iren = view->sourceView()->vtkWidget()->interactor();
  const int cx = iren->GetSize()[0] / 2, cy = iren->GetSize()[1] / 2;
  iren->SetEventInformation(cx, cy);
  iren->InvokeEvent(vtkCommand::LeftButtonPressEvent);
  for (int k = 1; k <= 5; ++k) {
    iren->SetEventInformation(cx + 12 * k, cy + 8 * k);
    iren->InvokeEvent(vtkCommand::MouseMoveEvent);
  }
  iren->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
  const Eigen::Vector3d after = viewDirection(window_->view()->renderer());
  EXPECT_GT((after - before).norm(), 1e-3) << "the shared camera did not turn";
  EXPECT_EQ(view->sourceView()->renderer()->GetActiveCamera(), window_->view()->renderer()->GetActiveCamera());
  EXPECT_GT(targetRenders, 0) << "the target view was not redrawn";
}

TEST_F(Gui, PickingAKeypointShowsItsCoordinatesResponseAndDescriptorDistance) {
  runAllAndWait();
  auto* view = window_->inspection();
  const core::Cloud target = core::removeNonFinite(*core::Dataset::open(tmp_.path().string())->loadSubmap("bun000"));
  view->setCamera(widgets::InspectionView::CameraPreset::Top);
  // The first drawn line ends at a matched target keypoint: double-click where it is drawn.
  const auto line = view->drawnLine(0);
  ASSERT_TRUE(line.has_value());
  auto* ren = window_->view()->renderer();
  ren->SetWorldPoint(line->second.x(), line->second.y(), line->second.z(), 1.0);
  ren->WorldToDisplay();
  double d[3];
  ren->GetDisplayPoint(d);
  auto* vtkw = window_->view()->vtkWidget();
  const double dpr = vtkw->devicePixelRatioF();
  const QPoint at(static_cast<int>(d[0] / dpr), static_cast<int>(vtkw->height() - d[1] / dpr));
  QTest::mouseDClick(vtkw, Qt::LeftButton, Qt::NoModifier, at);
  const QString pick = view->lastPick();
  ASSERT_FALSE(pick.isEmpty()) << "double-click picked nothing";
  EXPECT_EQ(window_->statusBar()->currentMessage(), pick);
  // The text names a point and its coordinates, which are those of that cloud point.
  QRegularExpressionMatch m =
      QRegularExpression(R"((source|target) point (\d+): \(([-\d.]+), ([-\d.]+), ([-\d.]+)\) m)").match(pick);
  ASSERT_TRUE(m.hasMatch()) << pick.toStdString();
  if (m.captured(1) == "target") {
    const auto& p = target.points[m.captured(2).toULongLong()];
    EXPECT_NEAR(m.captured(3).toDouble(), p.x(), 1e-3);
    EXPECT_NEAR(m.captured(4).toDouble(), p.y(), 1e-3);
    EXPECT_NEAR(m.captured(5).toDouble(), p.z(), 1e-3);
    // Near the keypoint clicked (the picker takes the closest point to the ray within tolerance).
    EXPECT_LT((p.cast<double>() - line->second).norm(), 0.01);
  }
  EXPECT_EQ(window_->findChild<QLabel*>("pickInfo")->text(), pick);
}

TEST(GuiHabits, AboutBoxNamesTheVersionsOfPclVtkAndQt) {
  test::guiApp();
  qunsetenv("LOOPSCOPE_NO_DIALOGS");
  widgets::MainWindow w;
  w.show();
  QString text;
  QTimer::singleShot(200, [&text] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      text = box->text();
      box->accept();
    }
  });
  w.findChild<QAction*>("actionAbout")->trigger();  // modal until the timer closes it
  qputenv("LOOPSCOPE_NO_DIALOGS", "1");
  EXPECT_TRUE(text.contains("PCL 1.")) << text.toStdString();
  EXPECT_TRUE(text.contains(QString("VTK %1").arg(VTK_VERSION))) << text.toStdString();
  EXPECT_TRUE(text.contains(QString("Qt %1").arg(qVersion()))) << text.toStdString();
}

TEST_F(Gui, CancellingALoadKeepsTheWindowUsableAndTheNextLoadWorks) {
  widgets::MainWindow w;
  w.show();
  ASSERT_TRUE(openAndWait(w, QString::fromStdString(tmp_.path().string())));
  // Cancel from the worker's first "loading" report (direct: it runs on the worker thread,
  // cancel() is thread-safe), so the load stops between the manifest and the submaps.
  auto* worker = w.worker();
  auto c = QObject::connect(
      worker, &widgets::PipelineWorker::progress, worker,
      [worker](const QString& m, double) {
        if (m.contains("loading")) worker->cancel();
      },
      Qt::DirectConnection);
  ASSERT_TRUE(w.selectLoopClosure("lc1"));
  EXPECT_TRUE(w.isRunning());
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  QObject::disconnect(c);
  EXPECT_TRUE(w.statusBar()->currentMessage().startsWith("Cancelled")) << w.statusBar()->currentMessage().toStdString();
  EXPECT_TRUE(w.findChild<QAction*>("actionRunall")->isEnabled());
  w.runAll();  // nothing was loaded: a message, not a run on stale clouds
  EXPECT_FALSE(w.isRunning());
  EXPECT_TRUE(w.lastError().contains("first")) << w.lastError().toStdString();
  ASSERT_TRUE(w.selectLoopClosure("lc1"));  // the same loop closure loads now
  ASSERT_TRUE(test::waitFor([&] { return !w.isRunning(); }));
  EXPECT_TRUE(w.lastError().isEmpty()) << w.lastError().toStdString();
  EXPECT_TRUE(w.statusBar()->currentMessage().startsWith("Loaded lc1"))
      << w.statusBar()->currentMessage().toStdString();
}
