#include "loopscope/core/sim/SurveySimulator.hpp"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "loopscope/core/base/Version.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/raw/NavInterpolator.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"
#include "loopscope/core/sim/Noise.hpp"
#include "sim/LoopFinder.hpp"

namespace loopscope::core::sim {
namespace fs = std::filesystem;

SceneCategory classifyPlace(const RayCaster& caster, const Eigen::Vector2d& xy, double halfM, double topZ) {
  int counts[4] = {0, 0, 0, 0};
  int hits = 0;
  const int n = 41;  // 12 cm spacing over 5 m: a 0.6 m pipe spans ~5 columns
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3f o(static_cast<float>(xy.x() - halfM + 2 * halfM * (i + 0.5) / n),
                              static_cast<float>(xy.y() - halfM + 2 * halfM * (j + 0.5) / n), static_cast<float>(topZ));
      const RayHit h = caster.cast(o, Eigen::Vector3f(0, 0, -1));
      if (!h.hit()) continue;
      ++hits;
      ++counts[static_cast<int>(caster.mesh().labels[static_cast<std::size_t>(h.triangle)])];
    }
  }
  if (hits == 0) return SceneCategory::Unstructured;
  const double s = double(counts[int(SceneCategory::Structured)]) / hits;
  const double m = double(counts[int(SceneCategory::SemiStructured)]) / hits;
  if (s >= 0.07) return SceneCategory::Structured;
  if (s + m >= 0.05) return SceneCategory::SemiStructured;
  return SceneCategory::Unstructured;
}

namespace {

Eigen::Isometry3d perturb(const Eigen::Isometry3d& T, double deg, double metres, std::uint64_t seed) {
  std::mt19937_64 rng(mix64(seed));
  std::normal_distribution<double> n01(0.0, 1.0);
  Vector6d xi;
  for (int k = 0; k < 3; ++k) xi[k] = deg * M_PI / 180.0 * n01(rng);
  for (int k = 3; k < 6; ++k) xi[k] = metres * n01(rng);
  return T * expSE3(xi);
}

struct Writers {
  std::string dir;
  raw::LaserLogWriter laser;
  std::vector<raw::NavSample> nav, truth;
  std::vector<raw::CameraFrame> frames;
  std::vector<raw::LoopEvent> events;
  std::vector<raw::LoopTruth> loopTruth;
};

/// One dive: mesh, trajectory, navigation estimate, laser, camera, revisits.
Status simulateDive(const SimulationSettings& s, const SitePlan& plan, std::size_t diveIndex, double t0,
                    const std::vector<Eigen::Vector3f>& rays, Writers& w, SimulationSummary& summary, double& tEnd,
                    const ProgressFn& progress, double progressBase, double progressSpan, const CancelToken& cancel) {
  const std::string section = sectionName(plan.site.kind);
  auto step = [&](double f, const std::string& what) {
    reportProgress(progress, progressBase + f * progressSpan, section + ": " + what);
  };
  step(0.0, "building the scene");
  const SceneMesh mesh = generateSite(plan.site);
  const RayCaster caster(mesh);
  if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "cancelled");

  const auto waypoints = planSiteSurvey(plan.site, plan.pattern);
  const double depth = plan.site.seabedZ + s.vehicle.altitudeM;
  const auto truth = flyTrack(waypoints, depth, s.vehicle, t0, mix64(s.seed + 17 * diveIndex));
  const auto est = estimateDive(truth, s.navigation, mix64(s.seed + 31 * diveIndex + 5));
  if (truth.size() < 2) return makeError(ErrorCode::Internal, section + ": the planned track is empty");
  tEnd = truth.back().t;
  w.truth.insert(w.truth.end(), truth.begin(), truth.end());
  w.nav.insert(w.nav.end(), est.begin(), est.end());
  const raw::NavInterpolator truthAt(truth, 1.0);

