#include "loopscope/core/study/StudyRunner.hpp"

#include <tbb/parallel_for.h>
#ifdef _OPENMP
#include <omp.h>
#endif
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>

#include "base/JsonUtil.hpp"
#include "base/OmpThreads.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/base/Cores.hpp"
#include "loopscope/core/base/FileLock.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/dataset/DatasetEditor.hpp"
#include "study/StudyOutputs.hpp"
#include "study/StudyUnits.hpp"

namespace loopscope::core::study {

using nlohmann::json;
namespace fs = std::filesystem;

Result<std::pair<int, int>> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0, b = 0;
      const int k = std::stoi(text.substr(0, slash), &a);
      const int n = std::stoi(text.substr(slash + 1), &b);
      if (a == slash && b == text.size() - slash - 1 && n >= 1 && k >= 1 && k <= n) return std::make_pair(k, n);
    }
  } catch (const std::exception&) {
  }
  return makeError(ErrorCode::InvalidInput, "--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. 2/4");
}

namespace {

double ms(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

struct Unit {
  std::string kind;  ///< "lc" or "submap"
  std::size_t index = 0;
  std::string id;
};

/// Mean resolution over the dataset's submaps (those that load), for the scaled profile.
double measureResolution(const Dataset& ds) {
  double sum = 0.0;
  int n = 0;
  for (const auto& s : ds.manifest().submaps) {
    auto c = ds.loadSubmap(s.id);
    if (!c) continue;
    sum += estimateResolution(*c, 2000);
    ++n;
  }
  return n ? sum / n : 0.0;
}

/// One writer per results folder: two studies (or a study and a merge) in one folder would each
/// assemble the tables from a half-written set of parts.
Result<FileLock> lockResults(const std::string& outDir) {
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec) return makeError(ErrorCode::IoError, "cannot create " + outDir + ": " + ec.message());
  auto lock = FileLock::acquire(outDir, "results folder " + outDir);
  // Ours alone now: what a killed run was writing is litter, never taken as a result.
  if (lock) removeStaleTempFiles(outDir, true);
  return lock;
}

Status prepareOutDir(const std::string& outDir, const json& stamp, bool force) {
  const fs::path stampPath = fs::path(outDir) / study::kStampName;
  if (fs::exists(stampPath)) {
    auto text = readWholeFile(stampPath.string());
    json old;
    try {
      old = json::parse(text ? *text : std::string("null"));
    } catch (const std::exception&) {
    }
    if (!study::sameStudy(old, stamp)) {
      if (!force) {
        return makeError(ErrorCode::InvalidInput,
                         "results folder " + outDir + " holds a different study (" +
                             study::stampDifference(old, stamp) +
                             "); refusing to resume. Use --force to start over, or another --out");
      }
      study::clearResults(outDir);
    }
  } else if (force) {
    study::clearResults(outDir);
  }
  std::error_code ec;
  fs::create_directories(fs::path(outDir) / "parts", ec);
  if (ec) return makeError(ErrorCode::IoError, "cannot create " + outDir + "/parts: " + ec.message());
  return writeFileAtomically(stampPath.string(), stamp.dump(2) + "\n");
}

}  // namespace

