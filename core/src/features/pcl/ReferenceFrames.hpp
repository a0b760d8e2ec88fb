#pragma once
// Private to the descriptor files: the local reference frames USC uses, made once per call
// instead of once per chunk (SHOT and CSHOT make the same frames in ShotKernel.hpp).
//
// USC's initCompute() makes the frames with a SHOTLocalReferenceFrameEstimation on the
// estimator's input, indices and surface, searching a FLANN tree (search::KdTree, unsorted) it
// builds over the whole surface. Run in chunks, every chunk would build that tree again (16 trees
// on 2 cores). Here the same class with the same radius on one shared tree of the same kind
// makes them, in chunks (so the same bits), and each chunk's estimator is handed its share. That
// tree is FlannKdTree: FLANN's own index and order, without PCL's OpenMP region per query.
//
// A file that includes this must compile Eigen as Debian's C++14 PCL does (core/CMakeLists.txt
// sets EIGEN_HAS_CXX17_OVERALIGN=0 for it): this instantiates SHOTLocalReferenceFrameEstimation,
// whose deleting destructor the loader may bind to libpcl's own delete of it.
#include <Eigen/Core>
#if !defined(EIGEN_HAS_CXX17_OVERALIGN) || EIGEN_HAS_CXX17_OVERALIGN
#error "compile this file with EIGEN_HAS_CXX17_OVERALIGN=0 (see the comment above)"
#endif

#include <pcl/features/shot_lrf.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cloud/FlannKdTree.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "features/pcl/ParallelFeature.hpp"

namespace loopscope::core::features {

/// The frames of every keypoint of `input` (9 floats each, x, y, z axes), as the estimator's
/// initCompute() would make them with `radius`.
template <class PointT>
class ReferenceFrames {
 public:
  /// Computes them in chunks on `threads` threads; the error names `name`.
  static Result<ReferenceFrames> compute(const char* name, const typename pcl::PointCloud<PointT>::Ptr& input,
                                         const typename pcl::PointCloud<PointT>::Ptr& surface, double radius,
                                         int threads, const CancelToken& cancel) {
    ReferenceFrames f;
    f.rows_.assign(input->size() * 9, 0.f);
    // PCL's tree and order without its OpenMP region; sorted, as the estimator sets it to be.
    auto tree = pcl::make_shared<FlannKdTree<PointT>>(true);
    tree->setInputCloud(surface);
    auto make = [&](std::size_t, std::size_t) {
      auto l = pcl::make_shared<pcl::SHOTLocalReferenceFrameEstimation<PointT, pcl::ReferenceFrame>>();
      l->setRadiusSearch(radius);
      l->setInputCloud(input);
      l->setSearchSurface(surface);
      l->setSearchMethod(tree);
      return l;
    };
    auto field = [](const pcl::ReferenceFrame& r) { return r.rf; };
    if (!computeChunked<pcl::ReferenceFrame>(input->size(), threads, 9, make, field, f.rows_.data(), cancel)) {
      if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, std::string(name) + ": cancelled");
      return makeError(ErrorCode::Internal,
                       std::string(name) + " failed: PCL returned no reference frames (check the radius)");
    }
    return f;
  }

  /// Keypoints [begin, end), for setInputReferenceFrames on that chunk's estimator.
  pcl::PointCloud<pcl::ReferenceFrame>::Ptr chunk(std::size_t begin, std::size_t end) const {
    auto out = pcl::make_shared<pcl::PointCloud<pcl::ReferenceFrame>>();
    out->resize(end - begin);
    for (std::size_t i = begin; i < end; ++i) std::copy_n(rows_.data() + 9 * i, 9, (*out)[i - begin].rf);
    return out;
  }

 private:
  std::vector<float> rows_;
};

}  // namespace loopscope::core::features
