#include "loopscope/core/report/PlotSpec.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace loopscope::core::report {

PlotSpec histogramPlot(const std::string& title, const std::string& xLabel, const std::vector<double>& values,
                       int bins) {
  PlotSpec p;
  p.title = title;
  p.xLabel = xLabel;
  p.yLabel = "count";
  PlotSeries s;
  s.kind = PlotSeries::Kind::Bars;
  if (!values.empty() && bins > 0) {
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    const double a = *lo, w = *hi > *lo ? (*hi - *lo) / bins : 1.0;
    std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
    for (double v : values) {
      const int b = std::clamp(static_cast<int>(std::floor((v - a) / w)), 0, bins - 1);
      count[static_cast<std::size_t>(b)] += 1.0;
    }
    for (int b = 0; b < bins; ++b) {
      s.x.push_back(a + (b + 0.5) * w);
      s.y.push_back(count[static_cast<std::size_t>(b)]);
    }
  }
  p.series.push_back(std::move(s));
  return p;
}

PlotSpec topDownAxes(int widthPx, int heightPx) {
  PlotSpec plot;
  plot.xLabel = "x (m, target submap frame)";
  plot.yLabel = "y (m)";
  plot.equalAxes = true;
  plot.widthPx = widthPx;
  plot.heightPx = heightPx;
  return plot;
}

PlotSpec topDownPlot(const std::vector<double>& ax, const std::vector<double>& ay, const std::string& aName,
                     const std::vector<double>& bx, const std::vector<double>& by, const std::string& bName) {
  PlotSpec plot = topDownAxes();
  for (const auto& [x, y, name, colour] :
       {std::tuple{&ax, &ay, &aName, "#9a9a9a"}, std::tuple{&bx, &by, &bName, "#D55E00"}}) {
    PlotSeries s;
    s.kind = PlotSeries::Kind::Scatter;
    s.name = *name;
    s.color = colour;
    s.markerSizePx = 2.0;
    s.x = *x;
    s.y = *y;
    plot.series.push_back(std::move(s));
  }
  return plot;
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

}  // namespace loopscope::core::report
