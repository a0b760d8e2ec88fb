// core::report::PlotSpec -> QCustomPlot, drawn into an image without ever showing a window.
#include "loopscope/report/PlotRenderer.hpp"

#include <qcustomplot.h>

#include <QBuffer>
#include <algorithm>
#include <cmath>
#include <limits>

#include "loopscope/report/HeadlessGui.hpp"

namespace loopscope::report {
namespace {

// Colour-blind-friendly palette (Okabe & Ito 2008), in series order.
const char* const kPalette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"};

QColor colourOf(const core::report::PlotSeries& s, std::size_t index) {
  return QColor(QString::fromStdString(s.color.empty() ? kPalette[index % 8] : s.color));
}

QVector<double> toVector(const std::vector<double>& v) {
  return QVector<double>(v.begin(), v.end());
}

void addLine(QCustomPlot& plot, const core::report::PlotSeries& s, const QColor& c) {
  const bool band = s.lower.size() == s.x.size() && s.upper.size() == s.x.size() && !s.x.empty();
  if (band) {
    QCPGraph* lo = plot.addGraph();
    QCPGraph* hi = plot.addGraph();
    lo->setData(toVector(s.x), toVector(s.lower), true);
    hi->setData(toVector(s.x), toVector(s.upper), true);
    lo->setPen(Qt::NoPen);
    hi->setPen(Qt::NoPen);
    QColor fill = c;
    fill.setAlpha(50);
    hi->setBrush(fill);
    hi->setChannelFillGraph(lo);
    lo->removeFromLegend();
    hi->removeFromLegend();
  }
  QCPGraph* g = plot.addGraph();
  g->setData(toVector(s.x), toVector(s.y), true);
  g->setPen(QPen(c, 2.0));
  g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, c, Qt::white, s.markerSizePx));
  g->setName(QString::fromStdString(s.name));
  if (s.name.empty()) g->removeFromLegend();
}

void addScatter(QCustomPlot& plot, const core::report::PlotSeries& s, const QColor& c) {
  // A curve, not a graph: a graph's data must be sorted by x (it finds the visible range by
  // bisection), and a cloud's points are not. Handed unsorted, a graph drew a handful of them.
  auto* g = new QCPCurve(plot.xAxis, plot.yAxis);
  g->setData(toVector(s.x), toVector(s.y));
  g->setLineStyle(QCPCurve::lsNone);
  g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, c, c, s.markerSizePx));
  g->setName(QString::fromStdString(s.name));
  if (s.name.empty()) g->removeFromLegend();
}

