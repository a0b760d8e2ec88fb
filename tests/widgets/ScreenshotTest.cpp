// Screenshots of the 3D view: offscreen at a size larger than the (virtual) screen, not blank,
// with legend and scale bar, to a PNG and to the clipboard.
#include <gtest/gtest.h>

#include <QClipboard>
#include <QGuiApplication>
#include <QImage>
#include <QScreen>
#include <QSet>

#include "GuiTestApp.hpp"
#include "SmallDataset.hpp"
#include "loopscope/widgets/export/ViewExporter.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/window/MainWindow.hpp"
#include "support/KillAndDiskFull.hpp"

using namespace loopscope;

namespace {
/// Fraction of pixels that differ from the corner (background) colour.
double foregroundFraction(const QImage& img) {
  const QRgb bg = img.pixel(img.width() - 1, 0);
  std::size_t n = 0;
  for (int y = 0; y < img.height(); y += 2) {
    for (int x = 0; x < img.width(); x += 2) n += img.pixel(x, y) != bg ? 1 : 0;
  }
  return double(n) / (double(img.width() / 2) * (img.height() / 2));
}

class Screenshot : public ::testing::Test {
 protected:
  void SetUp() override {
    test::guiApp();
    test::makeSmallDataset(tmp_, 2);
    window_ = std::make_unique<widgets::MainWindow>();
    window_->resize(1000, 700);
    window_->show();
    ASSERT_TRUE(window_->openDataset(QString::fromStdString(tmp_.path().string())));
    ASSERT_TRUE(window_->selectLoopClosure("lc0"));
    ASSERT_TRUE(test::waitFor([&] { return !window_->isRunning(); }));
    ASSERT_TRUE(window_->lastError().isEmpty()) << window_->lastError().toStdString();
  }
  test::TempDir tmp_;
  std::unique_ptr<widgets::MainWindow> window_;
};
}  // namespace

TEST(ScaleBar, LengthIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(widgets::niceScaleLengthM(0.01, 100), 1.0);   // 1 m wanted
  EXPECT_DOUBLE_EQ(widgets::niceScaleLengthM(0.01, 230), 2.0);   // 2.3 m -> 2 m
  EXPECT_DOUBLE_EQ(widgets::niceScaleLengthM(0.001, 420), 0.5);  // 42 cm -> 50 cm
  EXPECT_DOUBLE_EQ(widgets::niceScaleLengthM(0.1, 800), 100.0);  // 80 m -> 100 m
  EXPECT_EQ(widgets::niceScaleLengthM(0.0, 100), 0.0);
}

TEST_F(Screenshot, PngHasTheRequestedSizeLargerThanTheScreenAndIsNotBlank) {
  const QSize screen = QGuiApplication::primaryScreen()->size();
  widgets::ScreenshotOptions o;
  o.width = screen.width() + 520;
  o.height = screen.height() + 176;
  o.legendLines = QStringList{"lc0 (Seabed)", "source and target by elevation"};
  const QString path = QString::fromStdString(tmp_.file("view.png"));
  QString error;
  ASSERT_TRUE(widgets::ViewExporter::save(window_->inspection(), path, o, &error)) << error.toStdString();
  QImage img(path);
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), o.width);
  EXPECT_EQ(img.height(), o.height);
  const double fg = foregroundFraction(img);
  EXPECT_GT(fg, 0.01) << "only " << fg << " of the pixels differ from the background";
  QSet<QRgb> colours;
  for (int y = 0; y < img.height(); y += 7) {
    for (int x = 0; x < img.width(); x += 7) colours.insert(img.pixel(x, y));
  }
  EXPECT_GT(colours.size(), 30) << "an elevation-coloured cloud has many colours";

  // Without legend and scale bar the top-left corner (legend box) is background again.
  o.legend = o.scaleBar = false;
  const QImage bare = widgets::ViewExporter::render(window_->inspection(), o);
  EXPECT_NE(img.pixel(o.height / 45 + 3, o.height / 45 + 3), bare.pixel(o.height / 45 + 3, o.height / 45 + 3));
}

TEST_F(Screenshot, AllViewsOfTheSplitLayoutAndTheClipboard) {
  window_->inspection()->setLayoutIndex(3);
  ASSERT_TRUE(window_->inspection()->isSplit());
  widgets::ScreenshotOptions o;
  o.width = 900;
  o.height = 400;
  o.allViews = true;
  o.legend = false;
  const QImage img = widgets::ViewExporter::copyToClipboard(window_->inspection(), o);
  const QImage clip = QGuiApplication::clipboard()->image();
  img.save(QString(LOOPSCOPE_TEST_OUTPUT_DIR) + "/screenshot_split.png");
  EXPECT_EQ(clip.size(), QSize(900, 400));
  EXPECT_EQ(img.size(), QSize(900, 400));
  // Both halves show a cloud.
  EXPECT_GT(foregroundFraction(img.copy(0, 0, 450, 400)), 0.005);
  EXPECT_GT(foregroundFraction(img.copy(450, 0, 450, 400)), 0.005);
}

TEST_F(Screenshot, UnwritableFolderGivesAMessageNamingTheFile) {
  widgets::ScreenshotOptions o;
  o.width = 200;
  o.height = 100;
  QString error;
  EXPECT_FALSE(widgets::ViewExporter::save(window_->inspection(), "/nonexistent-dir/x.png", o, &error));
  EXPECT_TRUE(error.contains("/nonexistent-dir/x.png")) << error.toStdString();
}

TEST_F(Screenshot, OntoAFullDiskGivesAMessageNamingTheFileAndLeavesNoPng) {
  test::SmallDisk disk(tmp_.path() / "disk", "4m");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  disk.fill();
  widgets::ScreenshotOptions o;
  o.width = 400;
  o.height = 300;
  const QString path = QString::fromStdString((disk.path() / "shot.png").string());
  QString error;
  EXPECT_FALSE(widgets::ViewExporter::save(window_->inspection(), path, o, &error));
  EXPECT_TRUE(error.contains(path)) << error.toStdString();
  EXPECT_TRUE(error.contains("No space left on device")) << error.toStdString();
  auto left = test::filesUnder(disk.path());
  left.erase(".filler");
  EXPECT_TRUE(left.empty()) << left.begin()->first;
}
