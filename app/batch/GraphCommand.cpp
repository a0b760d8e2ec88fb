// `loopscope-batch export-graph DATASET --out graph.g2o` and `loopscope-batch optimise DATASET`:
// the dataset's navigation chain and accepted loop closures as a pose graph, and its optimisation.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "LoopClosureInput.hpp"
#include "Validators.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/graph/GraphFormats.hpp"
#include "loopscope/core/graph/TrajectoryCorrection.hpp"

namespace loopscope::app {
namespace {
namespace fs = std::filesystem;

struct GraphOptions {
  std::string dataset, out, json, tum, html, loss = "cauchy";
  /// Drift-model options the user gave; the rest come from the dataset (poseGraphSettingsFor).
  std::optional<double> perMetre, floor, headingDrift, aidedSigma, aidedTau, depthSigma;
  core::OptimiseSettings optimise;
  bool reviewedOnly = false;

  core::PoseGraphSettings graphFor(const core::Manifest& m) const {
    core::PoseGraphSettings g = core::poseGraphSettingsFor(m);
    auto& d = g.drift;
    for (auto [value, field] :
         {std::pair{perMetre, &d.translationPerMetre}, std::pair{floor, &d.translationFloorM},
          std::pair{headingDrift, &d.headingDriftDegPerHour}, std::pair{aidedSigma, &d.aidedSigmaM},
          std::pair{aidedTau, &d.aidedTauS}, std::pair{depthSigma, &d.depthSigmaM}})
      if (value) *field = *value;
    g.includeUnreviewed = !reviewedOnly;
    return g;
  }
};

void addGraphOptions(CLI::App* cmd, GraphOptions& o) {
  cmd->add_option("dataset", o.dataset, "Dataset folder (or its manifest.json)")->required();
  cmd->add_option("--drift-per-metre", o.perMetre,
                  "Navigation translation error per metre travelled, 1 sigma (default 0.005)")
      ->check(kFiniteNonNegative);
  cmd->add_option("--drift-floor", o.floor, "Smallest navigation translation sigma, metres (default 0.02)")
      ->check(kFiniteNonNegative);
  cmd->add_option("--heading-drift", o.headingDrift, "Gyro heading drift, deg/h (default 2)")
      ->check(kFiniteNonNegative);
  cmd->add_option("--aided-sigma", o.aidedSigma,
                  "Aided navigation (GNSS / USBL): position error sigma per horizontal axis, metres; 0 = dead "
                  "reckoning (default: the dataset's \"navigation\" record, which build writes from the raw "
                  "survey, else 0)")
      ->check(kFiniteNonNegative);
  cmd->add_option("--aided-tau", o.aidedTau,
                  "Aided navigation: error time constant, seconds (default: the dataset's, else 120)")
      ->check(kFiniteNonNegative);
  cmd->add_option("--depth-sigma", o.depthSigma, "Aided navigation: absolute depth sigma, metres (default 0.05)")
      ->check(kFiniteNonNegative);
  cmd->add_flag("--reviewed-only", o.reviewedOnly, "Leave out rule verdicts the engineer has not reviewed");
}

int openManifest(const std::string& path, core::Dataset& ds) {
  auto opened = core::Dataset::open(path);
  if (!opened) return fail(opened.status());
  ds = std::move(opened).value();
  return kExitOk;
}

int runExport(GraphOptions& o) {
  core::Dataset ds;
  if (const int rc = openManifest(o.dataset, ds); rc != kExitOk) return rc;
  auto g = core::buildPoseGraph(ds.manifest(), o.graphFor(ds.manifest()));
  if (!g) return fail(g.status());
  if (auto st = core::writeFileAtomically(o.out, core::writeG2o(*g)); !st) return fail(st);
  if (!o.json.empty())
    if (auto st = core::writeFileAtomically(o.json, core::graphToJson(*g)); !st) return fail(st);
  std::size_t loops = 0;
  for (const auto& e : g->edges) loops += e.kind == core::EdgeKind::LoopClosure;
  std::cout << "wrote " << o.out << ": " << g->vertices.size() << " submaps, " << g->edges.size() - loops
            << " odometry edges, " << loops << " loop-closure edges" << (o.json.empty() ? "" : "; and " + o.json)
            << "\n";
  if (loops == 0)
    std::cout << "note: no accepted loop closures; accept some in the GUI (key A) or pre-fill with "
                 "'loopscope-batch verdicts "
              << o.dataset << "'\n";
  return kExitOk;
}

void printError(const char* label, const std::optional<core::TrajectoryError>& e) {
  if (!e) return;
  std::cout << "  " << std::left << std::setw(30) << label << std::right << std::fixed << std::setprecision(3)
            << "mean " << e->meanTranslationM << " m, RMS " << e->rmsTranslationM << " m, max " << e->maxTranslationM
            << " m, rotation " << e->meanRotationDeg << " deg\n";
}

int runOptimise(GraphOptions& o) {
  auto loss = core::robustLossFromString(o.loss);
  if (!loss) return std::cerr << "error: --loss: '" << o.loss << "' is not cauchy, huber or none\n", kExitUsage;
  o.optimise.loss = *loss;
  if (!(o.optimise.lossScale > 0.0)) return std::cerr << "error: --loss-scale must be > 0\n", kExitUsage;
  core::Dataset ds;
  if (const int rc = openManifest(o.dataset, ds); rc != kExitOk) return rc;
  const auto cancel = installInterruptHandler();
  const core::PoseGraphSettings graph = o.graphFor(ds.manifest());
  auto c = core::correctTrajectory(ds.manifest(), graph, o.optimise, cancel);
  if (!c) return fail(c.status());
  const std::string out = o.out.empty() ? (fs::path(ds.dir()) / "trajectory-optimised.json").string() : o.out;
  const std::string stem = (fs::path(out).parent_path() / fs::path(out).stem()).string();
  const std::string tum = o.tum.empty() ? stem + ".tum" : o.tum, html = o.html.empty() ? stem + ".html" : o.html;
  const std::string name = ds.manifest().name.empty() ? fs::path(ds.dir()).filename().string() : ds.manifest().name;
  for (const auto& [path, text] :
       {std::pair{out, core::correctionToJson(*c, name)}, std::pair{tum, core::correctionToTum(*c)},
        std::pair{html, core::correctionToHtml(*c, name)}}) {
    if (auto st = core::writeFileAtomically(path, text); !st) return fail(st);
  }
  std::ostringstream model;
  if (graph.drift.aidedSigmaM > 0.0)
    model << "aided, " << graph.drift.aidedSigmaM << " m / " << graph.drift.aidedTauS << " s";
  else
    model << "dead reckoning, " << 100.0 * graph.drift.translationPerMetre << " % of distance";
  std::cout << "navigation model: " << model.str()
            << (o.aidedSigma                            ? " (--aided-sigma)"
                : core::navigationAiding(ds.manifest()) ? " (the dataset's)"
                                                        : " (default; --aided-sigma for aided navigation)")
            << "\n";
  std::cout << "optimised " << c->graph.vertices.size() << " submap poses with " << c->loopEdges()
            << " accepted loop closures (" << c->gatedEdges() << " left out by the consistency gate) in "
            << std::setprecision(1) << std::fixed << c->optimised.elapsedMs << " ms: " << c->optimised.message << "\n";
  for (const auto& l : c->optimised.loops) {
    if (!l.gated && l.weight > 0.5) continue;
    std::cout << "  " << l.label << ": " << (l.gated ? "left out" : "down-weighted") << ", innovation chi2 "
              << std::setprecision(1) << l.innovationChi2 << " (gate " << o.optimise.gateChi2 << "), weight "
              << std::setprecision(3) << l.weight << " - review it\n";
  }
  if (c->before) {
    std::cout << "submap-pose error against the truth:\n";
    printError("navigation", c->before);
    printError("optimised", c->after);
    printError("navigation, after a rigid fit", c->beforeAligned);
    printError("optimised, after a rigid fit", c->afterAligned);
  }
  std::cout << "wrote " << out << ", " << tum << ", " << html << "\n";
  if (c->loopEdges() == 0)
    std::cout << "note: no accepted loop closures, so the poses are the navigation's; accept some in the GUI (key A) "
                 "or pre-fill with 'loopscope-batch verdicts "
              << o.dataset << "'\n";
  return kExitOk;
}

}  // namespace

CommandRunner addExportGraphCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("export-graph",
                                 "Write the navigation chain and the accepted loop closures as a pose graph "
                                 "(g2o VERTEX_SE3:QUAT / EDGE_SE3:QUAT with information matrices, and JSON)");
  auto o = std::make_shared<GraphOptions>();
  addGraphOptions(cmd, *o);
  cmd->add_option("--out", o->out, "g2o file to write")->required();
  cmd->add_option("--json", o->json, "Also write the graph as JSON");
  return [o]() { return runExport(*o); };
}

CommandRunner addOptimiseCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("optimise",
                                 "Optimise the submap poses with the accepted loop closures (Ceres pose graph, robust "
                                 "loss, consistency gate); writes corrected poses (JSON, TUM) and an HTML page");
  auto o = std::make_shared<GraphOptions>();
  addGraphOptions(cmd, *o);
  cmd->add_option("--out", o->out, "Corrected poses, JSON (default DATASET/trajectory-optimised.json)");
  cmd->add_option("--tum", o->tum, "Corrected poses, TUM (default beside --out, .tum)");
  cmd->add_option("--html", o->html, "The page with the error table and top-down view (default beside --out, .html)");
  cmd->add_option("--loss", o->loss, "Robust loss on loop closures: cauchy (default), huber or none");
  cmd->add_option("--loss-scale", o->optimise.lossScale, "Robust loss scale, sigmas (default 3)")
      ->check(kFiniteNonNegative);
  cmd->add_option("--gate", o->optimise.gateChi2,
                  "Consistency gate on the innovation against the navigation, chi-square with 6 dof (default 22.46 = "
                  "99.9 %; 0 = off)")
      ->check(kFiniteNonNegative);
  return [o]() { return runOptimise(*o); };
}

}  // namespace loopscope::app
