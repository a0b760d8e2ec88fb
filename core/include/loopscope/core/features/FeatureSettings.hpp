#pragma once
// Settings of the keypoint detectors, descriptors and descriptor matching (issue 5).
//
// One plain struct per method, all held by FeatureSettings. Two profiles:
//  - "pcl-defaults": PCL 1.13's constructor defaults, as a user calling PCL's classes unchanged
//    gets them. Where PCL has no usable default (a radius of 0 that PCL refuses), the value of
//    PCL's own tutorial for that class is used; each parameter's description says which. These
//    are absolute radii made for millimetre-scale objects: on 0.05 m-voxel submaps most
//    detectors find nothing (ISS's 0.0001 m salient radius holds no neighbour), and on a 0.6 mm
//    scan the 0.03 m normal radius takes tens of seconds. featureCostWarnings says so before a run.
//  - "scaled" (the default everywhere: GUI, match, align, verdicts, study): radii are multiples
//    of the cloud resolution r (mean nearest-neighbour distance,
//    about the voxel size), so they mean the same on a 5 m x 5 m submap at 0.05 m voxels as on
//    a 0.15 m bunny. The multiples are listed in FeatureSettings::scaled().
//
// Every parameter is also exposed as a generic {name, value, min, max, description} list so a
// GUI parameter panel can build its widgets, and the whole set round-trips through JSON.
#include <string>
#include <vector>

#include "loopscope/core/base/Parameter.hpp"
#include "loopscope/core/base/Status.hpp"

namespace loopscope::core {

enum class FeatureProfile { PclDefaults, Scaled };
std::string toString(FeatureProfile profile);  ///< "pcl-defaults" / "scaled"
Result<FeatureProfile> featureProfileFromString(const std::string& name);

/// Normals shared by every detector and descriptor (PCA over a radius).
struct NormalSettings {
  double radiusM = 0.03;  ///< PCL normal-estimation tutorial value
};

/// ISS (Zhong 2009), pcl::ISSKeypoint3D.
struct IssSettings {
  double salientRadiusM = 0.0001;  ///< PCL default
  double nonMaxRadiusM = 0.0001;   ///< PCL has 0 (refused); same as the salient radius
  double gamma21 = 0.975;          ///< max ratio lambda2/lambda1
  double gamma32 = 0.975;          ///< max ratio lambda3/lambda2
  int minNeighbors = 5;
};

/// pcl::HarrisKeypoint3D; the response method (Harris, Noble, Lowe, Tomasi, Curvature) is the
/// detector's name.
struct Harris3DSettings {
  double radiusM = 0.01;   ///< PCL default
  double threshold = 0.0;  ///< PCL default: keep every local maximum with a positive response
  bool nonMaxSuppression = true;
  bool refine = true;  ///< PCL default; refined corners are mapped back to the nearest point
};

/// pcl::HarrisKeypoint6D (geometry + colour intensity gradients).
struct Harris6DSettings {
  double radiusM = 0.01;
  double threshold = 0.0;
  bool nonMaxSuppression = true;
  bool refine = true;
};

/// pcl::SIFTKeypoint: DoG over colour intensity for coloured clouds, over height z otherwise.
struct SiftSettings {
  double minScaleM = 0.01;     ///< PCL has 0 (refused); PCL SIFT tutorial value
  int octaves = 3;             ///< tutorial value
  int scalesPerOctave = 4;     ///< tutorial value
  double minContrast = 0.001;  ///< tutorial value (PCL default: -inf)
  /// 0 = colour intensity when both clouds are coloured, else height z; 1 = colour (an error
  /// on geometry-only clouds); 2 = height z.
  int intensitySource = 0;
};

/// pcl::SUSANKeypoint. Geometry-only clouds use the normal test only (intensity test off).
struct SusanSettings {
  double radiusM = 0.01;             ///< PCL default
  double distanceThreshold = 0.001;  ///< PCL default, metres
  double angularThreshold = 0.0001;  ///< PCL default, 1 - cos(angle between normals)
  double intensityThreshold = 7.0;   ///< PCL default, grey levels
  bool nonMaxSuppression = true;
  bool geometricValidation = false;
};

/// PFH / PFHRGB / FPFH: neighbourhood radius.
struct PfhSettings {
  double radiusM = 0.05;  ///< PCL PFH/FPFH tutorial value (PCL has 0)
};

/// SHOT / CSHOT (SHOTColor).
struct ShotSettings {
  double radiusM = 0.02;    ///< PCL correspondence-grouping tutorial value (PCL has 0)
  double lrfRadiusM = 0.0;  ///< 0 = same as radiusM (PCL default)
};

/// 3DSC, pcl::ShapeContext3DEstimation.
struct ShapeContextSettings {
  double radiusM = 2.5;              ///< PCL default
  double minRadiusM = 0.1;           ///< PCL default
  double pointDensityRadiusM = 0.2;  ///< PCL default
  /// PCL seeds its generator with 12345 per estimator and draws the reference x-axis from it,
  /// keypoint after keypoint. We keep that sequence (see DescribeShapeContext.cpp).
  int seed = 12345;
};

/// USC, pcl::UniqueShapeContext.
struct UscSettings {
  double radiusM = 2.0;              ///< PCL default
  double minRadiusM = 0.1;           ///< PCL default
  double pointDensityRadiusM = 0.1;  ///< PCL default
  double localRadiusM = 2.0;         ///< PCL default, local reference frame radius
};

/// Descriptor-space matching.
struct MatchSettings {
  bool mutualOnly = true;  ///< keep a->b only when b->a agrees
  double ratio = 1.0;      ///< Lowe ratio d1/d2 must be below this; >= 1 turns the test off
  /// Descriptors of at most this many dimensions use an exact KD-tree, longer ones brute force.
  /// loopscope_features_bench: the KD-tree wins only up to ~16 dimensions (5000 x 5000: 37 vs
  /// 186 ms at 8-D, 927 vs 374 ms at 33-D), so every descriptor here (33-1980) uses brute force.
  int kdTreeMaxDim = 16;
};

struct FeatureSettings {
  FeatureProfile profile = FeatureProfile::PclDefaults;
  double resolutionM = 0.0;  ///< the resolution "scaled" was derived from (0 for pcl-defaults)
  int threads = 0;           ///< 0 = all hardware threads

