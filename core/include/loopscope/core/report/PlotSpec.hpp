#pragma once
// A plot described as plain data (std only), so core can say *what* to draw and a renderer
// outside core (loopscope_report: QCustomPlot, headless) decides *how*. Generic on purpose:
// the study report and a per-loop-closure report both build these.
#include <functional>
#include <string>
#include <vector>

namespace loopscope::core::report {

struct PlotSeries {
  /// Cells: a heat map of square cells of `cellSize` centred on (x, y), coloured by `values`
  /// (a colour scale named `valueLabel`; cells not listed are left blank).
  enum class Kind { Line, Scatter, Bars, Cells };
  std::string name;  ///< legend text; empty = not in the legend
  Kind kind = Kind::Line;
  std::vector<double> x, y;  ///< same length; NaN y = gap
  /// Optional band around a line (e.g. a 95 % confidence band): same length as x, or empty.
  std::vector<double> lower, upper;
  std::string color;           ///< "#rrggbb"; empty = the renderer's palette, in series order
  double markerSizePx = 6.0;   ///< scatter markers and line points
  std::vector<double> values;  ///< Cells: one per (x, y)
  double cellSize = 0.0;       ///< Cells: edge length in x / y units (<= 0: the smallest spacing of x)
  double valueMax = 0.0;       ///< Cells: top of the colour scale (<= 0: the largest value)
  std::string valueLabel;      ///< Cells: the colour scale's title
};

struct PlotSpec {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
  /// When set, x values are 0..n-1 and the x axis shows these labels (bars per category).
  std::vector<std::string> xCategories;
  bool equalAxes = false;  ///< same metres per pixel on x and y (top-down maps)
  int widthPx = 720, heightPx = 340;
};

/// Renders a plot; returns PNG bytes, or an empty string when it could not render.
using PlotRenderer = std::function<std::string(const PlotSpec&)>;

/// An empty plan-view plot: x / y in metres of the target submap's frame, equal axes.
PlotSpec topDownAxes(int widthPx = 560, int heightPx = 480);

/// Two clouds seen from above (x, y), `a` grey under `b` coloured, equal axes: every point
/// given is drawn (callers thin large clouds first).
PlotSpec topDownPlot(const std::vector<double>& ax, const std::vector<double>& ay, const std::string& aName,
                     const std::vector<double>& bx, const std::vector<double>& by, const std::string& bName);

/// Bars of a histogram of `values` in `bins` equal bins between their min and max.
PlotSpec histogramPlot(const std::string& title, const std::string& xLabel, const std::vector<double>& values,
                       int bins = 20);

/// `<img src="data:image/png;base64,...">` payload for PNG bytes.
std::string base64(const std::string& bytes);

}  // namespace loopscope::core::report
