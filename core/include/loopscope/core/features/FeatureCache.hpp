#pragma once
// Feature extraction for one submap pair, shared across detector x descriptor pairs.
//
// The study runs 48 pairs on every loop closure. Normals depend only on the submap and the
// normal radius, and keypoints only on the submap and the detector, so they are computed once
// per loop closure (normals) and once per detector (keypoints) and reused by every descriptor.
// match() returns exactly what matchFeatures() returns for the same arguments (matchFeatures is
// a one-shot FeatureCache); only the timings differ: normalsMs and detectionMs are the time
// the shared computation took when it ran, reported again in every pair that reuses it, with
// StageTimings::detectionShared set.
//
// Descriptors too are kept per side, descriptor and descriptor parameters, by keypoint: the
// detectors find many of the same points (on a demo submap the 8 detectors' 3,320 keypoints are
// 1,921 distinct points), and a descriptor at a point does not depend on which other keypoints
// are described with it for PFH, FPFH, SHOT, CSHOT and USC. So each is computed once per cache
// (StageTimings::descriptionShared). PFHRGB too, with a correction: a degenerate pair reads the
// previous pair's colour ratios, which PCL carries from keypoint to keypoint. Each keypoint is
// kept as described alone, with what it did with the ratios, and the (rare) keypoints of a list
// that read ratios the keypoints before them left are described again from those. Not 3DSC (its
// random x-axes run on from keypoint to keypoint): it is computed per pair.
#include <array>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "loopscope/core/base/Progress.hpp"
#include "loopscope/core/cloud/Cloud.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"

namespace loopscope::core {

class SharedNeighbours;  // core/src/cloud/SharedNeighbours.hpp

class FeatureCache {
 public:
  /// Keeps references to `source` and `target`: they must outlive the cache.
  FeatureCache(const Cloud& source, const Cloud& target, FeatureSettings settings);

  /// Keypoints, descriptors and mutual matches for one pair, as matchFeatures(): detect(),
  /// then describe(), then matchDescribed().
  Result<FeatureMatchResult> match(const std::string& detector, const std::string& descriptor,
                                   const ProgressFn& progress = {}, const CancelToken& cancel = {});

  // The same three steps one at a time (core::PipelineSession runs them as its stages).

  /// Checks the names and the clouds (the descriptor's colour need too), then normals (once per
  /// cache) and keypoints (once per detector). The result names the methods and holds the point
  /// counts, the keypoints (submap indices) and the timings; outcome NoKeypoints, with a message
  /// naming the side, when a side has none.
  /// `progress` (optional, thread-safe) hears fractions 0..1 of this step from inside PCL's loops.
  Result<FeatureMatchResult> detect(const std::string& detector, const std::string& descriptor,
                                    const CancelToken& cancel = {}, const ProgressFn& progress = {});
  /// Descriptors of `r`'s keypoints (r from detect() on this cache), submap indices, with the
  /// descriptor parameters of `settings` (its normal and detector parameters must be the
  /// cache's). Sets r's descriptor counts and timing; outcome NoValidDescriptors when a side has
  /// none.
  Result<std::array<Descriptors, 2>> describe(FeatureMatchResult& r, const FeatureSettings& settings,
                                              const CancelToken& cancel = {}, const ProgressFn& progress = {});
  /// Descriptors of any `keypoints` of one side (0 source, 1 target; submap indices of finite
  /// points, in any order, repeats allowed) through the cache's store, with its settings: what
  /// computeDescriptors returns for them on that side's finite points with the cache's normals.
  Result<Descriptors> describeKeypoints(int side, const std::vector<int>& keypoints, const std::string& descriptor,
                                        const CancelToken& cancel = {});
  /// Mutual matching of `descriptors` into r.correspondences; outcome NoMatches when none survive.
  static void matchDescribed(FeatureMatchResult& r, const std::array<Descriptors, 2>& descriptors,
                             const MatchSettings& settings);

  const FeatureSettings& settings() const { return settings_; }

  /// Before the first detect(): the detectors this cache will run. Those that search a side's
  /// own points with a sorted tree, and its normals, then share one neighbour list per point
  /// (the same keypoints and normals, fewer searches; made with the normals, timed with them).
  void shareNeighbours(std::vector<std::string> detectors) { sharedDetectors_ = std::move(detectors); }

 private:
  struct Side {
    Cloud cloud;                                                 ///< finite points of the submap, with normals
    std::vector<int> toSubmap;                                   ///< cloud index -> submap index
    std::vector<std::shared_ptr<const SharedNeighbours>> lists;  ///< see shareNeighbours()
  };
  struct Detected {
    Keypoints keypoints[2];  ///< in cloud (not submap) indices
    double detectionMs = 0.0;
    bool reused = false;
  };

  /// Descriptors computed so far for one side, descriptor and parameter set.
  struct DescriptorStore {
    struct Entry {
      int row = -1;        ///< into `values`, -1: invalid (dropped, counted)
      double shareMs = 0;  ///< its share of the time of the computation that made it
      // PFHRGB: described alone, from zero colour ratios; whether it read the ratios carried
      // from the keypoint before it, set its own, and which (features/pcl/PairFeatures.hpp).
      bool readsCarry = false, setsCarry = false;
      std::array<float, 3> leftCarry{};
    };
    std::unordered_map<int, Entry> byKeypoint;  ///< cloud index -> entry
    std::vector<float> values;                  ///< rows of `dimension`
  };

  Status prepare(const CancelToken& cancel, const ProgressFn& progress);
  /// One side's descriptors of `keypoints` (cloud indices) through the store; adds the reused
  /// keypoints' shares to reusedMs and sets `reused` when there was one.
  Result<Descriptors> describeSide(int side, const std::vector<int>& keypoints, const std::string& descriptor,
                                   const FeatureSettings& settings, const CancelToken& cancel, double& reusedMs,
                                   bool& reused);
  Result<Detected*> detect(const std::string& canonicalDetector, bool siftColor, const CancelToken& cancel,
                           const ProgressFn& progress);

  const Cloud& source_;
  const Cloud& target_;
  FeatureSettings settings_;
  bool prepared_ = false;
  double normalsMs_ = 0.0;
  Side sides_[2];
  std::vector<std::string> sharedDetectors_;
  std::map<std::string, Detected> detected_;             ///< key: detector + "/" + SIFT colour flag
  std::map<std::string, DescriptorStore> described_[2];  ///< key: descriptor + "/" + settings JSON
};

}  // namespace loopscope::core
