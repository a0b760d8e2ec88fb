// `loopscope-batch verdicts DATASET [--detector Curvature3D --descriptor SHOT] [--min-inliers K]
// [--max-consistency M] [--lc ID ...] [--replace]`: align every loop closure and pre-fill its
// verdict from a rule, for the engineer to review in the GUI. Each verdict is saved as it is
// decided (atomically), so an interrupted run resumes where it stopped.
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "LoopClosureInput.hpp"
#include "Validators.hpp"
#include "loopscope/core/dataset/ManifestFile.hpp"
#include "loopscope/core/pipeline/VerdictRule.hpp"

namespace loopscope::app {
namespace {

struct VerdictsOptions {
  // Default pair: Curvature3D + SHOT. The `paper` study's 117 of 118 for it were measured before
  // the Curvature3D fix (its keypoints were then a thinned copy of the cloud: docs/study.md); the
  // fixed pair accepts 5 of the demo's 12 (ISS + USC: 0), so it still finds something. To be
  // re-chosen on a rerun of the `paper` preset.
  std::string dataset, detector = "Curvature3D", descriptor = "SHOT", profile = "scaled";
  std::vector<std::string> lcs, sets;
  double voxel = 0.0;
  core::VerdictRule rule;
  bool replace = false;
};

core::Status saveMerging(core::ManifestFile& mf) {
  auto saved = mf.save();
  if (!saved) return saved.status();
  if (*saved == core::SaveOutcome::Conflict) return mf.resolve(core::ConflictChoice::Merge);  // the GUI saved meanwhile
  return core::Status::ok();
}

int run(const VerdictsOptions& o) {
  auto mf = core::ManifestFile::open(o.dataset);
  if (!mf) return fail(mf.status());
  std::vector<std::string> todo;
  for (const auto& lc : mf->manifest().loopClosures) {
    if (!o.lcs.empty() && std::find(o.lcs.begin(), o.lcs.end(), lc.id) == o.lcs.end()) continue;
    // An engineer's verdict is never replaced; a rule's only with --replace.
    if (lc.verdict && (lc.verdict->reviewed || !o.replace)) continue;
    todo.push_back(lc.id);
  }
  for (const auto& id : o.lcs)
    if (!mf->manifest().findLoopClosure(id))
      return std::cerr << "error: no loop closure '" << id << "' in " << mf->path() << "\n", kExitInputError;
  std::cout << o.rule.describe() << "; " << o.detector << " + " << o.descriptor << " (" << o.profile << "); "
            << todo.size() << " loop closure(s) to decide\n";
  const auto cancel = installInterruptHandler();
  int accepted = 0, rejected = 0, failed = 0;
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (cancel.cancelled()) return std::cerr << "interrupted; decided verdicts are saved\n", kExitCancelled;
    FeatureCliOptions f;
    f.inputs = {o.dataset};
    f.lc = todo[k];
    f.detector = o.detector;
    f.descriptor = o.descriptor;
    f.profile = o.profile;
    f.voxel = o.voxel;
    f.sets = o.sets;
    LoopClosureInput in;
    if (const int rc = loadLoopClosureInput(f, in, true); rc != kExitOk) return rc;
    core::PipelineSettings s;
    s.detector = in.detector;
    s.descriptor = in.descriptor;
    s.features = in.settings;
    s.computeCovariance = true;
    s.success.minInliers = o.rule.minInliers;
    core::applyResolutionDefaults(s, in.resolution);
    in.alignment.applyTo(s);
    auto r = core::runAlignmentPipeline(in.source, in.target, in.lc.T_target_source_prior, in.lc.T_target_source_true,
                                        s, {}, cancel);
    if (!r) {
      if (r.status().code() == core::ErrorCode::Cancelled) continue;
      std::cerr << "  " << todo[k] << ": " << r.status().message() << " (no verdict)\n";
      ++failed;
      continue;
    }
    const core::RuleDecision d = core::applyRule(o.rule, *r);
    core::LoopVerdict v;
    v.decision = d.decision;
    v.decidedBy = o.rule.describe();
    v.reviewed = false;
    v.decidedAt = core::utcTimestamp();
    v.alignment = core::alignmentRecord(*r, s);
    if (auto st = mf->setVerdict(todo[k], v); !st) return fail(st);
    if (auto st = saveMerging(*mf); !st) return fail(st);
    (d.decision == core::VerdictDecision::Accepted ? accepted : rejected)++;
    std::cout << "[" << k + 1 << "/" << todo.size() << "] " << todo[k] << ": " << core::toString(d.decision) << " ("
              << d.why << "; " << v.alignment.coarseInliers << " inliers";
    if (v.alignment.consistencyErrorM >= 0)
      std::cout << ", consistency " << std::fixed << std::setprecision(4) << v.alignment.consistencyErrorM << " m";
    if (r->fineVsTruth)
      std::cout << ", vs truth " << std::setprecision(3) << r->fineVsTruth->rotationDeg << " deg / "
                << r->fineVsTruth->translationM << " m";
    std::cout << ")" << std::endl;
  }
  const core::VerdictProgress p = core::verdictProgress(mf->manifest());
  std::cout << "decided " << accepted << " accepted, " << rejected << " rejected"
            << (failed ? ", " + std::to_string(failed) + " could not be aligned" : std::string())
            << "; the dataset now has " << p.accepted << " accepted, " << p.rejected << " rejected (" << p.unreviewed
            << " to review) of " << p.total << "\n";
  return failed ? kExitPartial : kExitOk;
}

}  // namespace

CommandRunner addVerdictsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("verdicts",
                                 "Pre-fill loop-closure verdicts from a rule (inliers, fine alignment, "
                                 "self-consistency error) for the engineer to review; verdicts given in the GUI are "
                                 "never replaced");
  auto o = std::make_shared<VerdictsOptions>();
  cmd->add_option("dataset", o->dataset, "Dataset folder (or its manifest.json)")->required();
  cmd->add_option("--detector", o->detector, "Detector (default Curvature3D: the study's best pair)");
  cmd->add_option("--descriptor", o->descriptor, "Descriptor (default SHOT)");
  cmd->add_option("--profile", o->profile, "scaled (default) or pcl-defaults");
  cmd->add_option("--voxel", o->voxel, "Voxel-downsample both submaps first (metres)")->check(kFinitePositive);
  cmd->add_option("--set", o->sets, "Override a parameter: GROUP.NAME=VALUE (as for align)");
  cmd->add_option("--lc", o->lcs, "Only these loop closures (repeatable)");
  cmd->add_option("--min-inliers", o->rule.minInliers, "Fewest coarse inliers to accept (default 10)")
      ->check(wholeIn(3, 1000000, "a whole number 3..1000000"));
  cmd->add_option("--max-consistency", o->rule.maxConsistencyM,
                  "Largest self-consistency error after fine alignment to accept, metres (default 0.05; 0 = not "
                  "checked)")
      ->check(finiteIn(0.0, 1e6, "a finite number 0..1e6"));
  cmd->add_flag("--replace", o->replace, "Decide again where a rule's unreviewed verdict exists");
  return [o]() { return run(*o); };
}

}  // namespace loopscope::app
