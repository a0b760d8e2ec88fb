#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/base/Sha256.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/raw/LaserLog.hpp"
#include "loopscope/core/raw/NavInterpolator.hpp"
#include "loopscope/core/raw/RawSurveyIO.hpp"
#include "loopscope/core/sim/RayCaster.hpp"
#include "loopscope/core/sim/Sensors.hpp"
#include "loopscope/core/sim/SurveySimulator.hpp"
#include "support/TempDir.hpp"

using namespace loopscope::core;
using namespace loopscope::core::sim;
namespace fs = std::filesystem;

namespace {
SceneMesh plane(float z, float half, Rgb color = {128, 128, 128}) {
  SceneMesh m;
  m.addQuad({-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}, color, SceneCategory::Unstructured);
  return m;
}

std::string digestOfTree(const fs::path& dir) {
  std::vector<fs::path> files;
  for (auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  Sha256 sha;
  for (const auto& f : files) {
    sha.update(fs::relative(f, dir).string());
    sha.update(*readWholeFile(f.string()));
  }
  return sha.hexDigest();
}

/// The tiny preset, simulated once per test binary run. Version 1 (256 points x 20 Hz): the tests
/// that use it check mechanics (determinism, the laser window), which do not depend on the
/// sensor, at a thirtieth of the points; the default version runs in the demo dataset fixture.
const fs::path& tinySurvey() {
  static loopscope::test::TempDir* dir = new loopscope::test::TempDir();  // lives for the process
  static fs::path out = dir->path() / "tiny";
  static bool done = false;
  if (!done) {
    auto settings = presetSettings("tiny-v1", 3);
    EXPECT_TRUE(settings.isOk());
    auto r = simulateSurvey(*settings, out.string());
    EXPECT_TRUE(r.isOk()) << r.status().message();
    done = true;
  }
  return out;
}
}  // namespace

TEST(RayCaster, HitsAnalyticPlaneSphereAndCylinder) {
  SceneMesh m = plane(-2.f, 10.f);
  m.addBlob(
      Eigen::Vector3f(3, 0, 0), 4, [](const Eigen::Vector3f&) { return 1.f; }, Rgb{1, 2, 3}, SceneCategory::Structured);
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.translate(Eigen::Vector3f(-3, 0, 0));
  m.addCylinder(pose, 0.5f, 2.f, 256, Rgb{4, 5, 6}, SceneCategory::SemiStructured);
  const RayCaster caster(m);
  const RayHit p = caster.cast({0, 5, 0}, {0, 0, -1});  // plane at z = -2
  ASSERT_TRUE(p.hit());
  EXPECT_NEAR(p.distance, 2.f, 1e-5f);
  EXPECT_NEAR(p.normal.z(), 1.f, 1e-5f);
  const RayHit s = caster.cast({3, 0, 5}, {0, 0, -1});  // sphere top at z = 1 (icosphere: within facet error)
  ASSERT_TRUE(s.hit());
  EXPECT_NEAR(s.distance, 4.f, 2e-3f);
  EXPECT_EQ(m.labels[static_cast<std::size_t>(s.triangle)], SceneCategory::Structured);
  const RayHit c = caster.cast({-3, 0.2f, 5}, {0, 0, -1});  // cylinder along x, radius 0.5
  ASSERT_TRUE(c.hit());
  EXPECT_NEAR(c.distance, 5.f - std::sqrt(0.25f - 0.04f), 2e-4f);
  EXPECT_FALSE(caster.cast({0, 0, 5}, {0, 0, 1}).hit());
}

TEST(LaserScanner, RangeNoiseStatisticsMatchTheSettings) {
  const SceneMesh m = plane(-5.f, 50.f);
  const RayCaster caster(m);
  raw::LaserSpec spec;
  spec.randomDropout = 0.0;
  spec.fanAngleDeg = 10.0;  // near-normal incidence everywhere
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // boresight down
  std::vector<double> err;
  for (std::uint64_t k = 0; k < 400; ++k) {
    const auto line = scanLaserLine(caster, spec, T, 0.0, 11, k);
    for (int i = 0; i < spec.pointsPerLine; ++i) {
      const double r = line.ranges[static_cast<std::size_t>(i)];
      ASSERT_TRUE(std::isfinite(r));
      err.push_back(r - 5.0 / spec.beamDirection(i).z());
    }
  }
  const double mean = std::accumulate(err.begin(), err.end(), 0.0) / err.size();
  double var = 0;
  for (double e : err) var += (e - mean) * (e - mean);
  const double sigma = std::sqrt(var / err.size());
  const double expected = spec.rangeNoiseM + spec.rangeNoisePerM * 5.0;
  EXPECT_NEAR(mean, 0.0, 0.05 * expected);
  EXPECT_NEAR(sigma, expected, 0.03 * expected);
}

TEST(LaserScanner, SurfaceRoughnessHasItsRmsAndIsTheSameOnEveryPass) {
  SurfaceRoughness rough;
  rough.rmsM = 0.01;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  double ss = 0.0, sum = 0.0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double d = rough.displacement({u(rng), u(rng), u(rng) * 0.1});
    ss += d * d;
    sum += d;
  }
  EXPECT_NEAR(std::sqrt(ss / n), 0.01, 0.0015);  // the RMS it is given
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  // A function of the place only: two passes see the same relief; none when switched off.
  EXPECT_EQ(rough.displacement({1.234, 5.678, -20.0}), rough.displacement({1.234, 5.678, -20.0}));
  EXPECT_EQ(SurfaceRoughness{}.displacement({1.234, 5.678, -20.0}), 0.0);
  // Relief changes over a few centimetres (its finest octave is 2.5 cm), not over a millimetre.
  const Eigen::Vector3d p(3.0, 4.0, -20.0);
  EXPECT_LT(std::abs(rough.displacement(p) - rough.displacement(p + Eigen::Vector3d(0.001, 0, 0))), 0.003);

