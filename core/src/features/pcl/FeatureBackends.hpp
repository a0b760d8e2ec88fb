#pragma once
// Private to core: the PCL-backed detector and descriptor functions. This header names no PCL
// type; each function lives in one heavy .cpp (DetectGeometric, DetectIntensity,
// DescribeHistograms, DescribeShapeContexts) so every PCL template is compiled exactly once.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "base/Prefault.hpp"
#include "features/pcl/PairFeatures.hpp"
#include "loopscope/core/base/Progress.hpp"
#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/cloud/Cloud.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"

namespace loopscope::core::features {

/// Harris3D response methods, in pcl::HarrisKeypoint3D::ResponseMethod order (HARRIS = 1).
enum class HarrisMethod { Harris = 1, Noble, Lowe, Tomasi, Curvature };

// Detectors. `threads` == 1 runs PCL's code single-threaded. The cloud has normals.
Result<Keypoints> detectIss(const Cloud& cloud, const IssSettings& s, int threads);
/// `curvatureRadiusM`: the normals' radius, for the Curvature method's response (PCL reads
/// pcl::Normal::curvature, which NormalEstimation fills at that radius).
Result<Keypoints> detectHarris3D(const Cloud& cloud, const Harris3DSettings& s, HarrisMethod m, int threads,
                                 double curvatureRadiusM = 0.0);
/// `pclOwnTrees`: let HarrisKeypoint6D estimate its normals and gradients on the FLANN trees it
/// makes for itself (what a user of PCL gets; the same keypoints, slower), else on FlannKdTree.
Result<Keypoints> detectHarris6D(const Cloud& cloud, const Harris6DSettings& s, int threads, bool pclOwnTrees = false);
/// `pclOwnTree`: let SIFTKeypoint search with the FLANN tree it makes for itself (what a user of
/// PCL gets; the same keypoints, slower), else with our NanoKdTree (DetectIntensity.cpp).
Result<Keypoints> detectSift(const Cloud& cloud, const SiftSettings& s, bool useColor, bool pclOwnTree = false);
Result<Keypoints> detectSusan(const Cloud& cloud, const SusanSettings& s, int threads);

/// Keypoints from positions PCL returned: each is mapped to its nearest submap point;
/// duplicates keep the highest response. Output ascending by index.
Keypoints keypointsFromPositions(const Cloud& cloud, const std::vector<Eigen::Vector3f>& positions,
                                 const std::vector<float>& responses);

/// One row per requested keypoint, NaN rows where PCL could not describe it.
struct RawDescriptors {
  int dimension = 0;
  /// keypoints x dimension, the type of Descriptors::data: moved there, not copied, when every
  /// row is valid (an 8 MB copy and its page faults for 1000 3DSC descriptors).
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> values;

  /// `rows` x `dim` zeros.
  void reset(std::size_t rows, int dim) {
    dimension = dim;
    values.setZero(static_cast<Eigen::Index>(rows), dim);
  }
  /// `rows` x `dim`, not initialised: for backends that copy in every row (or fail). The pages
  /// are then first touched by the threads that write the rows, in parallel: zeroing 8 MB here
  /// (1000 3DSC rows) took 15 ms of page faults on one thread.
  void allocate(std::size_t rows, int dim) {
    dimension = dim;
    values.resize(static_cast<Eigen::Index>(rows), dim);
    prefaultForWriting(values.data(), sizeof(float) * static_cast<std::size_t>(values.size()));
  }
};

/// `parallel` = false runs PCL's plain single-threaded class (SHOTEstimation, not ...OMP).
Result<RawDescriptors> describePfh(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                   bool rgb, bool parallel, int threads, const CancelToken& cancel);
/// PFHRGB's colour ratios that PCL carries from keypoint to keypoint (PairFeatures.hpp): per
/// keypoint of a describePfhRgbAlone call, what it did with them and the ones it left.
struct PfhRgbCarries {
  std::vector<pfh::PfhRgbCarryUse> uses;
  std::vector<pfh::PfhRgbCarry> left;
};
/// PFHRGB (parallel) of each keypoint alone: as the first keypoint of a compute() or, with
/// `carryIn` (one per keypoint), as a keypoint after one that left those ratios. `carries` gets
/// what each did; pfh::carriedInto then names those one compute() over a list describes otherwise.
Result<RawDescriptors> describePfhRgbAlone(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                           int threads, const CancelToken& cancel, PfhRgbCarries& carries,
                                           const std::vector<pfh::PfhRgbCarry>& carryIn = {});
Result<RawDescriptors> describeFpfh(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                    bool parallel, int threads, const CancelToken& cancel);
Result<RawDescriptors> describeShot(const Cloud& cloud, const std::vector<int>& keypoints, const ShotSettings& s,
                                    bool color, bool parallel, int threads, const CancelToken& cancel);
Result<RawDescriptors> describe3dsc(const Cloud& cloud, const std::vector<int>& keypoints,
                                    const ShapeContextSettings& s, bool parallel, int threads,
                                    const CancelToken& cancel);
Result<RawDescriptors> describeUsc(const Cloud& cloud, const std::vector<int>& keypoints, const UscSettings& s,
                                   bool parallel, int threads, const CancelToken& cancel);

// Shared by FeaturePipeline.cpp and FeatureCache.cpp (both PCL-free).
/// Unsupported error when `method` reads colour and `cloud` has none; `side` names the cloud.
Status colourCheck(const std::string& method, const Cloud& cloud, const std::string& side);
/// Whether SIFT3D runs on colour intensity for clouds that are (both) `coloured`.
bool siftUsesColour(const FeatureSettings& s, bool coloured);
/// detectKeypoints with the checks and error texts naming `side`.
Result<Keypoints> detectChecked(const Cloud& cloud, const std::string& name, const FeatureSettings& s,
                                ExecutionMode mode, bool siftColor, const std::string& side);

/// computeDescriptors(cloud, keypoints, "PFHRGB", s, Parallel) with each keypoint described
/// alone (describePfhRgbAlone; `carries` is per requested keypoint, valid or not): for
/// FeatureCache, which keeps PFHRGB per keypoint.
Result<Descriptors> computePfhRgbAlone(const Cloud& cloud, const std::vector<int>& keypoints, const FeatureSettings& s,
                                       const CancelToken& cancel, PfhRgbCarries& carries,
                                       const std::vector<pfh::PfhRgbCarry>& carryIn = {});

/// Worker threads for a settings value (0 = hardware concurrency).
int resolveThreads(int requested);

/// Silences PCL's console (e.g. one "local reference frame is not valid" line per SHOT
/// keypoint) while alive: core reports through values, never prints. Reference-counted, so
/// concurrent feature calls restore PCL's level only when the last one ends.
class PclQuiet {
 public:
  PclQuiet();
  ~PclQuiet();
  PclQuiet(const PclQuiet&) = delete;
  PclQuiet& operator=(const PclQuiet&) = delete;
};

}  // namespace loopscope::core::features
