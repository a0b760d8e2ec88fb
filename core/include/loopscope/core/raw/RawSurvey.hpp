#pragma once
// Raw survey data as a real survey produces it (docs/raw-format.md): navigation log, laser
// line log, camera frames, loop-closure events, sensor specs and extrinsics; truth kept apart.
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "loopscope/core/base/SceneCategory.hpp"
#include "loopscope/core/base/Status.hpp"

namespace loopscope::core::raw {

struct LaserSpec {
  std::string model = "generic subsea laser line scanner";
  double lineRateHz = 20.0;   ///< profiles per second
  double fanAngleDeg = 60.0;  ///< full fan angle in the laser's y-z plane
  int pointsPerLine = 256;    ///< beams per profile, evenly spread over the fan
  double minRangeM = 0.5;
  double maxRangeM = 12.0;
  double rangeNoiseM = 0.004;            ///< 1-sigma range noise at zero range
  double rangeNoisePerM = 0.0008;        ///< added 1-sigma per metre of range
  double grazingLimitDeg = 80.0;         ///< no return beyond this incidence angle
  double grazingDropoutStartDeg = 60.0;  ///< dropout probability rises linearly from here
  double randomDropout = 0.01;           ///< probability of a lost return anywhere
  /// Beam direction i in the laser frame: (0, sin a, cos a), a from -fan/2 to +fan/2.
  Eigen::Vector3d beamDirection(int i) const;
};

struct CameraSpec {
  std::string id = "cam0";
  int width = 320, height = 240;
  double fx = 264.0, fy = 264.0, cx = 159.5, cy = 119.5;
  std::array<double, 5> distortion = {-0.12, 0.03, 0.0008, -0.0005, 0.0};  ///< OpenCV k1 k2 p1 p2 k3
  double rateHz = 0.25;
};

struct Section {
  std::string name;                 ///< e.g. "Shipwreck B"
  double tStart = 0.0, tEnd = 0.0;  ///< the dive's time span, seconds
};

struct NavSample {
  double t = 0.0;
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
};

struct CameraFrame {
  double t = 0.0;
  std::string cameraId;
  std::string file;  ///< relative to the raw folder
};

struct LoopEvent {
  std::string id;
  std::string section;
  double tTarget = 0.0;  ///< the earlier pass
  double tSource = 0.0;  ///< the revisit
  std::optional<SceneCategory> referenceCategory;
};

struct LoopTruth {
  std::string id;
  Eigen::Isometry3d T_world_body_target = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_body_source = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  ///< body(t_source) -> body(t_target)
};

struct SurveyMeta {
  int formatVersion = 1;
  std::string generator;  ///< e.g. "loopscope-sim 0.1.0" or a user's logger
  std::string preset;
  std::uint64_t seed = 0;
  LaserSpec laser;
  std::vector<CameraSpec> cameras;
  Eigen::Isometry3d T_body_laser = Eigen::Isometry3d::Identity();   ///< calibrated (what users have)
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();  ///< calibrated
  std::vector<Section> sections;
  /// The navigation's aiding (GNSS / USBL), as its specification states it: position error
  /// sigma per horizontal axis (m) and its time constant (s); 0 = dead reckoning or unknown.
  /// `build` copies it into the dataset, where `optimise` takes it as its drift model.
  double navigationAidedSigmaM = 0.0, navigationAidedTauS = 0.0;
};

struct SurveyTruth {
  Eigen::Isometry3d T_body_laser = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d::Identity();
  std::vector<NavSample> trajectory;
  std::vector<LoopTruth> loops;
  std::string extraJson = "{}";  ///< e.g. drift statistics
};

/// Roll-pitch-yaw (radians, R = Rz(yaw) Ry(pitch) Rx(roll)) <-> rotation.
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R);

}  // namespace loopscope::core::raw