  // The laser sees it: the range spread on a flat plane grows by about the relief's RMS.
  const SceneMesh m = plane(-5.f, 50.f);
  const RayCaster caster(m);
  raw::LaserSpec spec;
  spec.randomDropout = 0.0;
  spec.fanAngleDeg = 10.0;
  spec.rangeNoiseM = spec.rangeNoisePerM = 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  double rs = 0.0;
  int count = 0;
  for (std::uint64_t k = 0; k < 100; ++k) {
    T.translation().x() = 0.013 * double(k);
    const auto line = scanLaserLine(caster, spec, T, 0.0, 11, k, rough);
    for (int i = 0; i < spec.pointsPerLine; ++i, ++count) {
      const double e = line.ranges[static_cast<std::size_t>(i)] - 5.0 / spec.beamDirection(i).z();
      rs += e * e;
    }
  }
  EXPECT_NEAR(std::sqrt(rs / count), 0.01, 0.004);
}

TEST(Simulator, PresetVersionsAndSettingsByName) {
  auto v1 = presetSettings("paper-v1", 1), v2 = presetSettings("paper-v2", 1), v3 = presetSettings("paper-v3", 1),
       plain = presetSettings("paper", 1);
  ASSERT_TRUE(v1.isOk() && v2.isOk() && v3.isOk() && plain.isOk());
  EXPECT_EQ(v2->navigation.gnssAidingTauS, 0.0);
  EXPECT_GT(v3->navigation.gnssAidingTauS, 0.0);                               // the paper's GPS-aided DVL-INS
  EXPECT_EQ(v3->laser.pointsPerLine, 2048);                                    // v3 keeps v2's sensor
  EXPECT_EQ(plain->navigation.gnssAidingTauS, v3->navigation.gnssAidingTauS);  // no version = the latest
  EXPECT_EQ(v1->laser.pointsPerLine, 256);
  EXPECT_EQ(v2->laser.pointsPerLine, 2048);  // Voyis Insight Pro
  EXPECT_DOUBLE_EQ(v2->laser.lineRateHz, 75.0);
  EXPECT_GT(v2->roughness.rmsM, 0.0);
  EXPECT_GT(v2->laserWindowS, 0.0);
  EXPECT_FALSE(presetSettings("paper-v9", 1).isOk());
  EXPECT_FALSE(presetSettings("paper-vx", 1).isOk());
  SimulationSettings s = *v1;
  ASSERT_TRUE(setSimulationParameter(s, "laser.pointsPerLine", 1024).isOk());
  EXPECT_EQ(s.laser.pointsPerLine, 1024);
  ASSERT_TRUE(setSimulationParameter(s, "roughness.rmsM", 0.02).isOk());
  EXPECT_DOUBLE_EQ(s.roughness.rmsM, 0.02);
  auto bad = setSimulationParameter(s, "laser.points", 3);
  ASSERT_FALSE(bad.isOk());
  EXPECT_NE(bad.message().find("laser.pointsPerLine"), std::string::npos);
  EXPECT_FALSE(setSimulationParameter(s, "laser.pointsPerLine", 2.5).isOk());
  ASSERT_TRUE(setSimulationParameter(s, "roughness.rmsM", -1).isOk());
  EXPECT_FALSE(validate(s).isOk());  // range checked by validate
}

