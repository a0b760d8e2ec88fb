// `loopscope-batch study DATASET --out DIR [--config study.json] [--jobs N] [--shard K/N] [--force]`:
// the evaluation study (issue 7), resumable, and `merge` to join shard folders. With
// `--slurm N` it writes (and with --submit submits) a Slurm job array instead (SlurmCommand).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "SlurmCommand.hpp"
#include "Validators.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/base/Cores.hpp"
#include "loopscope/core/study/RunState.hpp"
#include "loopscope/core/study/ShardPlan.hpp"
#include "loopscope/core/study/StudyRunner.hpp"

namespace loopscope::app {
namespace {

struct StudyOptions {
  std::string dataset, out, config, shard = "1/1";
  int jobs = 0;
  bool force = false;
  SlurmStudyOptions slurm;  ///< used when slurm.job.shards > 0
};

/// "slurm job 14, array 12 task 2" inside a Slurm job, else empty: recorded in run.json.
std::string schedulerJob() {
  const char* job = std::getenv("SLURM_JOB_ID");
  if (!job) return "";
  std::string s = std::string("slurm job ") + job;
  const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  if (array && task) s += std::string(", array ") + array + " task " + task;
  return s;
}

/// The CPUs Slurm allocated to this task (SLURM_CPUS_PER_TASK), 0 outside a Slurm job: the
/// study's threads stay within them even where the cluster does not bind tasks to CPUs.
int slurmCpus() {
  const char* job = std::getenv("SLURM_JOB_ID");
  const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
  return job && cpus ? std::max(0, std::atoi(cpus)) : 0;
}

int printSummary(const core::study::StudyRunSummary& s, const std::string& out) {
  std::cout << "study: " << s.unitsInShard << " units (loop closures + submaps), " << s.unitsResumed << " resumed, "
            << s.unitsRun << " run, " << s.loadFailures << " failed to load; " << s.wallSeconds << " s\n  results in "
            << out << "\n";
  for (const auto& e : s.errors) std::cerr << "error: " << e << "\n";
  if (s.cancelled) {
    std::cerr << "interrupted: finished units are kept; rerun the same command to resume\n";
    return kExitCancelled;
  }
  return s.complete && s.loadFailures == 0 ? kExitOk : kExitPartial;
}

int runStudyCommand(const StudyOptions& o) {
  core::study::StudyRunOptions options;
  options.datasetDir = o.dataset;
  options.outDir = o.out;
  options.jobs = o.jobs;
  options.force = o.force;
  options.cores = slurmCpus();
  if (!o.config.empty()) {
    auto text = core::readWholeFile(o.config);
    if (!text) return std::cerr << "error: " << text.status().message() << "\n", kExitInputError;
    auto cfg = core::study::StudyConfig::fromJson(*text);
    if (!cfg) return std::cerr << "error: " << o.config << ": " << cfg.status().message() << "\n", kExitInputError;
    options.config = *cfg;
  }
  auto shard = core::study::parseShard(o.shard);
  if (!shard) return std::cerr << "error: " << shard.status().message() << "\n", kExitUsage;
  options.shardIndex = shard->first;
  options.shardCount = shard->second;
  const core::CancelToken cancel = installInterruptHandler();
  // run.json: lets `loopscope-batch status` tell this run's progress, end or death.
  core::study::RunState state;
  state.jobs = o.jobs > 0 ? o.jobs : options.cores > 0 ? options.cores : core::usableCores();
  state.scheduler = schedulerJob();
  core::study::RunHeartbeat heartbeat(o.out, state);
  auto r = core::study::runStudy(options, terminalProgress("study"), cancel);
  if (!r) {
    heartbeat.finish("failed", kExitInputError, r.status().message());
    return std::cerr << "error: " << r.status().message() << "\n", kExitInputError;
  }
  const int rc = printSummary(*r, o.out);
  std::string errors;
  for (const auto& e : r->errors) errors += (errors.empty() ? "" : "; ") + e;
  heartbeat.finish(r->cancelled ? "interrupted" : r->complete ? "done" : "failed", rc, errors);
  return rc;
}

}  // namespace

CommandRunner addStudyCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("study",
                                 "Run (or resume) the evaluation study: every loop closure x detector x "
                                 "descriptor, the full pipeline for one pair, keypoint repeatability");
  auto o = std::make_shared<StudyOptions>();
  auto& job = o->slurm.job;
  job.shards = 0;
  cmd->add_option("dataset", o->dataset, "Dataset folder (or its manifest.json)")->required();
  cmd->add_option("--out", o->out, "Results folder (resumed when it holds the same study)")->required();
  cmd->add_option("--config", o->config, "Study config JSON (docs/study.md); default: all 48 pairs, scaled profile");
  auto* jobs = cmd->add_option("--jobs", o->jobs, "Loop closures in parallel (0 = all cores)")->check(kThreads);
  auto* shard = cmd->add_option("--shard", o->shard, "Run shard K of N (units with index % N == K-1), e.g. 2/4");
  cmd->add_flag("--force", o->force, "Discard results of a different study in --out and start over");
  auto* slurm = cmd->add_option("--slurm", job.shards,
                                "Write a Slurm job array of N shards + a merge job into OUT/slurm instead of "
                                "running (docs/cluster.md)")
                    ->check(kFinitePositive)
                    ->excludes(jobs, shard);
  cmd->add_option("--partition", job.partition, "Slurm partition of the jobs (with --slurm)")->needs(slurm);
  cmd->add_option("--time", job.time, "Slurm time limit per shard, e.g. 2:00:00 (with --slurm)")->needs(slurm);
  cmd->add_option("--cpus", job.cpusPerShard, "CPUs per shard = its --jobs (with --slurm; default 2)")
      ->check(kFinitePositive)
      ->needs(slurm);
  cmd->add_option("--mem", job.mem, "Memory per shard, e.g. 2G (with --slurm; default 1G)")->needs(slurm);
  cmd->add_flag("--submit", o->slurm.submit,
                "Submit with sbatch: the shards that are not done, then the merge job (with --slurm)")
      ->needs(slurm);
  return [o]() {
    if (o->slurm.job.shards == 0) return runStudyCommand(*o);
    SlurmStudyOptions s = o->slurm;
    s.dataset = o->dataset;
    s.out = o->out;
    s.config = o->config;
    s.force = o->force;
    return runSlurmStudy(s);
  };
}

