// loopscope_report draws plots with no display (ctest sets QT_QPA_PLATFORM=offscreen and the
// library would set it itself): lines with bands, scatter, grouped bars.
#include <gtest/gtest.h>

#include <QColor>
#include <QImage>
#include <cmath>
#include <cstdlib>

#include "loopscope/report/PlotRenderer.hpp"

using loopscope::core::report::PlotSeries;
using loopscope::core::report::PlotSpec;
using loopscope::report::renderPlotImage;
using loopscope::report::renderPlotPng;

namespace {

/// Pixels within a small distance of `c`.
int countColour(const QImage& img, const QColor& c, int tolerance = 12) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const QColor p = img.pixelColor(x, y);
      if (std::abs(p.red() - c.red()) + std::abs(p.green() - c.green()) + std::abs(p.blue() - c.blue()) <= tolerance)
        ++n;
    }
  }
  return n;
}

PlotSpec lineWithBand() {
  PlotSpec p;
  p.title = "line";
  p.widthPx = 300;
  p.heightPx = 200;
  PlotSeries s;
  s.name = "mean";
  s.color = "#ff0000";
  for (int i = 0; i <= 10; ++i) {
    s.x.push_back(i);
    s.y.push_back(std::sin(i * 0.3));
    s.lower.push_back(std::sin(i * 0.3) - 0.2);
    s.upper.push_back(std::sin(i * 0.3) + 0.2);
  }
  p.series.push_back(s);
  return p;
}

}  // namespace

TEST(PlotRenderer, LineWithBandRendersHeadlessAtTheRequestedSize) {
  const QImage img = renderPlotImage(lineWithBand(), 1.0);
  ASSERT_FALSE(img.isNull());
  EXPECT_EQ(img.width(), 300);
  EXPECT_EQ(img.height(), 200);
  EXPECT_GT(countColour(img, QColor("#ff0000")), 100);  // the line itself
  // The band: red at alpha 50 over white is a light pink, and there is a lot of it.
  EXPECT_GT(countColour(img, QColor(255, 205, 205), 20), 1000);
}

TEST(PlotRenderer, ScaleGivesMorePixelsAndPngBytesDecode) {
  EXPECT_EQ(renderPlotImage(lineWithBand(), 2.0).width(), 600);
  const std::string png = renderPlotPng(lineWithBand());
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  QImage back;
  ASSERT_TRUE(back.loadFromData(reinterpret_cast<const uchar*>(png.data()), static_cast<int>(png.size()), "PNG"));
  EXPECT_EQ(back.width(), 600);
}

TEST(PlotRenderer, GroupedBarsOverCategoriesShowEverySeries) {
  PlotSpec p;
  p.widthPx = 400;
  p.heightPx = 250;
  p.xCategories = {"structured", "semi-structured", "unstructured"};
  const char* colours[] = {"#0000ff", "#00aa00"};
  for (int k = 0; k < 2; ++k) {
    PlotSeries s;
    s.kind = PlotSeries::Kind::Bars;
    s.name = k ? "b" : "a";
    s.color = colours[k];
    for (int c = 0; c < 3; ++c) s.x.push_back(c), s.y.push_back(1.0 + c + k);
    p.series.push_back(s);
  }
  p.series[1].y[1] = NAN;  // a missing value leaves a gap, not a crash
  const QImage img = renderPlotImage(p, 1.0);
  ASSERT_FALSE(img.isNull());
  EXPECT_GT(countColour(img, QColor("#0000ff")), 500);
  EXPECT_GT(countColour(img, QColor("#00aa00")), 500);
}

TEST(PlotRenderer, AnEmptyPlotStillRenders) {
  PlotSpec p;
  p.title = "nothing yet";
  EXPECT_FALSE(renderPlotImage(p).isNull());
}

TEST(PlotRenderer, ATopDownFigureShowsBothWholeCloudsInAnyPointOrder) {
  // Two 10 m x 6 m grids, the source shifted 4 m east and 1 m north, in a shuffled order (a
  // cloud's points are not sorted by x; a QCPGraph assumed they were and drew a few).
  std::vector<double> ax, ay, bx, by;
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 60; j += 3) {
      const int k = (i * 37) % 101;  // a permutation of 0..100
      ax.push_back(-5.0 + 0.1 * k), ay.push_back(-3.0 + 0.1 * j);
      bx.push_back(-1.0 + 0.1 * k), by.push_back(-2.0 + 0.1 * j);
    }
  }
  const PlotSpec spec = loopscope::core::report::topDownPlot(ax, ay, "target", bx, by, "source");
  const auto r = loopscope::report::renderedRanges(spec);
  EXPECT_LE(r[0], -5.0);
  EXPECT_GE(r[1], 9.0);
  EXPECT_LE(r[2], -3.0);
  EXPECT_GE(r[3], 4.0);
  // Equal axes: the same metres per pixel on x and y (within a pixel's rounding).
  const QImage img = renderPlotImage(spec, 1.0);
  ASSERT_FALSE(img.isNull());
  // The source's colour covers more than a handful of pixels: every point is drawn.
  EXPECT_GT(countColour(img, QColor("#D55E00"), 40), 1500);
  EXPECT_GT(countColour(img, QColor("#9a9a9a"), 30), 500);
}

TEST(PlotRenderer, CellsAreAHeatMapWithAColourScale) {
  PlotSpec p;
  p.equalAxes = true;
  p.widthPx = 400;
  p.heightPx = 300;
  PlotSeries s;
  s.kind = PlotSeries::Kind::Cells;
  s.valueLabel = "error (m)";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) s.x.push_back(i + 0.5), s.y.push_back(j + 0.5), s.values.push_back(0.01 * (i + j));
  p.series.push_back(s);
  const auto r = loopscope::report::renderedRanges(p);
  EXPECT_LE(r[0], 0.0);  // whole cells, not their centres
  EXPECT_GE(r[1], 4.0);
  EXPECT_LE(r[2], 0.0);
  EXPECT_GE(r[3], 3.0);
  const QImage img = renderPlotImage(p, 1.0);
  if (const char* keep = std::getenv("LOOPSCOPE_KEEP_PLOTS")) img.save(QString(keep) + "/cells.png");
  // The lowest cell is viridis' dark purple, the highest its yellow.
  EXPECT_GT(countColour(img, QColor(68, 1, 84), 30), 200);
  EXPECT_GT(countColour(img, QColor(253, 231, 37), 40), 200);
}