/// Square cells centred on (x, y) coloured by value, on a regular grid; blank where no cell.
/// Returns the cells' outer edges (x0, x1, y0, y1): the axes must show whole cells.
std::array<double, 4> addCells(QCustomPlot& plot, const core::report::PlotSeries& s) {
  if (s.x.empty() || s.x.size() != s.y.size() || s.values.size() != s.x.size()) return {NAN, NAN, NAN, NAN};
  double cell = s.cellSize;
  if (!(cell > 0.0)) {
    std::vector<double> xs = s.x;
    std::sort(xs.begin(), xs.end());
    for (std::size_t i = 1; i < xs.size(); ++i)
      if (xs[i] - xs[i - 1] > 1e-9 && (!(cell > 0.0) || xs[i] - xs[i - 1] < cell)) cell = xs[i] - xs[i - 1];
    if (!(cell > 0.0)) cell = 1.0;
  }
  const auto [x0, x1] = std::minmax_element(s.x.begin(), s.x.end());
  const auto [y0, y1] = std::minmax_element(s.y.begin(), s.y.end());
  const int nx = static_cast<int>(std::lround((*x1 - *x0) / cell)) + 1;
  const int ny = static_cast<int>(std::lround((*y1 - *y0) / cell)) + 1;
  auto* map = new QCPColorMap(plot.xAxis, plot.yAxis);
  map->data()->setSize(nx, ny);
  map->data()->setRange(QCPRange(*x0, *x1), QCPRange(*y0, *y1));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) map->data()->setCell(i, j, std::numeric_limits<double>::quiet_NaN());
  double top = s.valueMax;
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    const int i = static_cast<int>(std::lround((s.x[k] - *x0) / cell));
    const int j = static_cast<int>(std::lround((s.y[k] - *y0) / cell));
    map->data()->setCell(i, j, s.values[k]);
    if (!(s.valueMax > 0.0)) top = std::max(top, s.values[k]);
  }
  // Viridis (perceptually even, colour-blind safe, as the 3D view's error map); blank = no cell.
  QCPColorGradient gradient;
  gradient.clearColorStops();
  gradient.setColorStopAt(0.0, QColor(68, 1, 84));
  gradient.setColorStopAt(0.25, QColor(59, 82, 139));
  gradient.setColorStopAt(0.5, QColor(33, 145, 140));
  gradient.setColorStopAt(0.75, QColor(94, 201, 98));
  gradient.setColorStopAt(1.0, QColor(253, 231, 37));
  gradient.setNanHandling(QCPColorGradient::nhTransparent);
  map->setGradient(gradient);
  map->setInterpolate(false);
  auto* scale = new QCPColorScale(&plot);
  plot.plotLayout()->addElement(plot.plotLayout()->rowCount() - 1, 1, scale);
  scale->setType(QCPAxis::atRight);
  scale->axis()->setLabel(QString::fromStdString(s.valueLabel));
  map->setColorScale(scale);  // the map takes the scale's gradient: set it after
  map->setGradient(gradient);
  map->setDataRange(QCPRange(0.0, top > 0.0 ? top : 1.0));
  auto* margins = new QCPMarginGroup(&plot);
  plot.axisRect()->setMarginGroup(QCP::msBottom | QCP::msTop, margins);
  scale->setMarginGroup(QCP::msBottom | QCP::msTop, margins);
  map->removeFromLegend();
  return {*x0 - 0.5 * cell, *x1 + 0.5 * cell, *y0 - 0.5 * cell, *y1 + 0.5 * cell};
}

