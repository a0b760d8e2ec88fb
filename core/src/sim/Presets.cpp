#include <algorithm>
#include <cmath>

#include "loopscope/core/sim/SurveySimulator.hpp"

namespace loopscope::core::sim {
namespace {
using C = SceneCategory;

SitePlan site(SiteKind kind, float cx, float half, std::uint64_t seed, SurveyPattern pattern,
              std::map<SceneCategory, int> wanted) {
  SitePlan p;
  p.site.kind = kind;
  p.site.center = Eigen::Vector2f(cx, 0.f);
  // The terrain must reach past the turns and the camera footprint at the track's ends.
  p.site.halfExtent = std::max(half, 0.5f * pattern.lineLengthM + pattern.runInM + 12.f);
  p.site.seed = seed;
  p.pattern = pattern;
  p.wantedLoops = std::move(wanted);
  return p;
}

SurveyPattern pattern(int lawn, int cross, float spacing, float length, int diagonals, float loop = 0.f) {
  SurveyPattern p;
  p.lawnLines = lawn;
  p.crossLines = cross;
  p.spacingM = spacing;
  p.lineLengthM = length;
  p.diagonals = diagonals;
  p.loopRadiusM = loop;
  return p;
}
}  // namespace

std::vector<std::string> presetNames() {
  return {"demo", "paper", "tiny"};
}

namespace {
constexpr int kLatestVersion = 3;
constexpr int kDefaultVersion = kLatestVersion;  ///< what a preset name without "-vN" means

/// Version 2 (docs/study.md, "What changed in the simulator and the study"): the seed paper's laser and
/// micro-geometry the mesh cannot hold. Each value from a published figure or the physics:
void applyVersion2(SimulationSettings& s) {
  // Voyis Insight Pro (formerly 2G Robotics ULS-500 PRO): up to 75 profiles per second of 2048
  // points each (QPS Qinsy driver manual, "Laser scanning 2G Robotics ULS-500 PRO 2.0"). Its
  // fan angle and range accuracy were not found published; the generic 60 deg fan and range
  // noise stay.
  s.laser.model = "Voyis Insight Pro (2G Robotics ULS-500 PRO): 2048 points/profile, 75 profiles/s";
  s.laser.pointsPerLine = 2048;
  s.laser.lineRateHz = 75.0;
  // Relief at 2.5-20 cm with 1 cm RMS: sand ripples, rock texture, mussel-covered timber.
  s.roughness.rmsM = 0.01;
  s.roughness.wavelengthM = 0.2;
  s.roughness.octaves = 4;
  // Only profiles a submap can use: 15 s > the builder's 12 s window. At 153,600 points/s a
  // whole-track log of the paper survey would hold about 1e9 points.
  s.laserWindowS = 15.0;
}

/// Version 3: the seed paper's navigation. Its reference poses are the "GPS-aided DVL-INS"
/// (SPRINT-Nav 500) of a survey run from the surface in Colpoy's Bay, so the horizontal error is
/// bounded by the GNSS fixes instead of growing with distance travelled. GNSS errors are
/// correlated over minutes (multipath, atmosphere): a Gauss-Markov process of 120 s; its 0.3 m
/// per axis is the surface fix the dead-reckoning model already starts each dive from.
void applyVersion3(SimulationSettings& s) {
  s.navigation.gnssAidingTauS = 120.0;
}
}  // namespace

Result<SimulationSettings> presetSettings(const std::string& fullName, std::uint64_t seed) {
  SimulationSettings s;
  s.preset = fullName;
  std::string name = fullName;
  int version = kDefaultVersion;
  if (const auto dash = fullName.rfind("-v"); dash != std::string::npos) {
    const std::string v = fullName.substr(dash + 2);
    if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || std::stoi(v) < 1 ||
        std::stoi(v) > kLatestVersion) {
      return makeError(ErrorCode::InvalidInput, "preset '" + fullName + "': versions are v1 .. v" +
                                                    std::to_string(kLatestVersion) + " (e.g. paper-v1)");
    }
    version = std::stoi(v);
    name = fullName.substr(0, dash);
  }
  s.seed = seed;
  auto siteSeed = [&](std::uint64_t k) { return seed * 1000003ULL + k; };
  if (name == "demo") {
    // About 12 loop closures over all four sections and all three categories.
    s.sites = {site(SiteKind::Seabed, 0.f, 24.f, siteSeed(1), pattern(2, 2, 6.f, 30.f, 0), {{C::Unstructured, 2}}),
               site(SiteKind::Pipeline, 150.f, 24.f, siteSeed(2), pattern(3, 4, 6.f, 30.f, 0),
                    {{C::Structured, 2}, {C::SemiStructured, 1}}),
               site(SiteKind::ShipwreckA, 300.f, 26.f, siteSeed(3), pattern(3, 3, 6.f, 32.f, 1),
                    {{C::Structured, 1}, {C::SemiStructured, 1}, {C::Unstructured, 1}}),
               site(SiteKind::ShipwreckB, 450.f, 32.f, siteSeed(4), pattern(4, 4, 7.f, 44.f, 1),
                    {{C::Structured, 1}, {C::SemiStructured, 1}, {C::Unstructured, 2}})};
  } else if (name == "paper") {
    // The field study's 118 loop closures: Shipwreck A 9/6/6, Shipwreck B 13/16/54,
    // Pipeline 6/2/0, Seabed 0/0/6 (structured / semi-structured / unstructured).
    s.sites = {site(SiteKind::Seabed, 0.f, 24.f, siteSeed(1), pattern(3, 3, 6.f, 30.f, 0), {{C::Unstructured, 6}}),
               site(SiteKind::Pipeline, 150.f, 28.f, siteSeed(2), pattern(3, 7, 5.f, 40.f, 0),
                    {{C::Structured, 6}, {C::SemiStructured, 2}}),
               site(SiteKind::ShipwreckA, 300.f, 30.f, siteSeed(3), pattern(7, 7, 4.f, 36.f, 2, 9.f),
                    {{C::Structured, 9}, {C::SemiStructured, 6}, {C::Unstructured, 6}}),
               site(SiteKind::ShipwreckB, 500.f, 50.f, siteSeed(4), pattern(13, 13, 6.f, 80.f, 2, 14.f),
                    {{C::Structured, 13}, {C::SemiStructured, 16}, {C::Unstructured, 54}})};
  } else if (name == "tiny") {
    s.sites = {site(SiteKind::Seabed, 0.f, 12.f, siteSeed(1), pattern(1, 1, 6.f, 14.f, 0), {{C::Unstructured, 1}})};
    s.camera.rateHz = 0.5;
  } else {
    std::string list;
    for (const auto& n : presetNames()) list += (list.empty() ? "" : ", ") + n;
    return makeError(ErrorCode::InvalidInput, "unknown preset '" + name + "' (valid: " + list + ")");
  }
  if (version >= 2) applyVersion2(s);
  if (version >= 3) applyVersion3(s);
  return s;
}

