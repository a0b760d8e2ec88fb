#pragma once
// Keypoints, local descriptors and descriptor matching between two submaps (issue 5).
//
// matchFeatures() is the one entry point: normals -> keypoints -> descriptors -> mutual kNN
// matching, for any detector x descriptor pair. The stages are also callable on their own
// (the bench and the tests use them). Keypoints are indices into the submap as given.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "loopscope/core/base/Progress.hpp"
#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/cloud/Cloud.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"

namespace loopscope::core {

/// ISS, Harris3D, Noble3D, Lowe3D, Tomasi3D, Curvature3D, Harris6D, SIFT3D, SUSAN3D.
const std::vector<std::string>& detectorNames();
/// PFH, PFHRGB, SHOT, CSHOT, 3DSC, USC, FPFH.
const std::vector<std::string>& descriptorNames();
/// Canonical spelling of a detector / descriptor name (case-insensitive, with a few aliases
/// such as "Lowe", "SHOTColor", "SIFT"); the error lists the valid names.
Result<std::string> canonicalDetectorName(const std::string& name);
Result<std::string> canonicalDescriptorName(const std::string& name);
/// Whether a method reads colour (Harris6D, PFHRGB, CSHOT). SIFT3D uses colour when present.
bool methodNeedsColor(const std::string& canonicalName);
/// Descriptor length (125, 250, 352, 1344, 1980, 1960, 33).
int descriptorDimension(const std::string& canonicalName);

/// How a stage runs. The reference mode is PCL's plain single-threaded class as a user would
/// call it (given our exact nanoflann search tree, core/src/NanoKdTree.hpp, as every stage is);
/// Parallel gives bit-identical output, faster (see the bench).
enum class ExecutionMode { Parallel, PclSingleThread };

struct Keypoints {
  std::vector<int> indices;      ///< into the submap, unique, ascending
  std::vector<float> responses;  ///< detector response per keypoint (SIFT3D: scale, metres)
  std::size_t size() const { return indices.size(); }
};

/// Detects keypoints. `cloud` must have normals (estimateNormals) unless the detector makes
/// its own (Harris6D, SIFT3D). Zero keypoints is a value, not an error.
Result<Keypoints> detectKeypoints(const Cloud& cloud, const std::string& detector, const FeatureSettings& settings,
                                  ExecutionMode mode = ExecutionMode::Parallel);

struct Descriptors {
  std::string name;
  int dimension = 0;
  /// Submap indices of the keypoints whose descriptor is valid, one per row of `data`.
  std::vector<int> keypointIndices;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> data;
  std::size_t requested = 0;  ///< keypoints asked for
  /// Dropped: non-finite values (empty neighbourhood, NaN normal, SHOT/CSHOT/USC undefined
  /// reference frame). Never matched.
  std::size_t invalid = 0;
  std::size_t size() const { return keypointIndices.size(); }
};

/// Describes `keypoints` (submap indices) of `cloud` (with normals).
Result<Descriptors> computeDescriptors(const Cloud& cloud, const std::vector<int>& keypoints,
                                       const std::string& descriptor, const FeatureSettings& settings,
                                       ExecutionMode mode = ExecutionMode::Parallel, const CancelToken& cancel = {});

struct Correspondence {
  int sourceIndex = -1;  ///< submap point index in the source cloud
  int targetIndex = -1;  ///< submap point index in the target cloud
  float distance = 0.f;  ///< Euclidean distance in descriptor space
};

enum class MatchBackend { Auto, KdTree, BruteForce };

/// Nearest neighbours source->target (and target->source for mutual matching), exact.
/// Sorted by source index. Auto picks the KD-tree up to settings.kdTreeMaxDim dimensions.
std::vector<Correspondence> matchDescriptors(const Descriptors& source, const Descriptors& target,
                                             const MatchSettings& settings, MatchBackend backend = MatchBackend::Auto);

struct StageTimings {
  double normalsMs = 0, detectionMs = 0, descriptionMs = 0, matchingMs = 0, totalMs = 0;
  /// Normals / keypoints were reused from an earlier pair of the same loop closure
  /// (FeatureCache): normalsMs / detectionMs are what they cost when they were computed, and
  /// totalMs includes them as if this pair had computed them.
  bool normalsShared = false, detectionShared = false;
  /// Some descriptors were reused (FeatureCache: a keypoint another detector also found, same
  /// descriptor and parameters). descriptionMs is then what the pair would cost on its own:
  /// this pair's own describing time plus, for each reused keypoint, its share of the time of
  /// the computation that made it. descriptionWorkMs is only this pair's own time (= descriptionMs
  /// when nothing was reused).
  bool descriptionShared = false;
  double descriptionWorkMs = 0;
};

struct FeatureSide {
  std::size_t points = 0;
  Keypoints keypoints;
  std::size_t validDescriptors = 0;
  std::size_t invalidDescriptors = 0;
};

enum class FeatureOutcome { Ok, NoKeypoints, NoValidDescriptors, NoMatches };
std::string toString(FeatureOutcome outcome);

struct FeatureMatchResult {
  std::string detector, descriptor;
  std::string profile;       ///< "pcl-defaults" / "scaled"
  double resolutionM = 0.0;  ///< resolution the scaled profile was derived from
  FeatureOutcome outcome = FeatureOutcome::Ok;
  std::string message;  ///< what went wrong when outcome != Ok, naming the side
  FeatureSide source, target;
  std::vector<Correspondence> correspondences;
  StageTimings timings;
  bool ok() const { return outcome == FeatureOutcome::Ok; }
};

/// Normals (shared, settings.normals), keypoints, descriptors and matches for a submap pair.
/// Errors: unknown names (listing the valid ones), a colour method on a geometry-only cloud
/// (naming the method and the missing field), empty clouds, cancellation.
Result<FeatureMatchResult> matchFeatures(const Cloud& source, const Cloud& target, const std::string& detector,
                                         const std::string& descriptor, const FeatureSettings& settings,
                                         const ProgressFn& progress = {}, const CancelToken& cancel = {});

/// Correspondences as CSV (source_index,target_index,distance,source xyz,target xyz) or JSON.
/// Coordinates are written as stored plus the offsets (a dataset's point_offset_m, or the
/// shift `align` / `match` apply to far files), so they are in the files' original frames.
std::string correspondencesToCsv(const FeatureMatchResult& r, const Cloud& source, const Cloud& target,
                                 const Eigen::Vector3d& sourceOffset = Eigen::Vector3d::Zero(),
                                 const Eigen::Vector3d& targetOffset = Eigen::Vector3d::Zero());
std::string featureResultToJson(const FeatureMatchResult& r, const Cloud& source, const Cloud& target);

}  // namespace loopscope::core
