// `loopscope-batch coarse CORR.csv [--noise-bound B] [--min-inliers K] [--max-correspondences N]
//  [--method teaser|ransac] [--repeat R] [--json]`: the coarse solver on correspondences from
// any tool (`match --out X.csv`, or plain sx,sy,sz,tx,ty,tz rows). Without --noise-bound the
// file's `# noise_bound_m=` line is used (match --out writes the bound align uses on those
// submaps, so the file gives align's coarse result), else kDefaultNoiseBoundM.
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "LoopClosureInput.hpp"
#include "Validators.hpp"
#include "loopscope/core/alignment/AlignmentParameters.hpp"
#include "loopscope/core/alignment/CoarseAligner.hpp"
#include "loopscope/core/alignment/CorrespondenceCsv.hpp"
#include "loopscope/core/base/Threads.hpp"

namespace loopscope::app {
namespace {

struct CoarseOptions {
  std::string file;
  std::string method = "teaser";
  std::optional<double> noiseBound;  ///< --noise-bound; unset: the file's, else kDefaultNoiseBoundM
  std::size_t minInliers = core::CoarseSettings{}.minInliers;
  std::size_t maxCorrespondences = core::CoarseSettings{}.maxCorrespondences;
  int repeat = 1;
  int threads = 0;
  bool json = false;
};

/// For plain files with no `# noise_bound_m=` line: 5 cm, a few laser-scanner resolutions.
constexpr double kDefaultNoiseBoundM = 0.05;

nlohmann::json indices(const std::vector<int>& v) {
  return nlohmann::json(v);
}

nlohmann::json resultJson(const core::CoarseResult& r, const CoarseOptions& o, const core::CoarseSettings& s,
                          const char* boundFrom, std::size_t n, const std::vector<double>& ms) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) {
    const auto& T = r.T_target_source;
    rows.push_back({T(i, 0), T(i, 1), T(i, 2), T(i, 3)});
  }
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& st : r.stages)
    stages.push_back({{"name", st.name}, {"count", st.count}, {"ms", st.ms}, {"note", st.note}});
  return {{"file", o.file},
          {"method", o.method},
          {"noise_bound_m", s.noiseBoundM},
          {"noise_bound_from", boundFrom},
          {"min_inliers", o.minInliers},
          {"correspondences", n},
          {"valid", r.valid},
          {"matching_failed", r.matchingFailed},
          {"reason", r.reason},
          {"T_target_source", rows},
          {"capped", r.capped},
          {"used", r.used.size()},
          {"graph_edges", r.graphEdges},
          {"clique", r.cliqueMembers.size()},
          {"clique_exact", r.cliqueExact},
          {"rotation_inliers", r.rotationInliers.size()},
          {"translation_inliers", r.translationInliers.size()},
          {"final_inliers", indices(r.finalInliers)},
          {"stages", stages},
          {"runs", ms.size()},
          {"median_ms", ms[ms.size() / 2]},
          {"min_ms", ms.front()}};
}

