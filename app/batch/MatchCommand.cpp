// `loopscope-batch match DATASET --lc ID | SOURCE TARGET --detector D --descriptor F`: keypoints, descriptors
// and mutual matches for one loop closure, with a summary and optional correspondence file.
#include <csignal>
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "LoopClosureInput.hpp"
#include "loopscope/core/alignment/CorrespondenceCsv.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"

namespace loopscope::app {
namespace {

struct MatchOptions {
  FeatureCliOptions f;
  std::string out;
};

void printSide(const char* name, const core::FeatureSide& s) {
  std::cout << "  " << std::left << std::setw(8) << name << s.points << " points, " << s.keypoints.size()
            << " keypoints, " << s.validDescriptors << " valid descriptors (" << s.invalidDescriptors << " dropped)\n";
}

int run(const MatchOptions& mo) {
  LoopClosureInput in;
  if (const int rc = loadLoopClosureInput(mo.f, in); rc != kExitOk) return rc;
  const auto& source = in.source;
  const auto& target = in.target;
  const auto& settings = in.settings;
  const double resolution = in.resolution;
  const core::LoopClosure* lc = &in.lc;
  const auto& o = mo;
  const auto cancel = installInterruptHandler();
  auto r = core::matchFeatures(source, target, in.detector, in.descriptor, settings, terminalProgress("match"), cancel);
  if (!r) {
    if (r.status().code() == core::ErrorCode::Cancelled) return std::cerr << "\ninterrupted\n", kExitCancelled;
    return fail(r.status());
  }
  std::cout << "loop closure " << lc->id << ": " << lc->sourceSubmap << " -> " << lc->targetSubmap << "\n"
            << "  method  " << r->detector << " + " << r->descriptor << ", profile " << r->profile;
  if (settings.profile == core::FeatureProfile::Scaled) std::cout << " (resolution " << resolution << " m)";
  std::cout << "\n";
  printSide("source", r->source);
  printSide("target", r->target);
  std::cout << "  matches " << r->correspondences.size() << (settings.matching.mutualOnly ? " mutual" : "");
  if (settings.matching.ratio < 1.0) std::cout << ", ratio < " << settings.matching.ratio;
  std::cout << "\n";
  if (lc->T_target_source_true && !r->correspondences.empty()) {
    // Correct: the matched target point lies within 2 resolutions of the true position.
    std::size_t good = 0;
    for (const auto& c : r->correspondences) {
      const Eigen::Vector3d p =
          *lc->T_target_source_true * source.points[static_cast<std::size_t>(c.sourceIndex)].cast<double>();
      good += (p - target.points[static_cast<std::size_t>(c.targetIndex)].cast<double>()).norm() < 2.0 * resolution;
    }
    std::cout << "  correct " << good << " of " << r->correspondences.size() << " (within " << 2.0 * resolution
              << " m of the ground truth)\n";
  }
  std::cout << std::fixed << std::setprecision(1) << "  time    normals " << r->timings.normalsMs << " ms, detection "
            << r->timings.detectionMs << " ms, description " << r->timings.descriptionMs << " ms, matching "
            << r->timings.matchingMs << " ms, total " << r->timings.totalMs << " ms\n";
  if (!o.out.empty()) {
    const bool json = o.out.size() >= 5 && o.out.substr(o.out.size() - 5) == ".json";
    // The CSV carries the noise bound align would use here, so `coarse` on it gives align's result.
    core::PipelineSettings aligned;
    core::applyResolutionDefaults(aligned, resolution);
    const std::string text = json
                                 ? core::featureResultToJson(*r, source, target)
                                 : core::noiseBoundCsvComment(aligned.coarse.noiseBoundM) +
                                       core::correspondencesToCsv(*r, source, target, in.sourceOffset, in.targetOffset);
    if (core::Status st = core::writeFileAtomically(o.out, text); !st) return fail(st);
    std::cout << "  wrote   " << o.out;
    if (!json)
      std::cout << std::defaultfloat << std::setprecision(6) << " (with align's coarse noise bound, "
                << aligned.coarse.noiseBoundM << " m)";
    std::cout << "\n";
  }
  if (!r->ok()) {
    std::cerr << "warning: " << core::toString(r->outcome) << ": " << r->message << "\n";
    return kExitPartial;
  }
  return kExitOk;
}

}  // namespace

CommandRunner addMatchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("match", "Detect keypoints, describe them and match descriptors for one loop closure");
  auto o = std::make_shared<MatchOptions>();
  addFeatureOptions(cmd, o->f);
  cmd->add_option("--out", o->out, "Write correspondences: .csv (indices, distance, xyz) or .json (full result)");
  return [o]() { return run(*o); };
}

}  // namespace loopscope::app