Result<StudyRunSummary> runStudy(const StudyRunOptions& o, const ProgressFn& progress, const CancelToken& cancel) {
  const auto start = std::chrono::steady_clock::now();
  if (o.shardCount < 1 || o.shardIndex < 1 || o.shardIndex > o.shardCount) {
    return makeError(ErrorCode::InvalidInput, "shard " + std::to_string(o.shardIndex) + "/" +
                                                  std::to_string(o.shardCount) + ": expected 1 <= K <= N");
  }
  auto ds = Dataset::open(o.datasetDir);
  if (!ds) return ds.status();
  auto checksum = ds->checksum();
  if (!checksum) return checksum.status();
  const auto& m = ds->manifest();
  const StudyConfig& cfg = o.config;

  std::vector<std::string> submaps = cfg.repeatability.submaps;
  if (submaps.empty())
    for (const auto& s : m.submaps) submaps.push_back(s.id);
  for (const auto& s : submaps) {
    if (!m.findSubmap(s))
      return makeError(ErrorCode::InvalidInput, "study config: repeatability submap '" + s + "' is not in the dataset");
  }
  if (!cfg.repeatability.enabled) submaps.clear();

  study::UnitContext ctx;
  ctx.dataset = &*ds;
  ctx.config = cfg;
  const double resolution = cfg.resolutionM > 0.0 ? cfg.resolutionM : measureResolution(*ds);
  if (!cfg.featureSettingsJson.empty()) {
    auto fsj = FeatureSettings::fromJson(cfg.featureSettingsJson);
    if (!fsj) return fsj.status();
    ctx.features = *fsj;
  } else {
    auto profile = featureProfileFromString(cfg.profile);
    if (!profile) return profile.status();
    if (*profile == FeatureProfile::Scaled && !(resolution > 0.0)) {
      return makeError(ErrorCode::InvalidInput,
                       "dataset " + o.datasetDir + ": cannot measure a resolution for the scaled profile");
    }
    ctx.features = FeatureSettings::forProfile(*profile, resolution);
  }

  ctx.resolutionM = resolution;
  json stamp = study::makeStamp(cfg, m, *checksum, o.shardIndex, o.shardCount, submaps);
  stamp["resolutionM"] = resolution;
  {
    // The alignment settings in effect (automatic values resolved), for the summary.
    const PipelineSettings ps = study::studyPipelineSettings(ctx, cfg.pipelineDetector, cfg.pipelineDescriptor);
    stamp["alignment"] = {{"coarseMethod", toString(ps.coarse.method)},
                          {"coarseNoiseBoundM", ps.coarse.noiseBoundM},
                          {"coarseMinInliers", ps.success.minInliers},
                          {"successCriterion", ps.success.describe()},
                          {"fineMethod", toString(ps.fine.method)},
                          {"fineMaxIterations", ps.fine.maxIterations},
                          {"fineMaxCorrespondenceDistanceM", ps.fine.maxCorrespondenceDistanceM},
                          {"consistencyCellM", ps.consistency.cellSizeM}};
  }
  stamp["featureSettings"] = json::parse(ctx.features.toJson());
  stamp["dataset"]["dir"] = fs::absolute(o.datasetDir).string();
  if (const Eigen::Vector3d off = datasetOriginOffset(m); !off.isZero())
    stamp["dataset"]["originOffsetM"] = {off.x(), off.y(), off.z()};  // survey coordinates (docs/import.md)
  auto resultsLock = lockResults(o.outDir);
  if (!resultsLock) return resultsLock.status();
  if (Status st = prepareOutDir(o.outDir, stamp, o.force); !st) return st;

  const int hw = o.cores > 0 ? o.cores : usableCores();  // a Slurm job's CPUs, not the whole node's
  const int jobs = o.jobs > 0 ? o.jobs : hw;
  ctx.features.threads = std::max(1, hw / jobs);  // outputs do not depend on the thread count

  std::vector<Unit> todo;
  StudyRunSummary summary;
  auto consider = [&](const std::string& kind, std::size_t i, const std::string& id) {
    if (static_cast<int>(i % static_cast<std::size_t>(o.shardCount)) != o.shardIndex - 1) return;
    ++summary.unitsInShard;
    if (study::partExists(o.outDir, kind, i, id))
      ++summary.unitsResumed;
    else
      todo.push_back({kind, i, id});
  };
  for (std::size_t i = 0; i < m.loopClosures.size(); ++i) consider("lc", i, m.loopClosures[i].id);
  for (std::size_t i = 0; i < submaps.size(); ++i) consider("submap", i, submaps[i]);

  std::mutex mutex;
  std::size_t done = summary.unitsResumed;
  std::vector<std::string> errors;
  std::atomic<std::size_t> run{0}, loadFailures{0};
  std::vector<double> partial(todo.size(), 0.0);  // progress within running units
  double partialSum = 0.0;
  auto stepOf = [&](std::size_t k, const Unit& u) {
    return [&, k, u](double f) {
      std::lock_guard<std::mutex> lock(mutex);
      partialSum += f - partial[k];
      partial[k] = f;
      reportProgress(
          progress, (double(run.load()) + partialSum) / double(todo.size()),
          std::to_string(done) + "/" + std::to_string(summary.unitsInShard) + " done, running " + u.kind + " " + u.id);
    };
  };
  // The fraction is of this run's work, so the ETA holds when resuming.
  reportProgress(progress, todo.empty() ? 1.0 : 0.0,
                 std::to_string(done) + "/" + std::to_string(summary.unitsInShard) + " done");
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, todo.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
#ifdef _OPENMP
          // The OpenMP loops (ICP, consistency error) of this job get its share of the cores, not
          // all of them: --jobs N already keeps every core busy.
          omp_set_num_threads(static_cast<int>(ompThreads(ctx.features.threads)));
#endif
          for (std::size_t k = r.begin(); k != r.end(); ++k) {
            if (cancel.cancelled()) return;
            const Unit& u = todo[k];
            const auto unitStart = std::chrono::steady_clock::now();
            auto part = u.kind == "lc" ? study::evaluateLoopClosure(ctx, u.index, cancel, stepOf(k, u))
                                       : study::evaluateSubmap(ctx, u.index, u.id, cancel);
            // The unit's wall time, for `loopscope-batch status` ETAs (not part of any table).
            if (part) (*part)["wallMs"] = ms(std::chrono::steady_clock::now() - unitStart);
            std::lock_guard<std::mutex> lock(mutex);
            partialSum -= partial[k];
            partial[k] = 0.0;
            if (!part) {
              if (part.status().code() != ErrorCode::Cancelled)
                errors.push_back(u.kind + " " + u.id + ": " + part.status().message());
              continue;
            }
            if (Status st = study::writePart(o.outDir, u.kind, u.index, u.id, *part); !st) {
              errors.push_back(st.message());
              continue;
            }
            ++run;
            if ((*part)["status"] == "load_failed") ++loadFailures;
            ++done;
            reportProgress(progress, double(run.load()) / double(todo.size()),
                           std::to_string(done) + "/" + std::to_string(summary.unitsInShard) + " done, last " + u.kind +
                               " " + u.id);
          }
        },
        tbb::simple_partitioner());
  });
  summary.unitsRun = run;
  summary.loadFailures = loadFailures;
  summary.errors = errors;
  summary.cancelled = cancel.cancelled();
  summary.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double earlier = 0.0;  // wall time of the runs this one resumed
  if (summary.unitsResumed > 0) {
    if (auto prev = readWholeFile((fs::path(o.outDir) / "summary.json").string())) {
      try {
        earlier = json::parse(*prev).value("wallSecondsAllRuns", 0.0);
      } catch (const std::exception&) {
      }
    }
  }
  auto assembled = study::assembleOutputs(o.outDir, summary.wallSeconds, jobs, earlier + summary.wallSeconds);
  if (!assembled) return assembled.status();
  summary.complete = *assembled && errors.empty();
  return summary;
}