TEST(Simulator, ALaserWindowKeepsExactlyTheProfilesNearTheLoopClosures) {
  auto full = presetSettings("tiny-v1", 3);  // v1 logs the whole track (laserWindowS 0)
  ASSERT_TRUE(full.isOk());
  ASSERT_EQ(full->laserWindowS, 0.0);
  auto windowed = *full;
  windowed.laserWindowS = 15.0;
  loopscope::test::TempDir tmp;
  ASSERT_TRUE(simulateSurvey(windowed, (tmp.path() / "w").string()).isOk());
  auto events = raw::readEvents((tmp.path() / "w" / raw::RawPaths::kEvents).string());
  ASSERT_TRUE(events.isOk());
  ASSERT_FALSE(events->empty());
  auto readAll = [](const std::filesystem::path& dir) {
    raw::LaserLogReader reader;
    EXPECT_TRUE(reader.open((dir / raw::RawPaths::kLaser).string()).isOk());
    std::vector<raw::LaserLine> lines;
    for (std::size_t i = 0; i < reader.lineCount(); ++i) {
      auto l = reader.read(i);
      EXPECT_TRUE(l.isOk());
      if (l) lines.push_back(*l);
    }
    return lines;
  };
  const auto all = readAll(tinySurvey()), kept = readAll(tmp.path() / "w");
  ASSERT_LT(kept.size(), all.size());
  std::size_t near = 0, j = 0;
  for (const auto& line : all) {
    bool wanted = false;
    for (const auto& e : *events)
      wanted = wanted || std::abs(line.t - e.tTarget) <= 15.0 || std::abs(line.t - e.tSource) <= 15.0;
    if (!wanted) continue;
    ++near;
    ASSERT_LT(j, kept.size());
    EXPECT_EQ(kept[j].t, line.t);
    const bool same = std::equal(kept[j].ranges.begin(), kept[j].ranges.end(), line.ranges.begin(), line.ranges.end(),
                                 [](float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); });
    EXPECT_TRUE(same) << "profile at t = " << line.t;
    ++j;
  }
  EXPECT_EQ(near, kept.size());
}

TEST(LaserScanner, DropsReturnsAtGrazingIncidenceAndOutOfRange) {
  const SceneMesh m = plane(-5.f, 200.f);
  const RayCaster caster(m);
  raw::LaserSpec spec;
  spec.fanAngleDeg = 170.0;
  spec.randomDropout = 0.0;
  spec.maxRangeM = 30.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto line = scanLaserLine(caster, spec, T, 0.0, 1, 0);
  for (int i = 0; i < spec.pointsPerLine; ++i) {
    const double incidence = std::acos(spec.beamDirection(i).z()) * 180.0 / M_PI;
    if (incidence > spec.grazingLimitDeg) {
      EXPECT_TRUE(std::isnan(line.ranges[static_cast<std::size_t>(i)])) << i;
    }
    if (incidence < spec.grazingDropoutStartDeg) {
      EXPECT_TRUE(std::isfinite(line.ranges[static_cast<std::size_t>(i)])) << i;
    }
  }
}