  NormalSettings normals;
  IssSettings iss;
  Harris3DSettings harris3d, noble3d, lowe3d, tomasi3d, curvature3d;
  Harris6DSettings harris6d;
  SiftSettings sift;
  SusanSettings susan;
  PfhSettings pfh, pfhrgb, fpfh;
  ShotSettings shot, cshot;
  ShapeContextSettings sc3d;
  UscSettings usc;
  MatchSettings matching;

  static FeatureSettings pclDefaults();
  /// Radii as multiples of `resolutionM` (metres, > 0).
  static FeatureSettings scaled(double resolutionM);
  /// pclDefaults() or scaled(resolutionM).
  static FeatureSettings forProfile(FeatureProfile profile, double resolutionM);

  /// Groups: every detector and descriptor name, plus "normals", "matching" and "general".
  static std::vector<std::string> parameterGroups();
  /// Parameters of one group (a detector/descriptor name, "normals", "matching", "general");
  /// empty for an unknown group.
  std::vector<Parameter> parameters(const std::string& group) const;
  /// Every parameter inside its range (a scaled profile's radii are multiples of resolutionM).
  Status checkRanges() const;
  /// Sets one parameter; errors name the valid groups/parameters or the allowed range.
  Status setParameter(const std::string& group, const std::string& name, double value);

  std::string toJson() const;
  /// Missing fields keep their defaults (of the profile named in the text, if any).
  static Result<FeatureSettings> fromJson(const std::string& text);
};

/// What to tell a user before running `detector` + `descriptor` with `settings` on clouds of
/// about `points` points at `resolutionM` (mean nearest-neighbour distance, metres): a radius
/// below the resolution (finds almost no neighbours, so nothing), or one so large that the stage
/// would visit more than about 10^8 neighbours (tens of seconds or more: PCL's 0.03 m normal
/// radius on the 0.7 mm bunny scans took 16 s). Counts assume a surface: pi (r / resolution)^2
/// neighbours a point; descriptors run on at most a tenth of the points. Empty when all is well.
std::vector<std::string> featureCostWarnings(const FeatureSettings& settings, const std::string& detector,
                                             const std::string& descriptor, double resolutionM, std::size_t points);

}  // namespace loopscope::core
