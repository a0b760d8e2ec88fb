// `loopscope-batch align DATASET --lc ID --detector D --descriptor F [--coarse teaser|ransac]
// [--fine icp|gicp|none] [--json]`: the whole pipeline for one loop closure, with metrics.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "LoopClosureInput.hpp"
#include "Validators.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"
#include "loopscope/core/pipeline/PipelineReport.hpp"

namespace loopscope::app {
namespace {

struct AlignOptions {
  FeatureCliOptions f;
  std::string coarse = "teaser", fine = "icp", out;
  std::optional<double> noiseBound;  ///< unset: kNoiseBoundResolutions x resolution
  std::optional<double> minInliers;  ///< unset: the CoarseSettings default
  bool json = false;
};

void printPose(const char* label, const core::PoseError& e) {
  std::cout << "    " << std::left << std::setw(18) << label << std::right << std::fixed << std::setprecision(3)
            << e.rotationDeg << " deg, " << std::setprecision(4) << e.translationM << " m\n";
}

int run(const AlignOptions& o) {
  // Usage errors first, before any file is read.
  core::PipelineSettings s;
  core::AlignmentOverrides overrides;
  auto coarse = core::coarseMethodFromString(o.coarse);
  if (!coarse) return std::cerr << "error: --coarse: " << coarse.status().message() << "\n", kExitUsage;
  overrides.coarseMethod = *coarse;
  if (o.fine == "none") {
    s.runFine = false;
  } else {
    auto fine = core::fineMethodFromString(o.fine);
    if (!fine) return std::cerr << "error: --fine: " << fine.status().message() << " or none\n", kExitUsage;
    overrides.fineMethod = *fine;
  }
  for (const auto& [name, flag, value] : {std::tuple{"noiseBoundM", "--noise-bound", o.noiseBound},
                                          std::tuple{"minInliers", "--min-inliers", o.minInliers}}) {
    if (!value) continue;
    if (auto st = overrides.set(std::string(name) == "minInliers" ? "success" : "coarse", name, *value); !st)
      return std::cerr << "error: " << flag << ": " << st.message() << "\n", kExitUsage;
  }
  LoopClosureInput in;
  if (const int rc = loadLoopClosureInput(o.f, in, true); rc != kExitOk) return rc;
  s.detector = in.detector;
  s.descriptor = in.descriptor;
  s.features = in.settings;
  core::applyResolutionDefaults(s, in.resolution);
  in.alignment.applyTo(s);  // --set coarse.* / fine.*
  overrides.applyTo(s);     // --coarse, --fine, --noise-bound, --min-inliers
  const auto cancel = installInterruptHandler();
  auto r = core::runAlignmentPipeline(in.source, in.target, in.lc.T_target_source_prior, in.lc.T_target_source_true, s,
                                      o.json ? core::ProgressFn{} : terminalProgress("align"), cancel);
  if (!r) {
    if (r.status().code() == core::ErrorCode::Cancelled) return std::cerr << "\ninterrupted\n", kExitCancelled;
    return fail(r.status());
  }
  std::string json = core::pipelineResultToJson(*r, s, in.lc.id);
  if (in.shifted()) {
    // Far clouds were read shifted (in double precision); give the result in the files' frames too.
    auto j = nlohmann::json::parse(json);
    const Eigen::Isometry3d T = in.toOriginal(r->T_target_source);
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) rows.push_back({T(i, 0), T(i, 1), T(i, 2), T(i, 3)});
    j["T_target_source_original_frames"] = rows;
    j["source_offset_m"] = {in.sourceOffset.x(), in.sourceOffset.y(), in.sourceOffset.z()};
    j["target_offset_m"] = {in.targetOffset.x(), in.targetOffset.y(), in.targetOffset.z()};
    json = j.dump(2) + "\n";
  }
  if (!o.out.empty()) {
    if (auto st = core::writeFileAtomically(o.out, json); !st) return fail(st);
  }
  if (o.json) {
    std::cout << json;
    return r->matchingFailed ? kExitPartial : kExitOk;
  }
  const auto& f = r->features;
  std::cout << "loop closure " << in.lc.id << " (" << in.lc.section << "): " << in.lc.sourceSubmap << " -> "
            << in.lc.targetSubmap << "\n"
            << "  features  " << f.detector << " + " << f.descriptor << " (" << f.profile << "): keypoints "
            << f.source.keypoints.size() << " / " << f.target.keypoints.size() << ", matches "
            << f.correspondences.size() << "\n  coarse    " << core::displayName(s.coarse.method) << ", noise bound "
            << s.coarse.noiseBoundM << " m\n";
  for (const auto& st : r->coarse.stages) {
    std::cout << "    " << std::left << std::setw(12) << st.name << std::right << std::setw(6) << st.count << "  "
              << std::fixed << std::setprecision(1) << st.ms << " ms  " << st.note << "\n";
  }
  std::cout << "  result    " << (r->matchingFailed ? "FAILED (" + r->failure + ")" : std::string("success"))
            << ", recall " << std::setprecision(3) << r->recall << "\n";
  if (!r->matchingFailed) {
    printPose("coarse vs prior", r->coarseVsPrior);
    if (r->coarseVsTruth) printPose("coarse vs truth", *r->coarseVsTruth);
  }
  if (r->fine) {
    std::cout << "  fine      " << core::displayName(s.fine.method)
              << (r->fineFromPrior ? " from the prior" : " from the coarse result") << ": "
              << (r->fine->valid
                      ? std::to_string(r->fine->iterations) + " iterations, rms " + std::to_string(r->fine->rmsM) + " m"
                      : "invalid: " + r->fine->reason)
              << "\n";
    if (r->fine->valid) {
      printPose("fine vs prior", r->fineVsPrior);
      if (r->fineVsTruth) printPose("fine vs truth", *r->fineVsTruth);
    }
  }
  if (r->priorVsTruth) printPose("prior vs truth", *r->priorVsTruth);
  auto printMatrix = [](const char* label, const Eigen::Isometry3d& T) {
    if (*label) std::cout << "  " << label << "\n";
    std::cout << std::setprecision(8);
    for (int i = 0; i < 4; ++i)
      std::cout << "    " << std::setw(14) << T(i, 0) << " " << std::setw(14) << T(i, 1) << " " << std::setw(14)
                << T(i, 2) << " " << std::setw(18) << T(i, 3) << "\n";
  };
  const char* which = r->fine && r->fine->valid ? "fine"
                      : !r->matchingFailed      ? "coarse"
                                                : "the prior (alignment failed)";
  std::cout << "  estimate  T_target_source, from " << which << " (maps source points into the target):\n";
  printMatrix(in.shifted() ? "in the stored (shifted) frames" : "", r->T_target_source);
  if (in.shifted()) printMatrix("in the files' original frames", in.toOriginal(r->T_target_source));
  auto consistency = [](const char* label, const core::SelfConsistencyResult& c) {
    if (!c.valid) return;
    std::cout << "    " << std::left << std::setw(18) << label << std::right << std::setprecision(4) << "mean "
              << c.meanM << " m, rms " << c.rmsM << " m, max " << c.maxM << " m over " << c.cells.size() << " cells\n";
  };
  std::cout << "  self-consistency error\n";
  consistency("initial (prior)", r->consistencyInitial);
  consistency("after coarse", r->consistencyCoarse);
  consistency("after fine", r->consistencyFine);
  std::cout << std::setprecision(1) << "  time      extraction " << r->timings.extractionMs << " ms, matching "
            << r->timings.matchingMs << " ms, coarse " << r->timings.coarseMs << " ms, fine " << r->timings.fineMs
            << " ms, total " << r->timings.totalMs << " ms\n";
  return r->matchingFailed ? kExitPartial : kExitOk;
}

}  // namespace

CommandRunner addAlignCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("align",
                                 "Align one loop closure: features, coarse (TEASER-style or RANSAC) and fine "
                                 "(ICP / GICP) alignment, with se(3) and self-consistency errors");
  auto o = std::make_shared<AlignOptions>();
  addFeatureOptions(cmd, o->f);
  cmd->add_option("--coarse", o->coarse, "teaser (default) or ransac");
  cmd->add_option("--fine", o->fine, "icp (default), gicp or none");
  cmd->add_option("--noise-bound", o->noiseBound, "Coarse noise bound, metres (default: 4 x resolution)")
      ->check(kFinitePositive);
  cmd->add_option("--min-inliers", o->minInliers, "Fewest coarse inliers that count as success (default 10)")
      ->check(wholeIn(3, 1000000, "a whole number 3..1000000"));
  cmd->add_flag("--json", o->json, "Print the full result as JSON instead of text");
  cmd->add_option("--out", o->out, "Also write the JSON result to this file");
  return [o]() { return run(*o); };
}

}  // namespace loopscope::app