TEST(Navigation, ErrorStatisticsMatchTheErrorModel) {
  // A straight 100 m line: with only a heading bias, the cross-track error at the end is
  // L sin(b); over many dives its spread must match the model's sigma. Depth noise likewise.
  VehicleSettings v;
  v.rollAmplitudeDeg = v.pitchAmplitudeDeg = 0.0;
  const std::vector<Eigen::Vector2d> line = {{0, 0}, {100, 0}};
  const auto truth = flyTrack(line, -10.0, v, 0.0, 1);
  ASSERT_GT(truth.size(), 100u);
  DvlInsErrorModel m;
  m.velocityScaleError = m.velocityBiasMps = m.velocityNoiseMps = m.velocityWanderMps = 0.0;
  m.gyroDriftDegPerH = m.attitudeNoiseDeg = m.gnssSigmaM = 0.0;
  m.headingBiasDeg = 0.5;
  std::vector<double> cross, depthErr;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const auto est = estimateDive(truth, m, seed);
    cross.push_back(est.back().T_world_body.translation().y() - truth.back().T_world_body.translation().y());
    depthErr.push_back(est[est.size() / 2].T_world_body.translation().z() -
                       truth[truth.size() / 2].T_world_body.translation().z());
  }
  auto rms = [](const std::vector<double>& x) {
    double s = 0;
    for (double e : x) s += e * e;
    return std::sqrt(s / x.size());
  };
  const double L = distanceTravelled(truth);
  EXPECT_NEAR(rms(cross), L * std::sin(m.headingBiasDeg * M_PI / 180.0),
              0.12 * L * std::sin(m.headingBiasDeg * M_PI / 180.0));
  EXPECT_NEAR(rms(depthErr), m.depthNoiseM, 0.15 * m.depthNoiseM);
}

TEST(Navigation, DeadReckoningDriftsAFractionOfAPercentOfDistance) {
  auto s = presetSettings("demo-v2", 1);  // v2: dead reckoning from the start-of-dive fix
  ASSERT_EQ(s->navigation.gnssAidingTauS, 0.0);
  ASSERT_TRUE(s.isOk());
  std::vector<double> drift;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto truth = flyTrack(planSiteSurvey(s->sites[3].site, s->sites[3].pattern), -14.0, s->vehicle, 0.0, seed);
    const auto est = estimateDive(truth, s->navigation, seed);
    drift.push_back(100.0 *
                    (est.back().T_world_body.translation() - truth.back().T_world_body.translation()).head<2>().norm() /
                    distanceTravelled(truth));
  }
  std::sort(drift.begin(), drift.end());
  EXPECT_GT(drift[10], 0.05);
  EXPECT_LT(drift[10], 1.0);
}

TEST(Navigation, GnssAidingBoundsThePositionErrorAtItsSigma) {
  auto s = presetSettings("demo", 1);
  ASSERT_TRUE(s.isOk());
  DvlInsErrorModel m = s->navigation;
  m.gnssAidingTauS = 120.0;
  double ss = 0.0, worstEnd = 0.0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto truth = flyTrack(planSiteSurvey(s->sites[3].site, s->sites[3].pattern), -14.0, s->vehicle, 0.0, seed);
    const auto est = estimateDive(truth, m, seed);
    ASSERT_EQ(est.size(), truth.size());
    for (std::size_t i = 0; i < est.size(); i += 50, ++n) {
      ss += (est[i].T_world_body.translation() - truth[i].T_world_body.translation()).head<2>().squaredNorm();
    }
    worstEnd = std::max(
        worstEnd, (est.back().T_world_body.translation() - truth.back().T_world_body.translation()).head<2>().norm());
  }
  // Two axes of gnssSigmaM each: RMS horizontal error sqrt(2) sigma, not growing with distance.
  EXPECT_NEAR(std::sqrt(ss / n), std::sqrt(2.0) * m.gnssSigmaM, 0.35 * m.gnssSigmaM);
  EXPECT_LT(worstEnd, 5.0 * m.gnssSigmaM);
}