int runCoarse(const CoarseOptions& o) {
  core::CorrespondenceCsvNotes notes;
  auto corr = core::readCorrespondencesCsv(o.file, &notes);
  if (!corr) return fail(corr.status());
  core::CoarseSettings s;
  auto method = core::coarseMethodFromString(o.method);
  if (!method) return std::cerr << "error: --method: " << method.status().message() << "\n", kExitUsage;
  s.method = *method;
  const char* boundFrom = o.noiseBound ? "--noise-bound" : notes.noiseBoundM ? "the file" : "the default";
  s.noiseBoundM = o.noiseBound.value_or(notes.noiseBoundM.value_or(kDefaultNoiseBoundM));
  s.minInliers = o.minInliers;
  s.maxCorrespondences = o.maxCorrespondences;
  const auto cancel = installInterruptHandler();
  core::CoarseResult r;
  std::vector<double> ms;
  core::runWithThreads(o.threads, [&] {
    // With --repeat, one untimed run first: the figures are a warm solver's, as a study sees it.
    for (int i = o.repeat > 1 ? -1 : 0; i < o.repeat && !cancel.cancelled(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      r = core::alignCoarse(*corr, s, cancel);
      const double t = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (i >= 0) ms.push_back(t);
    }
  });
  if (cancel.cancelled()) return std::cerr << "cancelled\n", kExitCancelled;
  std::sort(ms.begin(), ms.end());
  if (o.json) {
    std::cout << resultJson(r, o, s, boundFrom, corr->size(), ms).dump(2) << "\n";
    return r.matchingFailed ? kExitPartial : kExitOk;
  }
  std::cout << o.file << ": " << corr->size() << " correspondences"
            << (corr->descriptorDistance.empty() ? "" : " with descriptor distances") << "\n"
            << "  solver   " << core::displayName(s.method) << ", noise bound " << s.noiseBoundM << " m (" << boundFrom
            << "), min inliers " << s.minInliers << "\n";
  for (const auto& st : r.stages) {
    std::cout << "    " << std::left << std::setw(12) << st.name << std::right << std::setw(7) << st.count << "  "
              << std::fixed << std::setprecision(3) << std::setw(9) << st.ms << " ms  " << st.note << "\n";
  }
  std::cout << "  inliers  clique " << r.cliqueMembers.size() << (r.cliqueExact ? " (exact)" : "") << ", rotation "
            << r.rotationInliers.size() << ", translation " << r.translationInliers.size() << ", final "
            << r.finalInliers.size() << "\n"
            << "  result   "
            << (r.matchingFailed ? "FAILED (" + (r.reason.empty() ? std::string("too few inliers") : r.reason) + ")"
                                 : std::string("success"))
            << "\n  time     " << std::setprecision(3) << ms[ms.size() / 2] << " ms"
            << (ms.size() > 1
                    ? " median of " + std::to_string(ms.size()) + " runs (min " + std::to_string(ms.front()) + ")"
                    : std::string())
            << "\n  T_target_source (maps source points into the target):\n"
            << std::setprecision(8);
  for (int i = 0; i < 4; ++i) {
    const auto& T = r.T_target_source;
    std::cout << "    " << std::setw(14) << T(i, 0) << " " << std::setw(14) << T(i, 1) << " " << std::setw(14)
              << T(i, 2) << " " << std::setw(18) << T(i, 3) << "\n";
  }
  return r.matchingFailed ? kExitPartial : kExitOk;
}

}  // namespace

CommandRunner addCoarseCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("coarse",
                                 "Coarse alignment (TEASER-style robust solver) of correspondences from a CSV file: "
                                 "`match --out X.csv` or rows sx,sy,sz,tx,ty,tz");
  auto o = std::make_shared<CoarseOptions>();
  cmd->add_option("correspondences", o->file, "CSV of correspondences")->required();
  cmd->add_option("--method", o->method, "teaser (default) or ransac")->capture_default_str();
  cmd->add_option("--noise-bound", o->noiseBound,
                  "Bound on a true correspondence's residual, metres (default: the file's `# noise_bound_m=` line, "
                  "which match --out writes with the bound align uses; else 0.05)")
      ->check(kFinitePositive);
  cmd->add_option("--min-inliers", o->minInliers, "Fewest final inliers that count as success")
      ->capture_default_str()
      ->check(wholeIn(3, 1000000, "a whole number 3..1000000"));
  cmd->add_option("--max-correspondences", o->maxCorrespondences,
                  "Best-N cap by descriptor distance before the graph (0 = none; at most 20000 are solved)")
      ->capture_default_str()
      ->check(wholeIn(0, 100000000, "a whole number >= 0"));
  cmd->add_option("--repeat", o->repeat, "Solve this many times and report the median time (benchmarks)")
      ->check(wholeIn(1, 100000, "a whole number 1..100000"));
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->check(kThreads);
  cmd->add_flag("--json", o->json, "Print the result as JSON");
  return [o]() { return runCoarse(*o); };
}

}  // namespace loopscope::app
