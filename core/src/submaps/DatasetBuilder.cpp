#include "loopscope/core/submaps/DatasetBuilder.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>

#include "loopscope/core/base/FileLock.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "loopscope/core/raw/LaserLog.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"

namespace loopscope::core::submaps {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Inputs {
  std::string dir;
  raw::SurveyMeta meta;
  std::unique_ptr<raw::NavInterpolator> nav;
  std::vector<raw::CameraFrame> frames;
  std::vector<raw::LoopEvent> events;
  std::optional<raw::SurveyTruth> truth;
  std::unique_ptr<raw::NavInterpolator> truthNav;
};

Result<Inputs> loadInputs(const std::string& rawDir, const BuildSettings& s) {
  Inputs in;
  in.dir = rawDir;
  auto meta = raw::readSurveyMeta(rawDir);
  if (!meta) return meta.status();
  in.meta = std::move(meta).value();
  auto truth = raw::readTruth(rawDir);
  if (truth) {
    in.truth = std::move(truth).value();
    in.truthNav = std::make_unique<raw::NavInterpolator>(in.truth->trajectory);
  } else if (truth.status().code() != ErrorCode::NotFound) {
    return truth.status();
  }
  if (s.navigation == NavigationSource::Truth) {
    if (!in.truth)
      return makeError(ErrorCode::InvalidInput, rawDir + ": --navigation truth needs truth/ (simulated data)");
    in.nav = std::make_unique<raw::NavInterpolator>(in.truth->trajectory);
  } else {
    auto nav = raw::readNavigation((fs::path(rawDir) / raw::RawPaths::kNavigation).string());
    if (!nav) return nav.status();
    in.nav = std::make_unique<raw::NavInterpolator>(std::move(nav).value());
  }
  if (s.colorize) {
    auto frames = raw::readFrames((fs::path(rawDir) / raw::RawPaths::kFrames).string());
    if (!frames) return frames.status();
    in.frames = std::move(frames).value();
  }
  auto events = raw::readEvents((fs::path(rawDir) / raw::RawPaths::kEvents).string());
  if (!events) return events.status();
  in.events = std::move(events).value();
  raw::LaserLogReader laser;
  const std::string laserPath = (fs::path(rawDir) / raw::RawPaths::kLaser).string();
  if (Status st = laser.open(laserPath); !st) return st;
  if (laser.pointsPerLine() != in.meta.laser.pointsPerLine)
    return makeError(ErrorCode::InvalidInput, laserPath + ": lines of " + std::to_string(laser.pointsPerLine()) +
                                                  " points, but survey.json says points_per_line " +
                                                  std::to_string(in.meta.laser.pointsPerLine) + "; fix one of them");
  for (const auto& f : in.frames) {
    const auto known = [&](const raw::CameraSpec& c) { return c.id == f.cameraId; };
    if (std::none_of(in.meta.cameras.begin(), in.meta.cameras.end(), known))
      return makeError(ErrorCode::InvalidInput, (fs::path(rawDir) / raw::RawPaths::kFrames).string() +
                                                    ": the frame at t = " + std::to_string(f.t) + " s names camera '" +
                                                    f.cameraId + "', which survey.json does not list");
  }
  return in;
}

/// Extrinsics to use: calibrated normally, true ones when validating against truth.
Eigen::Isometry3d bodyLaser(const Inputs& in, const BuildSettings& s) {
  return s.navigation == NavigationSource::Truth ? in.truth->T_body_laser : in.meta.T_body_laser;
}
Eigen::Isometry3d bodyCamera(const Inputs& in, const BuildSettings& s) {
  return s.navigation == NavigationSource::Truth ? in.truth->T_body_camera : in.meta.T_body_camera;
}

Status colorizeSubmap(Cloud& cloud, const Inputs& in, const BuildSettings& s, double tTau, std::size_t& colored,
                      std::size_t& uncolored) {
  const Eigen::Isometry3d T_tau_world = in.nav->at(tTau)->inverse();
  std::vector<Image> images;
  std::vector<ColorView> views;
  images.reserve(in.frames.size());
  for (const auto& f : in.frames) {
    if (std::abs(f.t - tTau) > s.windowS) continue;
    auto cam =
        std::find_if(in.meta.cameras.begin(), in.meta.cameras.end(), [&](const auto& c) { return c.id == f.cameraId; });
    if (cam == in.meta.cameras.end()) {
      return makeError(ErrorCode::InvalidInput, "camera frame at t = " + std::to_string(f.t) + " s names camera '" +
                                                    f.cameraId + "', which survey.json does not list");
    }
    const auto T_world_f = in.nav->at(f.t);
    if (!T_world_f) continue;
    auto img = readPng((fs::path(in.dir) / f.file).string());
    if (!img) return img.status();
    levelImage(*img, s.color.levelling);
    images.push_back(std::move(img).value());
    views.push_back({nullptr, *cam, T_tau_world * *T_world_f * bodyCamera(in, s)});
  }
  for (std::size_t i = 0; i < views.size(); ++i) views[i].image = &images[i];
  const auto stats = colorize(cloud, views, s.color);
  colored = stats.colored;
  uncolored = stats.uncolored;
  return Status::ok();
}

Result<Cloud> makeSubmap(const Inputs& in, const BuildSettings& s, double tTau, LoopOutcome& out) {
  raw::LaserLogReader laser;  // one reader per task: readers are not shared across threads
  Status st = laser.open((fs::path(in.dir) / raw::RawPaths::kLaser).string());
  if (!st) return st;
  const auto t0 = Clock::now();
  RegistrationStats stats;
  auto points = registerSubmap(laser, in.meta.laser, *in.nav, bodyLaser(in, s), tTau, s, &stats);
  if (!points) return points.status();
  out.rawPoints += stats.rawPoints;
  auto cloud = voxelDownsample(*points, s.voxelM);
  if (!cloud) return cloud.status();
  st = estimateNormals(*cloud, s.normalRadiusM, Eigen::Vector3f(0.f, 0.f, 100.f));
  if (!st) return st;
  out.registrationS += since(t0);
  if (s.colorize) {
    const auto t1 = Clock::now();
    std::size_t colored = 0, uncolored = 0;
    st = colorizeSubmap(*cloud, in, s, tTau, colored, uncolored);
    if (!st) return st;
    out.coloredPoints += colored;
    out.uncoloredPoints += uncolored;
    out.colorS += since(t1);
  }
  return cloud;
}

}  // namespace

