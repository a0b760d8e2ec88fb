#pragma once
// Private to the descriptor files: FPFH (33 bins) of our own, bit-identical to PCL's
// single-threaded FPFHEstimation on the same tree.
//
// Why our own: PCL's classes search every keypoint's support twice (once to collect the points
// whose SPFH is needed, into a std::set, once to weight them) and its OMP class does the first
// pass, and the set, on one thread, which held it under 2x on 2 cores. Here each keypoint is
// searched once, in parallel, and its list kept for the weighting; the points to describe are
// marked in a flag array. The SPFH of a point is PCL's: pcl::computePairFeatures' floats
// (pfh::pairFeatures, without its two acos calls) on the same pairs in the same order, binned with
// PCL's double arithmetic, and the weighting is PCL's float and double sums in neighbour order.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include "loopscope/core/base/Progress.hpp"

namespace loopscope::core::features::fpfh {

constexpr int kLength = 33;  ///< 3 x 11 bins

/// FPFH rows of every point of `keypoints` (33 floats each, NaN where PCL writes NaN) over
/// `surface` and its `normals`, neighbours from `tree` (over `surface`, queried concurrently) within
/// `radius`, on `threads` threads. Returns false if `cancel` was set (rows then incomplete).
bool describeRows(const pcl::PointCloud<pcl::PointXYZ>& keypoints, const pcl::PointCloud<pcl::PointXYZ>& surface,
                  const pcl::PointCloud<pcl::Normal>& normals, const pcl::search::Search<pcl::PointXYZ>& tree,
                  double radius, int threads, const CancelToken& cancel, float* rows);

}  // namespace loopscope::core::features::fpfh
