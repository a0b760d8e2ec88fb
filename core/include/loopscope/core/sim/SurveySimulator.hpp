#pragma once
// The deterministic subsea survey simulator: sites, vehicle, navigation, laser, camera and
// loop-closure events, written as a raw survey folder (docs/raw-format.md).
#include <map>
#include <string>
#include <vector>

#include "loopscope/core/base/Progress.hpp"
#include "loopscope/core/raw/RawSurvey.hpp"
#include "loopscope/core/sim/Sensors.hpp"
#include "loopscope/core/sim/Vehicle.hpp"

namespace loopscope::core::sim {

struct SitePlan {
  SiteSpec site;
  SurveyPattern pattern;
  std::map<SceneCategory, int> wantedLoops;  ///< how many loop closures of each category to keep
};

struct SimulationSettings {
  std::string preset;
  std::uint64_t seed = 1;
  VehicleSettings vehicle;
  DvlInsErrorModel navigation;
  raw::LaserSpec laser;
  raw::CameraSpec camera;
  WaterModel water;
  SurfaceRoughness roughness;  ///< micro-geometry seen by the laser (rmsM 0 = smooth mesh)
  /// Laser profiles only within +- this of each loop closure's two times, seconds (0 = the whole
  /// track). Submaps are built from profiles near those times only (BuildSettings::windowS,
  /// default 12 s), so this changes no submap while keeping a dense sensor's log small.
  double laserWindowS = 0.0;
  std::vector<SitePlan> sites;
  double revisitRadiusM = 1.5;     ///< estimated positions this close count as a revisit
  double minRevisitGapS = 40.0;    ///< ...when this far apart in time
  double submapHalfM = 2.5;        ///< half the side of the area a loop closure covers
  double transitS = 900.0;         ///< time between dives (no data)
  bool perturbCalibration = true;  ///< write "calibrated" extrinsics with a small error
  double calibrationErrorDeg = 0.1;
  double calibrationErrorM = 0.005;
};

/// Preset names: "demo", "paper", "tiny" (a single small seabed dive, for tests). Each has
/// versions: "paper" is the latest (v3), "paper-v1" / "paper-v2" earlier ones, kept so earlier
/// results can be reproduced (docs/study.md, "What changed in the simulator and the study", lists what each
/// version changed and why: v2 the paper's laser and surface relief, v3 its GPS-aided navigation).
std::vector<std::string> presetNames();
Result<SimulationSettings> presetSettings(const std::string& name, std::uint64_t seed);
/// Sets one simulation parameter by name (laser.pointsPerLine, laser.lineRateHz,
/// laser.fanAngleDeg, laser.rangeNoiseM, laser.rangeNoisePerM, vehicle.speedMps,
/// vehicle.altitudeM, roughness.rmsM, roughness.wavelengthM, roughness.octaves, laserWindowS);
/// errors list the valid names. Checked by validate().
Status setSimulationParameter(SimulationSettings& settings, const std::string& name, double value);
/// Checks values a user could have set wrongly (rates, ranges, sizes).
Status validate(const SimulationSettings& settings);

/// The true extrinsics of the simulated vehicle.
Eigen::Isometry3d trueBodyLaser();
Eigen::Isometry3d trueBodyCamera();

struct DiveStats {
  std::string section;
  double distanceM = 0.0;
  double finalErrorM = 0.0;   ///< horizontal navigation error at the end of the dive
  double driftPercent = 0.0;  ///< finalErrorM / distanceM * 100
  int candidates = 0;         ///< revisits found on the estimated track
  std::map<SceneCategory, int> kept;
};

struct SimulationSummary {
  double seconds = 0.0;
  std::size_t laserLines = 0;
  std::size_t images = 0;
  std::size_t loopEvents = 0;
  std::vector<DiveStats> dives;
  std::vector<std::string> warnings;  ///< e.g. fewer loop closures of a category than wanted
};

/// Runs the whole simulation and writes `outDir` (which must not exist or be empty). Data is
/// written to `outDir.partial` and renamed at the end, so an interrupted run never leaves a
/// folder that looks complete.
Result<SimulationSummary> simulateSurvey(const SimulationSettings& settings, const std::string& outDir,
                                         const ProgressFn& progress = {}, const CancelToken& cancel = {});

/// The scene category of a place: vertical rays over a (2*halfM)^2 square; structured when at
/// least 7 % of hits are structured, else semi-structured when structured + semi-structured
/// reach 5 %, else unstructured.
SceneCategory classifyPlace(const RayCaster& caster, const Eigen::Vector2d& xy, double halfM, double topZ);

}  // namespace loopscope::core::sim
