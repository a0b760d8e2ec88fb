// correctionToHtml: the `optimise` command's page (error table and a top-down SVG).
#include <algorithm>
#include <iomanip>
#include <sstream>

#include "loopscope/core/graph/TrajectoryCorrection.hpp"
#include "report/HtmlEscape.hpp"

namespace loopscope::core {
namespace {

struct Frame {
  Eigen::Vector2d lo{1e300, 1e300}, hi{-1e300, -1e300};
  double scale = 1.0;
  int width = 960, height = 720, margin = 30;
  void add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  void finish() {
    const Eigen::Vector2d span = (hi - lo).cwiseMax(1e-6);
    scale = std::min((width - 2 * margin) / span.x(), (height - 2 * margin) / span.y());
  }
  // North (y) up.
  double x(const Eigen::Vector3d& p) const { return margin + (p.x() - lo.x()) * scale; }
  double y(const Eigen::Vector3d& p) const { return height - margin - (p.y() - lo.y()) * scale; }
};

std::string polyline(const Frame& f, const std::vector<Eigen::Vector3d>& pts, const char* style) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << "<polyline fill='none' " << style << " points='";
  for (const auto& p : pts) os << f.x(p) << ',' << f.y(p) << ' ';
  os << "'/>\n";
  return os.str();
}

std::string row(const char* label, const std::optional<TrajectoryError>& e) {
  std::ostringstream os;
  os << std::fixed << "<tr><td>" << label << "</td>";
  if (!e) return os.str() + "<td colspan=4>no truth</td></tr>\n";
  os << std::setprecision(3) << "<td>" << e->meanTranslationM << "</td><td>" << e->rmsTranslationM << "</td><td>"
     << e->maxTranslationM << "</td><td>" << std::setprecision(3) << e->meanRotationDeg << "</td></tr>\n";
  return os.str();
}

}  // namespace

std::string correctionToHtml(const TrajectoryCorrection& c, const std::string& name) {
  const auto& V = c.graph.vertices;
  std::vector<Eigen::Vector3d> nav, opt, truth;
  Frame f;
  for (std::size_t i = 0; i < V.size(); ++i) {
    nav.push_back(V[i].T_world.translation());
    opt.push_back(c.optimised.T_world[i].translation());
    f.add(nav.back());
    f.add(opt.back());
    if (V[i].T_world_true) truth.push_back(V[i].T_world_true->translation()), f.add(truth.back());
  }
  f.finish();
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << f.width << "' height='" << f.height
      << "' style='background:#fff;border:1px solid #ccc'>\n";
  if (truth.size() == V.size()) svg << polyline(f, truth, "stroke='#2a9d3a' stroke-width='1.5' stroke-dasharray='5,3'");
  svg << polyline(f, nav, "stroke='#999' stroke-width='1.5'");
  svg << polyline(f, opt, "stroke='#1f5fbf' stroke-width='1.5'");
  std::size_t li = 0;
  svg << std::fixed << std::setprecision(1);
  for (const auto& e : c.graph.edges) {
    if (e.kind != EdgeKind::LoopClosure) continue;
    const bool gated = li < c.optimised.loops.size() && c.optimised.loops[li].gated;
    ++li;
    svg << "<line x1='" << f.x(opt[e.from]) << "' y1='" << f.y(opt[e.from]) << "' x2='" << f.x(opt[e.to]) << "' y2='"
        << f.y(opt[e.to]) << "' stroke='" << (gated ? "#d62728' stroke-dasharray='4,3" : "#ff9f1c")
        << "' stroke-width='2'><title>" << htmlEscape(e.label) << (gated ? " (left out by the gate)" : "")
        << "</title></line>\n";
  }
  // A scale bar: the largest round length below a fifth of the width.
  const double span = (f.width - 2 * f.margin) / f.scale / 5.0;
  double bar = 1.0;
  while (bar * 10 <= span) bar *= 10;
  while (bar > span) bar /= 10;
  svg << "<line x1='" << f.margin << "' y1='" << f.height - 12 << "' x2='" << f.margin + bar * f.scale << "' y2='"
      << f.height - 12 << "' stroke='#000' stroke-width='2'/><text x='" << f.margin + bar * f.scale + 6 << "' y='"
      << f.height - 8 << "' font-size='12'>" << bar << " m</text>\n";
  svg << "</svg>\n";
  std::ostringstream os;
  os << "<!doctype html>\n<html><head><meta charset='utf-8'><title>loopscope: " << htmlEscape(name)
     << " trajectory</title><style>body{font-family:sans-serif;margin:24px}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:4px "
        "8px;text-align:right}td:first-child{text-align:left}</style></head><body>\n"
     << "<h1>" << htmlEscape(name) << ": corrected trajectory</h1>\n<p>" << V.size() << " submaps, " << c.loopEdges()
     << " accepted loop closures (" << c.gatedEdges() << " left out by the consistency gate), loss "
     << toString(c.optimiseSettings.loss) << " at " << c.optimiseSettings.lossScale
     << " sigmas. Solver: " << htmlEscape(c.optimised.message) << "</p>\n"
     << "<h2>Submap-pose error against the truth</h2>\n<table><tr><th></th><th>mean m</th><th>RMS m</th><th>max "
        "m</th><th>mean deg</th></tr>\n"
     << row("navigation", c.before) << row("optimised", c.after)
     << row("navigation, after a rigid fit", c.beforeAligned) << row("optimised, after a rigid fit", c.afterAligned)
     << "</table>\n"
     << "<h2>Top-down (north up)</h2>\n<p><span style='color:#999'>&#9644; navigation</span> &nbsp; "
        "<span style='color:#1f5fbf'>&#9644; optimised</span> &nbsp; <span style='color:#2a9d3a'>&#9644; truth "
        "(dashed)</span> &nbsp; <span style='color:#ff9f1c'>&#9644; loop closure</span> &nbsp; <span "
        "style='color:#d62728'>&#9644; left out by the gate</span></p>\n"
     << svg.str() << "</body></html>\n";
  return os.str();
}

}  // namespace loopscope::core