  const std::size_t firstEvent = w.events.size();
  // Loop closures where the estimated track revisits a place; labelled from the truth scene.
  step(0.1, "loop closures");
  const double margin = s.submapHalfM / s.vehicle.speedMps + 2.0;
  auto revisits = findRevisits(est, s.revisitRadiusM, s.minRevisitGapS, margin);
  DiveStats stats;
  stats.section = section;
  stats.candidates = static_cast<int>(revisits.size());
  for (auto& r : revisits) {
    const auto T = truthAt.at(r.tTarget);
    r.category = classifyPlace(caster, T->translation().head<2>(), s.submapHalfM, depth + 1.0);
  }
  for (const auto& [category, wanted] : plan.wantedLoops) {
    std::vector<Revisit> ofKind;
    for (const auto& r : revisits)
      if (r.category == category) ofKind.push_back(r);
    const auto kept = pickSpread(ofKind, wanted);
    stats.kept[category] = static_cast<int>(kept.size());
    if (static_cast<int>(kept.size()) < wanted) {
      summary.warnings.push_back(section + ": " + std::to_string(kept.size()) + " of " + std::to_string(wanted) + " " +
                                 toString(category) + " loop closures found");
    }
    for (const auto& r : kept) {
      raw::LoopEvent ev;
      ev.section = section;
      ev.tTarget = r.tTarget;
      ev.tSource = r.tSource;
      ev.referenceCategory = category;
      w.events.push_back(ev);
      raw::LoopTruth lt;
      lt.T_world_body_target = *truthAt.at(r.tTarget);
      lt.T_world_body_source = *truthAt.at(r.tSource);
      lt.T_target_source = lt.T_world_body_target.inverse() * lt.T_world_body_source;
      w.loopTruth.push_back(lt);
    }
  }
  // Laser profiles, ray cast in parallel, written in time order.
  step(0.2, "laser");
  const Eigen::Isometry3d T_body_laser = trueBodyLaser();
  const auto lineCount = static_cast<std::size_t>(std::floor((tEnd - t0) * s.laser.lineRateHz));
  const std::uint64_t lineBase = summary.laserLines;
  std::vector<raw::LaserLine> lines(lineCount);
  // With a laser window only profiles near this dive's loop closures are cast; each keeps its
  // index in the whole track, so it is the same profile a whole-track log would hold.
  auto wanted = [&](double t) {
    if (!(s.laserWindowS > 0.0)) return true;
    for (std::size_t e = firstEvent; e < w.events.size(); ++e) {
      if (std::abs(t - w.events[e].tTarget) <= s.laserWindowS || std::abs(t - w.events[e].tSource) <= s.laserWindowS)
        return true;
    }
    return false;
  };
  tbb::parallel_for(std::size_t(0), lineCount, [&](std::size_t i) {
    if (cancel.cancelled()) return;
    const double t = t0 + static_cast<double>(i) / s.laser.lineRateHz;
    if (!wanted(t)) return;
    const auto T = truthAt.at(t);
    if (T) lines[i] = scanLaserLine(caster, s.laser, *T * T_body_laser, t, s.seed, lineBase + i, s.roughness);
  });
  if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "cancelled");
  for (const auto& line : lines) {
    if (line.ranges.empty()) continue;
    Status st = w.laser.write(line);
    if (!st) return st;
  }
  summary.laserLines += lines.size();

  // Camera frames.
  step(0.45, "camera");
  const Eigen::Isometry3d T_body_camera = trueBodyCamera();
  const std::size_t frameCount =
      s.camera.rateHz > 0 ? static_cast<std::size_t>(std::floor((tEnd - t0) * s.camera.rateHz)) : 0;
  std::vector<raw::CameraFrame> frames(frameCount);
  std::vector<Status> frameStatus(frameCount);
  const std::size_t frameBase = summary.images;
  tbb::parallel_for(std::size_t(0), frameCount, [&](std::size_t i) {
    if (cancel.cancelled()) return;
    const double t = t0 + (static_cast<double>(i) + 0.5) / s.camera.rateHz;
    const auto T = truthAt.at(t);
    if (!T) return;
    char name[64];
    std::snprintf(name, sizeof(name), "camera/images/%s_%06zu.png", s.camera.id.c_str(), frameBase + i);
    const Image img = renderCameraImage(caster, s.camera, rays, s.water, *T * T_body_camera, s.seed, frameBase + i);
    frameStatus[i] = writePng((fs::path(w.dir) / name).string(), img);
    frames[i] = {t, s.camera.id, name};
  });
  if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "cancelled");
  for (std::size_t i = 0; i < frameCount; ++i) {
    if (!frameStatus[i]) return frameStatus[i];
    if (!frames[i].file.empty()) w.frames.push_back(frames[i]);
  }
  summary.images += frameCount;

  stats.distanceM = distanceTravelled(truth);
  stats.finalErrorM =
      (est.back().T_world_body.translation() - truth.back().T_world_body.translation()).head<2>().norm();
  stats.driftPercent = stats.distanceM > 0 ? 100.0 * stats.finalErrorM / stats.distanceM : 0.0;
  summary.dives.push_back(stats);
  return Status::ok();
}

}  // namespace