/// Everything but the pixels: shared by the image and the range query.
void buildPlot(QCustomPlot& plot, const core::report::PlotSpec& spec) {
  plot.resize(spec.widthPx, spec.heightPx);
  QFont font("DejaVu Sans", 9);
  plot.setFont(font);
  if (!spec.title.empty()) {
    plot.plotLayout()->insertRow(0);
    plot.plotLayout()->addElement(
        0, 0, new QCPTextElement(&plot, QString::fromStdString(spec.title), QFont("DejaVu Sans", 10, QFont::Bold)));
  }
  plot.xAxis->setLabel(QString::fromStdString(spec.xLabel));
  plot.yAxis->setLabel(QString::fromStdString(spec.yLabel));

  std::vector<const core::report::PlotSeries*> bars;
  for (const auto& s : spec.series) {
    if (s.kind == core::report::PlotSeries::Kind::Bars) bars.push_back(&s);
  }
  QCPBarsGroup* group = bars.size() > 1 ? new QCPBarsGroup(&plot) : nullptr;
  // Bar width: the x spacing (categories: 1) split between the series of a group.
  double spacing = 1.0;
  if (spec.xCategories.empty() && !bars.empty() && bars.front()->x.size() > 1) {
    spacing = std::abs(bars.front()->x[1] - bars.front()->x[0]);
  }
  bool anyName = false;
  std::vector<std::array<double, 4>> cellEdges;
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    const QColor c = colourOf(s, i);
    anyName = anyName || !s.name.empty();
    switch (s.kind) {
      case core::report::PlotSeries::Kind::Line:
        addLine(plot, s, c);
        break;
      case core::report::PlotSeries::Kind::Scatter:
        addScatter(plot, s, c);
        break;
      case core::report::PlotSeries::Kind::Cells:
        cellEdges.push_back(addCells(plot, s));
        break;
      case core::report::PlotSeries::Kind::Bars: {
        auto* b = new QCPBars(plot.xAxis, plot.yAxis);
        QVector<double> x, y;
        for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
          if (std::isfinite(s.y[k])) x.push_back(s.x[k]), y.push_back(s.y[k]);
        }
        b->setData(x, y, true);
        b->setWidth(0.8 * spacing / (group ? double(bars.size()) : 1.0));
        b->setPen(QPen(c.darker(130)));
        b->setBrush(c);
        b->setName(QString::fromStdString(s.name));
        if (s.name.empty()) b->removeFromLegend();
        if (group) b->setBarsGroup(group);
        break;
      }
    }
  }
  if (!spec.xCategories.empty()) {
    auto ticker = QSharedPointer<QCPAxisTickerText>::create();
    for (std::size_t k = 0; k < spec.xCategories.size(); ++k) {
      ticker->addTick(double(k), QString::fromStdString(spec.xCategories[k]));
    }
    plot.xAxis->setTicker(ticker);
    if (spec.xCategories.size() > 6) plot.xAxis->setTickLabelRotation(35);
  }
  plot.rescaleAxes();
  for (const auto& e : cellEdges) {
    if (!std::isfinite(e[0])) continue;
    plot.xAxis->setRange(std::min(plot.xAxis->range().lower, e[0]), std::max(plot.xAxis->range().upper, e[1]));
    plot.yAxis->setRange(std::min(plot.yAxis->range().lower, e[2]), std::max(plot.yAxis->range().upper, e[3]));
  }
  // A little room around the data; bars start at zero.
  for (QCPAxis* axis : {plot.xAxis, plot.yAxis}) {
    QCPRange r = axis->range();
    const double pad = r.size() > 0 ? 0.05 * r.size() : 0.5;
    axis->setRange(r.lower - pad, r.upper + pad);
  }
  if (!spec.xCategories.empty()) plot.xAxis->setRange(-0.6, double(spec.xCategories.size()) - 0.4);
  if (!bars.empty()) plot.yAxis->setRangeLower(0.0);
  if (spec.equalAxes) {
    // Same metres per pixel on both axes, widening whichever axis has room, so that all the
    // data stay in view (QCPAxis::setScaleRatio narrows one axis and can cut the data off).
    plot.replot();  // the axis rect needs its size first
    const QCPRange x = plot.xAxis->range(), y = plot.yAxis->range();
    const double w = std::max(1, plot.axisRect()->width()), h = std::max(1, plot.axisRect()->height());
    const double perPixel = std::max(x.size() / w, y.size() / h);
    plot.xAxis->setRange(x.center() - 0.5 * perPixel * w, x.center() + 0.5 * perPixel * w);
    plot.yAxis->setRange(y.center() - 0.5 * perPixel * h, y.center() + 0.5 * perPixel * h);
  }
  if (anyName) {
    plot.legend->setVisible(true);
    plot.legend->setFont(QFont("DejaVu Sans", 8));
    plot.legend->setBrush(QColor(255, 255, 255, 220));
    plot.axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignRight);
  }
}

}  // namespace

QImage renderPlotImage(const core::report::PlotSpec& spec, double scale) {
  if (!ensureHeadlessGui()) return {};
  QCustomPlot plot;
  buildPlot(plot, spec);
  return plot.toPixmap(spec.widthPx, spec.heightPx, scale).toImage();
}

std::array<double, 4> renderedRanges(const core::report::PlotSpec& spec) {
  if (!ensureHeadlessGui()) return {0, 0, 0, 0};
  QCustomPlot plot;
  buildPlot(plot, spec);
  plot.toPixmap(spec.widthPx, spec.heightPx, 1.0);  // lays out and applies the scale ratio
  const QCPRange x = plot.xAxis->range(), y = plot.yAxis->range();
  return {x.lower, x.upper, y.lower, y.upper};
}

std::string renderPlotPng(const core::report::PlotSpec& spec) {
  const QImage image = renderPlotImage(spec);
  if (image.isNull()) return {};
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) return {};
  return std::string(bytes.constData(), static_cast<std::size_t>(bytes.size()));
}

}  // namespace loopscope::report