Result<StudyRunSummary> mergeStudies(const std::vector<std::string>& shardDirs, const std::string& outDir, bool force) {
  if (shardDirs.empty()) return makeError(ErrorCode::InvalidInput, "merge: no results folders given");
  json first;
  double wall = 0.0;
  for (const auto& dir : shardDirs) {
    auto text = readWholeFile((fs::path(dir) / study::kStampName).string());
    if (!text)
      return makeError(ErrorCode::NotFound,
                       "merge: " + dir + " is not a study results folder (no " + study::kStampName + ")");
    const std::string stampPath = (fs::path(dir) / study::kStampName).string();
    if (Status st = json_util::checkJsonDepth(*text, stampPath); !st) return st;
    const json stamp = json::parse(*text, nullptr, false);
    if (stamp.is_discarded()) return makeError(ErrorCode::InvalidInput, "merge: " + stampPath + ": not valid JSON");
    // Checked before anything is written: a foreign or hand-edited stamp is an error naming it.
    if (Status st = study::checkStamp(stamp, stampPath); !st) return makeError(st.code(), "merge: " + st.message());
    if (first.is_null())
      first = stamp;
    else if (stamp["config"] != first["config"] ||
             stamp.value("dataset", json::object()).value("checksum", json()) !=
                 first.value("dataset", json::object()).value("checksum", json())) {
      return makeError(ErrorCode::InvalidInput, "merge: " + dir + " is from a different study than " + shardDirs[0] +
                                                    " (" + study::stampDifference(first, stamp) + ")");
    }
    if (auto s = readWholeFile((fs::path(dir) / "summary.json").string())) {
      try {
        wall += json::parse(*s).value("wallSecondsAllRuns", 0.0);
      } catch (const std::exception&) {
      }
    }
  }
  json stamp = first;
  stamp["shard"] = "1/1";
  stamp["mergedFrom"] = shardDirs;
  auto resultsLock = lockResults(outDir);
  if (!resultsLock) return resultsLock.status();
  if (Status st = prepareOutDir(outDir, stamp, force); !st) return st;
  StudyRunSummary summary;
  for (const auto& dir : shardDirs) {
    for (const auto& e : fs::directory_iterator(fs::path(dir) / "parts")) {
      if (e.path().extension() != ".json") continue;
      const fs::path to = fs::path(outDir) / "parts" / e.path().filename();
      if (fs::exists(to)) continue;
      auto text = readWholeFile(e.path().string());
      if (!text) return text.status();
      if (Status st = writeFileAtomically(to.string(), *text); !st) return st;
      ++summary.unitsResumed;
    }
  }
  summary.wallSeconds = wall;
  auto complete = study::assembleOutputs(outDir, wall, 0, wall);
  if (!complete) return complete.status();
  summary.complete = *complete;
  return summary;
}

}  // namespace loopscope::core::study