Status setSimulationParameter(SimulationSettings& s, const std::string& name, double v) {
  const std::pair<const char*, double*> doubles[] = {{"laser.lineRateHz", &s.laser.lineRateHz},
                                                     {"laser.fanAngleDeg", &s.laser.fanAngleDeg},
                                                     {"laser.rangeNoiseM", &s.laser.rangeNoiseM},
                                                     {"laser.rangeNoisePerM", &s.laser.rangeNoisePerM},
                                                     {"vehicle.speedMps", &s.vehicle.speedMps},
                                                     {"vehicle.altitudeM", &s.vehicle.altitudeM},
                                                     {"roughness.rmsM", &s.roughness.rmsM},
                                                     {"roughness.wavelengthM", &s.roughness.wavelengthM},
                                                     {"laserWindowS", &s.laserWindowS},
                                                     {"navigation.gnssSigmaM", &s.navigation.gnssSigmaM},
                                                     {"navigation.gnssAidingTauS", &s.navigation.gnssAidingTauS}};
  if (!std::isfinite(v)) return makeError(ErrorCode::InvalidInput, name + ": not a finite number");
  for (const auto& [n, field] : doubles) {
    if (name == n) {
      *field = v;
      return Status::ok();
    }
  }
  if (name == "laser.pointsPerLine" || name == "roughness.octaves") {
    if (v != std::floor(v)) return makeError(ErrorCode::InvalidInput, name + " must be a whole number");
    (name == "laser.pointsPerLine" ? s.laser.pointsPerLine : s.roughness.octaves) = static_cast<int>(v);
    return Status::ok();
  }
  std::string list = "laser.pointsPerLine, roughness.octaves";
  for (const auto& [n, field] : doubles) list += std::string(", ") + n;
  return makeError(ErrorCode::InvalidInput, "unknown simulation parameter '" + name + "' (valid: " + list + ")");
}