CommandRunner addMergeCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("merge",
                                 "Join the results folders of study shards into one; `merge RESULTS` merges the "
                                 "shards of a `study --slurm` folder into it");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  cmd->add_option("results", *inputs, "Shard results folders, or one `study --slurm` results folder")->required();
  cmd->add_option("--out", *out, "Merged results folder (required unless merging a `study --slurm` folder)");
  cmd->add_flag("--force", *force, "Replace a different study in --out");
  return [inputs, out, force]() {
    const bool sharded = out->empty();
    if (sharded && (inputs->size() != 1 || !std::filesystem::exists(core::study::shardPlanPath(inputs->front())))) {
      std::cerr << "error: merge: --out MERGED is required, unless the one folder given is the --out of "
                   "`study --slurm` (it holds shards/plan.json)\n";
      return int(kExitUsage);
    }
    auto r =
        sharded ? core::study::mergeShardedStudy(inputs->front()) : core::study::mergeStudies(*inputs, *out, *force);
    if (!r) return std::cerr << "error: " << r.status().message() << "\n", int(kExitInputError);
    std::cout << "merged "
              << (sharded ? "the shards of " + inputs->front() : std::to_string(inputs->size()) + " folders") << " ("
              << r->unitsResumed << " parts) into " << (sharded ? inputs->front() : *out)
              << (r->complete ? "" : "; some units are still missing (see summary.json)") << "\n";
    return r->complete ? int(kExitOk) : int(kExitPartial);
  };
}

}  // namespace loopscope::app
