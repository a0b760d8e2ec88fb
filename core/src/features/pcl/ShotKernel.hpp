#pragma once
// Private to the descriptor files: SHOT (352) and CSHOT (1344) of our own, bit-identical to
// PCL's SHOTEstimation / SHOTColorEstimation (default bins: 10 shape, 30 colour, 32 sectors).
//
// Why our own: Debian's libpcl_features is built with its assertions on and without inlining
// Eigen's element access, so PCL's histogram loop pays a call and a bounds check per bin update
// and per neighbour. The arithmetic here is PCL's, in PCL's order (shot.hpp): Eigen's 4-float dot
// under SSE is (p0 + p2) + (p1 + p3), the distance is the double square root of the float squared
// distance, std::acos and std::atan2 of the same doubles, and the same float adds into the bins
// in neighbour order. One more sharing PCL misses: CSHOT's CIELab colour of a point is made once
// per point, not once per keypoint whose support holds it (PCL's own RGB2CIELAB, so the same bits).
//
// The reference frames are PCL's SHOTLocalReferenceFrameEstimation::getLocalRF written with the
// same Eigen expressions on the same types (so the same evaluation and the same eigen solver),
// without its allocation per keypoint. PCL's frame estimator searches its own FLANN tree with
// sorted results, i.e. ascending by (squared distance, index); the neighbours here are the same
// set (NanoKdTree: FLANN's float distances, strictly inside the radius) put in that order. Where the
// frame radius is the descriptor's (the default) that is the descriptor's own search, sorted: one
// search a keypoint, not two. The descriptor's neighbours come from the tree the caller gives, in
// its order, as PCL's estimator on that tree would get them.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <vector>

#include "loopscope/core/base/Progress.hpp"

namespace loopscope::core::features::shot {

constexpr int kShapeLength = 352;                 ///< 32 sectors x (10 + 1) shape bins
constexpr int kColorShapeLength = 352 + 32 * 31;  ///< CSHOT: shape, then 32 x (30 + 1) colour bins

/// What one SHOT / CSHOT pass reads. PointT is pcl::PointXYZ (SHOT) or pcl::PointXYZRGB (either).
template <class PointT>
struct ShotInput {
  const pcl::PointCloud<PointT>& keypoints;     ///< the estimator's input: one point per row
  const pcl::PointCloud<PointT>& surface;       ///< the search surface
  const pcl::PointCloud<pcl::Normal>& normals;  ///< one per surface point
  const pcl::search::Search<PointT>& tree;      ///< over `surface`; queried concurrently (const)
  double radius;                                ///< the descriptor's support radius
  double lrfRadius;                             ///< the frames' (PCL's lrf_radius_ if > 0, else `radius`)
};

/// Normalised CIELab of each point (L / 100, a / 120, b / 120), as CSHOT reads it.
struct Lab {
  float l, a, b;
};
std::vector<Lab> labColours(const pcl::PointCloud<pcl::PointXYZRGB>& cloud);

/// SHOT rows (kShapeLength floats each) of every keypoint on `threads` threads; with `surfaceLab`
/// (labColours of the surface; PointXYZRGB only) CSHOT rows (kColorShapeLength). NaN rows
/// where PCL writes NaN. Returns false if `cancel` was set (rows then incomplete).
template <class PointT>
bool describeRows(const ShotInput<PointT>& in, const std::vector<Lab>* surfaceLab, int threads,
                  const CancelToken& cancel, float* rows);

}  // namespace loopscope::core::features::shot