Result<BuildSummary> buildDataset(const std::string& rawDir, const std::string& outDir, const BuildSettings& s,
                                  const ProgressFn& progress, const CancelToken& cancel) {
  const auto start = Clock::now();
  if (!(s.voxelM > 0) || !(s.submapSizeM > 0) || !(s.windowS > 0) || !std::isfinite(s.voxelM) ||
      !std::isfinite(s.submapSizeM) || !std::isfinite(s.windowS)) {
    return makeError(ErrorCode::InvalidInput, "build settings: voxel, submap size and window must be positive numbers");
  }
  if (!std::isfinite(s.color.hprRadiusFactor))
    return makeError(ErrorCode::InvalidInput, "build settings: the hidden point removal radius must be a number");
  if (s.jobs < 0) return makeError(ErrorCode::InvalidInput, "build settings: jobs must be >= 0 (0 = all cores)");
  std::error_code ec;
  // One build per output folder: a second one would delete and rewrite the first's DIR.partial.
  const fs::path outPath = fs::absolute(outDir, ec);
  fs::create_directories(outPath.parent_path(), ec);
  auto buildLock = FileLock::acquire(datasetLockPath(outPath.string()), "dataset folder " + outDir);
  if (!buildLock) return buildLock.status();
  auto inputs = loadInputs(rawDir, s);
  if (!inputs) return inputs.status();
  const Inputs& in = *inputs;
  if (fs::exists(outDir, ec) && !(fs::is_directory(outDir, ec) && fs::is_empty(outDir, ec)))
    return makeError(ErrorCode::InvalidInput, outDir + ": exists and is not empty; choose a new folder or remove it");
  // Everything is written into DIR.partial and renamed at the end: a build that is killed or runs out of space
  // leaves no folder that looks like a dataset, and the same command run again starts over.
  const std::string partial = outDir + ".partial";
  fs::remove_all(partial, ec);
  ec.clear();
  fs::create_directories(fs::path(partial) / "submaps", ec);
  if (ec) return makeError(ErrorCode::IoError, partial + ": cannot create folder (" + ec.message() + ")");

  const std::size_t n = in.events.size();
  std::vector<LoopOutcome> outcomes(n);
  std::vector<SubmapEntry> entries(2 * n);
  std::vector<LoopClosure> loops(n);
  std::mutex progressMutex;
  std::size_t done = 0;
  Status writeError = Status::ok();
  tbb::task_arena arena(s.jobs > 0 ? s.jobs : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      const auto& ev = in.events[i];
      LoopOutcome& out = outcomes[i];
      out.id = ev.id;
      if (cancel.cancelled()) {
        out.message = "cancelled";
        return;
      }
      auto target = makeSubmap(in, s, ev.tTarget, out);
      auto source = target ? makeSubmap(in, s, ev.tSource, out) : Result<Cloud>(target.status());
      if (!target || !source) {
        out.message = (target ? source : target).status().message();
      } else {
        const std::string tFile = "submaps/" + ev.id + "_target.pcd", sFile = "submaps/" + ev.id + "_source.pcd";
        Status st = saveCloudPcd((fs::path(partial) / tFile).string(), *target);
        if (st) st = saveCloudPcd((fs::path(partial) / sFile).string(), *source);
        if (!st) {
          out.message = st.message();
          std::lock_guard<std::mutex> lock(progressMutex);
          if (writeError.isOk()) writeError = st;  // a disk that is full or gone ends the build
        } else {
          out.ok = true;
          out.targetPoints = target->size();
          out.sourcePoints = source->size();
          const Eigen::Isometry3d T_world_body_target = *in.nav->at(ev.tTarget),
                                  T_world_body_source = *in.nav->at(ev.tSource);
          char frame[64];
          std::snprintf(frame, sizeof(frame), "body@t=%.2f", ev.tTarget);
          entries[2 * i] = {ev.id + "_target", tFile, frame, ev.tTarget, T_world_body_target, std::nullopt, "{}"};
          std::snprintf(frame, sizeof(frame), "body@t=%.2f", ev.tSource);
          entries[2 * i + 1] = {ev.id + "_source", sFile, frame, ev.tSource, T_world_body_source, std::nullopt, "{}"};
          if (in.truthNav) {
            entries[2 * i].T_world_submap_true = in.truthNav->at(ev.tTarget);
            entries[2 * i + 1].T_world_submap_true = in.truthNav->at(ev.tSource);
          }
          LoopClosure& lc = loops[i];
          lc.id = ev.id;
          lc.section = ev.section;
          lc.sourceSubmap = ev.id + "_source";
          lc.targetSubmap = ev.id + "_target";
          lc.T_target_source_prior = T_world_body_target.inverse() * T_world_body_source;
          lc.referenceCategory = ev.referenceCategory;
          if (in.truth) {
            for (const auto& lt : in.truth->loops) {
              if (lt.id == ev.id) lc.T_target_source_true = lt.T_target_source;
            }
          }
        }
      }
      std::lock_guard<std::mutex> lock(progressMutex);
      ++done;
      reportProgress(progress, double(done) / double(n),
                     ev.id + (out.ok ? ": " + std::to_string(out.targetPoints) + " + " +
                                           std::to_string(out.sourcePoints) + " points"
                                     : ": FAILED: " + out.message));
    });
  });
  if (cancel.cancelled() || !writeError) {
    fs::remove_all(partial, ec);
    if (!writeError) return writeError;
    return makeError(ErrorCode::Cancelled, "cancelled");
  }

  Dataset ds = Dataset::create(partial, in.meta.preset.empty() ? fs::path(rawDir).filename().string()
                                                               : "simulated survey (" + in.meta.preset + ")");
  if (in.meta.navigationAidedSigmaM > 0.0)
    setNavigationAiding(ds.manifest(), in.meta.navigationAidedSigmaM, in.meta.navigationAidedTauS);
  BuildSummary summary;
  for (std::size_t i = 0; i < n; ++i) {
    if (outcomes[i].ok) {
      ds.manifest().submaps.push_back(entries[2 * i]);
      ds.manifest().submaps.push_back(entries[2 * i + 1]);
      ds.manifest().loopClosures.push_back(loops[i]);
      ++summary.built;
    } else {
      ++summary.failed;
    }
  }
  Status st = ds.save();
  if (!st) {
    fs::remove_all(partial, ec);
    return st;
  }
  if (fs::exists(outDir, ec)) fs::remove(outDir, ec);  // an empty folder (checked above)
  ec.clear();
  fs::rename(partial, outDir, ec);
  if (ec)
    return makeError(ErrorCode::IoError, "cannot rename " + partial + " to " + outDir + " (" + ec.message() +
                                             "); the dataset is complete there");
  summary.loops = std::move(outcomes);
  summary.seconds = since(start);
  return summary;
}

}  // namespace loopscope::core::submaps