TEST(Simulator, TruePosesAndExtrinsicsReproduceTheMeshSurface) {
  const fs::path dir = tinySurvey();
  auto truth = raw::readTruth(dir.string());
  ASSERT_TRUE(truth.isOk()) << truth.status().message();
  auto meta = raw::readSurveyMeta(dir.string());
  ASSERT_TRUE(meta.isOk());
  const raw::NavInterpolator at(truth->trajectory);
  raw::LaserLogReader log;
  ASSERT_TRUE(log.open((dir / raw::RawPaths::kLaser).string()).isOk());
  auto settings = presetSettings("tiny-v1", 3);  // as tinySurvey(): no surface relief
  const SceneMesh mesh = generateSite(settings->sites[0].site);
  const RayCaster caster(mesh);
  std::vector<float> dist;
  for (std::size_t i = 0; i < log.lineCount(); i += 7) {
    auto line = log.read(i);
    ASSERT_TRUE(line.isOk());
    const auto T = at.at(line->t);
    ASSERT_TRUE(T.has_value());
    const Eigen::Isometry3d T_world_laser = *T * truth->T_body_laser;
    for (int b = 0; b < log.pointsPerLine(); b += 5) {
      const float r = line->ranges[static_cast<std::size_t>(b)];
      if (!std::isfinite(r)) continue;
      const Eigen::Vector3d p = T_world_laser * (meta->laser.beamDirection(b) * r);
      // Vertical distance to the surface; the terrain is nearly flat at this scale.
      const RayHit down = caster.cast(p.cast<float>() + Eigen::Vector3f(0, 0, 0.5f), Eigen::Vector3f(0, 0, -1));
      if (down.hit()) dist.push_back(std::abs(down.distance - 0.5f));
    }
  }
  ASSERT_GT(dist.size(), 1000u);
  const double sigma = meta->laser.rangeNoiseM + meta->laser.rangeNoisePerM * settings->vehicle.altitudeM;
  const double med = median(dist);
  EXPECT_LT(med, 1.5 * sigma);
  EXPECT_GT(med, 0.2 * sigma);  // noise is really there
}

TEST(Simulator, LoopClosuresAppearWhereTracksCross) {
  auto s = presetSettings("demo-v1", 1);  // the geometry of the tracks, at v1's sampling (fast)
  ASSERT_TRUE(s.isOk());
  // The Pipeline dive alone: its lines cross at right angles.
  s->sites = {s->sites[1]};
  s->camera.rateHz = 0.0;
  loopscope::test::TempDir tmp;
  auto r = simulateSurvey(*s, (tmp.path() / "raw").string());
  ASSERT_TRUE(r.isOk()) << r.status().message();
  auto events = raw::readEvents((tmp.path() / "raw" / raw::RawPaths::kEvents).string());
  auto truth = raw::readTruth((tmp.path() / "raw").string());
  ASSERT_TRUE(events.isOk() && truth.isOk());
  ASSERT_EQ(events->size(), 3u);
  for (const auto& lt : truth->loops) {
    const double apart = (lt.T_world_body_target.translation() - lt.T_world_body_source.translation()).head<2>().norm();
    EXPECT_LT(apart, s->revisitRadiusM + 1.0) << lt.id;
    const double headingChange = std::abs(std::remainder(raw::rpyFromRotation(lt.T_target_source.linear())[2], M_PI));
    EXPECT_GT(headingChange, 20.0 * M_PI / 180.0) << lt.id << ": not a crossing";
  }
}