Result<SimulationSummary> simulateSurvey(const SimulationSettings& s, const std::string& outDir,
                                         const ProgressFn& progress, const CancelToken& cancel) {
  const auto start = std::chrono::steady_clock::now();
  Status valid = validate(s);
  if (!valid) return valid;
  std::error_code ec;
  if (fs::exists(outDir, ec) && !fs::is_empty(outDir, ec)) {
    return makeError(ErrorCode::InvalidInput, outDir + ": exists and is not empty");
  }
  const std::string partial = outDir + ".partial";
  fs::remove_all(partial, ec);
  fs::create_directories(fs::path(partial) / "laser", ec);
  fs::create_directories(fs::path(partial) / "camera" / "images", ec);
  if (ec) return makeError(ErrorCode::IoError, partial + ": cannot create folder (" + ec.message() + ")");
  auto fail = [&](Status st) {
    fs::remove_all(partial, ec);
    return st;
  };

  Writers w;
  w.dir = partial;
  Status st = w.laser.open((fs::path(partial) / raw::RawPaths::kLaser).string(), s.laser.pointsPerLine);
  if (!st) return fail(st);
  const auto rays = pixelRays(s.camera);
  SimulationSummary summary;
  raw::SurveyMeta meta;
  meta.generator = "loopscope-sim " + version();
  meta.preset = s.preset;
  meta.seed = s.seed;
  if (s.navigation.gnssAidingTauS > 0.0) {
    meta.navigationAidedSigmaM = s.navigation.gnssSigmaM;
    meta.navigationAidedTauS = s.navigation.gnssAidingTauS;
  }
  meta.laser = s.laser;
  meta.cameras = {s.camera};
  meta.T_body_laser = s.perturbCalibration
                          ? perturb(trueBodyLaser(), s.calibrationErrorDeg, s.calibrationErrorM, s.seed + 101)
                          : trueBodyLaser();
  meta.T_body_camera = s.perturbCalibration
                           ? perturb(trueBodyCamera(), s.calibrationErrorDeg, s.calibrationErrorM, s.seed + 103)
                           : trueBodyCamera();
  double t = 0.0;
  for (std::size_t k = 0; k < s.sites.size(); ++k) {
    double tEnd = t;
    const double span = 1.0 / static_cast<double>(s.sites.size());
    st = simulateDive(s, s.sites[k], k, t, rays, w, summary, tEnd, progress, k * span, span, cancel);
    if (!st) return fail(st);
    meta.sections.push_back({sectionName(s.sites[k].site.kind), t, tEnd});
    t = std::ceil(tEnd + s.transitS);
  }
  st = w.laser.close();
  if (!st) return fail(st);
  for (std::size_t i = 0; i < w.events.size(); ++i) {
    char id[32];
    std::snprintf(id, sizeof(id), "lc%03zu", i);
    w.events[i].id = id;
    w.loopTruth[i].id = id;
  }
  summary.loopEvents = w.events.size();

  raw::SurveyTruth truth;
  truth.T_body_laser = trueBodyLaser();
  truth.T_body_camera = trueBodyCamera();
  truth.trajectory = w.truth;
  truth.loops = w.loopTruth;
  std::string drift = "{\"dives\": [";
  for (std::size_t i = 0; i < summary.dives.size(); ++i) {
    const auto& d = summary.dives[i];
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "%s{\"section\": \"%s\", \"distance_m\": %.3f, \"final_error_m\": %.4f, \"drift_percent\": %.4f}",
                  i ? ", " : "", d.section.c_str(), d.distanceM, d.finalErrorM, d.driftPercent);
    drift += buf;
  }
  {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "], \"simulation\": {\"preset\": \"%s\", \"roughness_rms_m\": %.4f, \"roughness_wavelength_m\": "
                  "%.4f, \"roughness_octaves\": %d, \"laser_window_s\": %.2f}}",
                  s.preset.c_str(), s.roughness.rmsM, s.roughness.wavelengthM, s.roughness.octaves, s.laserWindowS);
    truth.extraJson = drift + buf;
  }
  for (Status s2 : {raw::writeSurveyMeta(partial, meta),
                    raw::writeNavigation((fs::path(partial) / raw::RawPaths::kNavigation).string(), w.nav),
                    raw::writeFrames((fs::path(partial) / raw::RawPaths::kFrames).string(), w.frames),
                    raw::writeEvents((fs::path(partial) / raw::RawPaths::kEvents).string(), w.events),
                    raw::writeTruth(partial, truth)}) {
    if (!s2) return fail(s2);
  }
  fs::remove(outDir, ec);  // an empty folder may be in the way
  fs::rename(partial, outDir, ec);
  if (ec)
    return fail(
        makeError(ErrorCode::IoError, outDir + ": cannot move the finished survey into place (" + ec.message() + ")"));
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reportProgress(progress, 1.0, "done");
  return summary;
}

}  // namespace loopscope::core::sim