Status validate(const SimulationSettings& s) {
  auto bad = [](const std::string& what) { return makeError(ErrorCode::InvalidInput, "invalid setting: " + what); };
  if (!(s.vehicle.speedMps > 0.05 && s.vehicle.speedMps < 10)) return bad("vehicle speed must be in (0.05, 10) m/s");
  if (!(s.vehicle.altitudeM > s.laser.minRangeM && s.vehicle.altitudeM < s.laser.maxRangeM)) {
    return bad("altitude must lie within the laser's range limits");
  }
  if (!(s.laser.lineRateHz > 0 && s.laser.lineRateHz <= 1000)) return bad("laser line rate must be in (0, 1000] Hz");
  if (s.laser.pointsPerLine < 2 || s.laser.pointsPerLine > 4096) return bad("laser points per line must be 2..4096");
  if (!(s.laser.fanAngleDeg > 1 && s.laser.fanAngleDeg < 170)) return bad("laser fan angle must be in (1, 170) deg");
  if (!(s.laser.minRangeM >= 0 && s.laser.maxRangeM > s.laser.minRangeM)) return bad("laser range limits");
  if (s.laser.rangeNoiseM < 0 || s.laser.rangeNoisePerM < 0) return bad("laser noise must not be negative");
  if (!(s.roughness.rmsM >= 0 && s.roughness.rmsM < 0.5)) return bad("roughness RMS must be in [0, 0.5) m");
  if (!(s.roughness.wavelengthM > 0.005 && s.roughness.wavelengthM < 10))
    return bad("roughness wavelength (0.005, 10) m");
  if (s.roughness.octaves < 1 || s.roughness.octaves > 8) return bad("roughness octaves must be 1..8");
  if (!(s.laserWindowS >= 0)) return bad("laser window must be >= 0 s (0 = whole track)");
  if (!(s.navigation.gnssAidingTauS >= 0) || !(s.navigation.gnssSigmaM >= 0))
    return bad("GNSS sigma and aiding time constant must be >= 0");
  if (s.camera.width < 8 || s.camera.height < 8 || s.camera.width > 8192 || s.camera.height > 8192)
    return bad("camera size");
  if (!(s.camera.fx > 0 && s.camera.fy > 0)) return bad("camera focal length must be positive");
  if (!(s.camera.rateHz >= 0 && s.camera.rateHz <= 30)) return bad("camera rate must be in [0, 30] Hz");
  if (s.sites.empty()) return bad("no sites");
  for (const auto& p : s.sites) {
    if (!(p.site.halfExtent > 2 && p.site.halfExtent < 500)) return bad("site half extent must be in (2, 500) m");
    if (!(p.site.terrainStep > 0.01 && p.site.terrainStep < 1)) return bad("terrain step must be in (0.01, 1) m");
  }
  return Status::ok();
}

Eigen::Isometry3d trueBodyLaser() {
  // Pointing down (laser z -> body -z), with a small mounting misalignment.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double d = M_PI / 180.0;
  T.linear() =
      (Eigen::AngleAxisd(0.3 * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4 * d, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(M_PI + 0.5 * d, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.6, 0.0, -0.3);
  return T;
}

Eigen::Isometry3d trueBodyCamera() {
  // OpenCV camera looking down: x_cam -> -y_body, y_cam -> -x_body, z_cam -> -z_body.
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(-1, 0, 0);
  R.col(2) = Eigen::Vector3d(0, 0, -1);
  const double d = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      R * (Eigen::AngleAxisd(0.6 * d, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.3 * d, Eigen::Vector3d::UnitY()))
              .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.3, 0.15, -0.25);
  return T;
}

}  // namespace loopscope::core::sim
