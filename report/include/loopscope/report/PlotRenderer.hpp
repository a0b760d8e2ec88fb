#pragma once
// Renders a core::report::PlotSpec (lines with bands, scatter, grouped bars, cell heat maps)
// with QCustomPlot, headless.
#include <QImage>
#include <array>
#include <string>

#include "loopscope/core/report/PlotSpec.hpp"

namespace loopscope::report {

/// The plot at spec.widthPx x spec.heightPx logical pixels, `scale` device pixels per pixel
/// (2 = sharp in print). Null image if Qt could not start (see ensureHeadlessGui).
QImage renderPlotImage(const core::report::PlotSpec& spec, double scale = 2.0);

/// The x and y ranges the rendered plot shows: {x lower, x upper, y lower, y upper} (all 0 if Qt
/// could not start). For tests: a figure shows what it claims to.
std::array<double, 4> renderedRanges(const core::report::PlotSpec& spec);

/// renderPlotImage as PNG bytes (empty on failure): a core::report::PlotRenderer.
std::string renderPlotPng(const core::report::PlotSpec& spec);

}  // namespace loopscope::report
