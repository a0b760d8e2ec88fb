#pragma once
// Private to core: PCL's default search tree (pcl::search::KdTree, FLANN's single kd-tree with 15
// points a leaf) answering single-point queries without an OpenMP region.
//
// Where a PCL class makes its own tree (a SHOT / USC reference frame estimator given none), its
// neighbours come in that tree's order and its sums over them follow it, so only the same FLANN
// tree gives the same bits. PCL's KdTreeFLANN asks FLANN for every single-point query through
// the batch interface, which opens an OpenMP parallel region; in Debian's build each region ends
// in a futex system call (NanoKdTree.hpp). This builds the same FLANN index over the same
// coordinates (the finite points, in cloud or indices order) and searches it with FLANN's own
// result sets and copy, as PCL's radius and k-NN searches do, one query at a time: the same
// neighbours in the same order with the same squared distances (tested against PCL's tree).
//
// A tree made inside a CancelScope answers no neighbours once that scope's token is set.
#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/algorithms/nn_index.h>
#include <flann/util/result_set.h>
#include <pcl/point_cloud.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "cloud/NeighbourKeys.hpp"
#include "cloud/TreePoints.hpp"

namespace loopscope::core {

template <class PointT>
class FlannKdTree : public pcl::search::KdTree<PointT> {
  using Base = pcl::search::KdTree<PointT>;
  using Index = flann::KDTreeSingleIndex<flann::L2_Simple<float>>;

 public:
  using typename Base::PointCloudConstPtr;
  using IndicesConstPtr = pcl::IndicesConstPtr;
  using Base::nearestKSearch;
  using Base::radiusSearch;

  /// Unsorted by default, as the tree a PCL feature makes for itself.
  explicit FlannKdTree(bool sorted = false) : Base(sorted) {}
  FlannKdTree(const FlannKdTree&) = delete;  // the index points into points_
  FlannKdTree& operator=(const FlannKdTree&) = delete;

  void setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices = IndicesConstPtr()) override {
    this->input_ = cloud;
    this->indices_ = indices;
    index_.reset();
    if (!points_.load(cloud, indices, scope_)) return;
    index_ = std::make_unique<Index>(flann::Matrix<float>(points_.xyz.data(), points_.size(), 3),
                                     flann::KDTreeSingleIndexParams(15));
    index_->buildIndex();
  }

  /// PCL's frame estimator sets sorted results on the tree it is given, from every chunk at once
  /// on a shared tree: a tree that already sorts that way is left alone (no write to race).
  void setSortedResults(bool sorted) override {
    if (sorted != this->sorted_results_) Base::setSortedResults(sorted);
  }

  int radiusSearch(const PointT& point, double radius, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override {
    if (!scope_.begin(static_cast<bool>(index_), point, k_indices, k_sqr_distances)) return 0;
    const float q[3] = {point.x, point.y, point.z};
    const auto r2 = static_cast<float>(radius * radius);
    const flann::SearchParams params(-1, 0.f, this->sorted_results_);
    if (max_nn == 0 || max_nn >= points_.size()) {  // PCL: every neighbour in the radius
      flann::RadiusResultSet<float> found(r2);
      index_->findNeighbors(found, q, params);
      if (!this->sorted_results_) return copyOut(found, found.size(), false, k_indices, k_sqr_distances);
      return sortedOut(found, r2, k_indices, k_sqr_distances);
    }
    flann::KNNRadiusResultSet<float> found(r2, max_nn);
    index_->findNeighbors(found, q, params);
    return copyOut(found, std::min<std::size_t>(found.size(), max_nn), this->sorted_results_, k_indices,
                   k_sqr_distances);
  }

  int nearestKSearch(const PointT& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    if (!scope_.begin(index_ && k > 0, point, k_indices, k_sqr_distances)) return 0;
    const float q[3] = {point.x, point.y, point.z};
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(k), points_.size());
    const flann::SearchParams params(-1, 0.f);  // sorted, as PCL's k-NN search
    if (n > KNN_HEAP_THRESHOLD) {               // FLANN's choice of result set for this k
      flann::KNNResultSet2<float> found(n);
      index_->findNeighbors(found, q, params);
      return copyOut(found, std::min(found.size(), n), true, k_indices, k_sqr_distances);
    }
    flann::KNNSimpleResultSet<float> found(n);
    index_->findNeighbors(found, q, params);
    return copyOut(found, std::min(found.size(), n), true, k_indices, k_sqr_distances);
  }

  /// Points in the tree (the finite ones of the cloud or of its indices).
  std::size_t size() const { return points_.size(); }

 private:
  /// The first `n` of `found` (FLANN's copy, sorted or in search order) as cloud indices.
  template <class ResultSet>
  int copyOut(ResultSet& found, std::size_t n, bool sorted, pcl::Indices& k_indices,
              std::vector<float>& k_sqr_distances) const {
    thread_local std::vector<std::size_t> idx;
    idx.resize(n);
    k_sqr_distances.resize(n);
    if (n > 0) found.copy(idx.data(), k_sqr_distances.data(), n, sorted);
    k_indices.resize(n);
    for (std::size_t i = 0; i < n; ++i) k_indices[i] = points_.original[idx[i]];
    return static_cast<int>(n);
  }

  /// All of `found` (distances below `bound`) in FLANN's sorted order (NeighbourKeys.hpp: the same
  /// order, faster).
  int sortedOut(flann::RadiusResultSet<float>& found, float bound, pcl::Indices& k_indices,
                std::vector<float>& k_sqr_distances) const {
    thread_local std::vector<std::uint64_t> keys;
    thread_local std::vector<std::size_t> idx;
    thread_local std::vector<float> d2;
    const std::size_t n = found.size();
    idx.resize(n);
    d2.resize(n);
    if (n > 0) found.copy(idx.data(), d2.data(), n, false);
    keys.resize(n);
    for (std::size_t i = 0; i < n; ++i) keys[i] = neighbourKey(d2[i], static_cast<std::uint32_t>(idx[i]));
    sortNeighbourKeys(keys, 0, bound);
    return keysOut(keys, points_.original, k_indices, k_sqr_distances);
  }

  TreePoints points_;  ///< FLANN's dataset
  std::unique_ptr<Index> index_;
  TreeScope scope_;
};

}  // namespace loopscope::core