TEST(Simulator, SameSeedGivesByteIdenticalOutput) {
  auto s = presetSettings("tiny-v1", 3);  // as tinySurvey()
  ASSERT_TRUE(s.isOk());
  loopscope::test::TempDir tmp;
  ASSERT_TRUE(simulateSurvey(*s, (tmp.path() / "again").string()).isOk());
  EXPECT_EQ(digestOfTree(tmp.path() / "again"), digestOfTree(tinySurvey()));
  auto other = presetSettings("tiny-v1", 4);
  ASSERT_TRUE(simulateSurvey(*other, (tmp.path() / "other").string()).isOk());
  EXPECT_NE(digestOfTree(tmp.path() / "other"), digestOfTree(tinySurvey()));
}

TEST(Camera, APointOfKnownColourProjectsToTheExpectedPixel) {
  SceneMesh m = plane(-4.f, 30.f, Rgb{20, 20, 20});
  const Eigen::Vector3f c(0.7f, -0.4f, -3.99f);
  m.addQuad(c + Eigen::Vector3f(-0.05f, -0.05f, 0), c + Eigen::Vector3f(0.05f, -0.05f, 0),
            c + Eigen::Vector3f(0.05f, 0.05f, 0), c + Eigen::Vector3f(-0.05f, 0.05f, 0), Rgb{255, 255, 255},
            SceneCategory::Structured);
  const RayCaster caster(m);
  raw::CameraSpec cam;
  WaterModel water;
  water.shotNoise = water.readNoise = 0.0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  T_world_camera.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // looking down
  const Image img = renderCameraImage(caster, cam, pixelRays(cam), water, T_world_camera, 1, 0);
  Eigen::Vector2d expected;
  ASSERT_TRUE(projectToPixel(cam, T_world_camera.inverse() * c.cast<double>(), expected));
  double su = 0, sv = 0, n = 0;
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u)
      if (img.at(u, v)[1] > 120) {
        su += u;
        sv += v;
        n += 1;
      }
  ASSERT_GT(n, 4);
  EXPECT_NEAR(su / n, expected.x(), 1.0);
  EXPECT_NEAR(sv / n, expected.y(), 1.0);
  // Underwater: red is absorbed most, so the white patch comes out blue-green.
  const auto* px = img.at(static_cast<int>(std::lround(expected.x())), static_cast<int>(std::lround(expected.y())));
  EXPECT_LT(px[0], px[1]);
}

TEST(Simulator, BadSettingsAndCancellationLeaveNothingBehind) {
  EXPECT_FALSE(presetSettings("atlantis", 1).isOk());
  EXPECT_NE(presetSettings("atlantis", 1).status().message().find("demo"), std::string::npos);
  auto s = presetSettings("tiny", 1);
  s->laser.lineRateHz = -3;
  EXPECT_FALSE(validate(*s).isOk());
  loopscope::test::TempDir tmp;
  EXPECT_FALSE(simulateSurvey(*s, (tmp.path() / "x").string()).isOk());
  auto ok = presetSettings("tiny", 1);
  CancelToken cancel;
  cancel.cancel();
  auto r = simulateSurvey(*ok, (tmp.path() / "y").string(), {}, cancel);
  EXPECT_EQ(r.status().code(), ErrorCode::Cancelled);
  EXPECT_FALSE(fs::exists(tmp.path() / "y"));
  EXPECT_FALSE(fs::exists(tmp.path() / "y.partial"));
  fs::create_directories(tmp.path() / "z");
  ASSERT_TRUE(writeFileAtomically((tmp.path() / "z" / "keep.txt").string(), "user data").isOk());
  EXPECT_FALSE(simulateSurvey(*ok, (tmp.path() / "z").string()).isOk());
  EXPECT_EQ(*readWholeFile((tmp.path() / "z" / "keep.txt").string()), "user data");
}
