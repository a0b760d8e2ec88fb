#pragma once
// Private to core: an exact 3D kd-tree (nanoflann) behind PCL's search interface, used for
// every neighbour search of loopscope and of the PCL classes we hand it to.
//
// Why not pcl::search::KdTree (FLANN): Debian's PCL 1.13 is built with OpenMP, and FLANN opens
// an OpenMP parallel region (num_threads(1)) for every single-point query. Each region ends in
// a futex wake system call, so every radius search of a normal, keypoint or descriptor paid a
// syscall: a quarter of the study's CPU time was system time (strace: ~28,000 futex calls a
// second). nanoflann answers the same exact queries without a parallel region.
//
// Same results as FLANN's exact single-index tree: squared distances in float summed over
// x, y, z, points strictly inside the radius, non-finite points left out of the tree, indices
// into the cloud (also when built on a subset). Neighbour order: k-NN ascending by distance;
// radius results ascending by (distance, index) when sorted results are asked for, else in
// tree order — deterministic, like FLANN's, but a different order, so sums over neighbours
// may differ from PCL's default tree in the last bits.
//
// A tree made inside a CancelScope answers no neighbours once that scope's token is set, so
// the PCL loop using it drains at once (CancelScope.hpp).
#include <pcl/point_cloud.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <nanoflann.hpp>
#include <utility>
#include <vector>

#include "cloud/NeighbourKeys.hpp"
#include "cloud/SharedNeighbours.hpp"
#include "cloud/TreePoints.hpp"

namespace loopscope::core {

template <class PointT>
class NanoKdTree : public pcl::search::KdTree<PointT> {
  using Base = pcl::search::KdTree<PointT>;

 public:
  using Ptr = std::shared_ptr<NanoKdTree<PointT>>;
  using typename Base::PointCloudConstPtr;
  using IndicesConstPtr = pcl::IndicesConstPtr;
  using Base::nearestKSearch;
  using Base::radiusSearch;

  explicit NanoKdTree(bool sorted = true) : Base(sorted) {}
  NanoKdTree(const NanoKdTree&) = delete;  // the adaptor points at this object
  NanoKdTree& operator=(const NanoKdTree&) = delete;

  void setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices = IndicesConstPtr()) override {
    this->input_ = cloud;
    this->indices_ = indices;
    index_.reset();
    shared_.clear();
    if (!points_.load(cloud, indices, scope_)) return;
    index_ = std::make_unique<Index>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));  // builds
    shared_ = matchingSharedNeighbours(points_);
  }

  int nearestKSearch(const PointT& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    if (!scope_.begin(index_ && k > 0, point, k_indices, k_sqr_distances)) return 0;
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(k), points_.size());
    std::vector<std::uint32_t> idx(n);
    k_sqr_distances.resize(n);
    const float q[3] = {point.x, point.y, point.z};
    const std::size_t found = index_->knnSearch(q, n, idx.data(), k_sqr_distances.data());
    k_sqr_distances.resize(found);
    k_indices.resize(found);
    for (std::size_t i = 0; i < found; ++i) k_indices[i] = points_.original[idx[i]];
    return static_cast<int>(found);
  }

  /// PCL's frame estimator sets sorted results on the tree it is given, from every chunk at once
  /// on a shared tree: a tree that already sorts that way is left alone (no write to race).
  void setSortedResults(bool sorted) override {
    if (sorted != this->sorted_results_) Base::setSortedResults(sorted);
  }

  int radiusSearch(const PointT& point, double radius, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override {
    if (!scope_.begin(index_ && radius > 0.0, point, k_indices, k_sqr_distances)) return 0;
    if (const SharedNeighbours* lists = sharedFor(point, radius)) {
      const int n = lists->copy(static_cast<std::size_t>(&point - this->input_->data()), radius, max_nn, k_indices,
                                k_sqr_distances);
      if (n >= 0) return n;  // else too close to call from the lists: searched
    }
    thread_local std::vector<std::pair<std::uint32_t, float>> found;
    found.clear();
    const float q[3] = {point.x, point.y, point.z};
    const auto bound = static_cast<float>(radius * radius);  // nanoflann keeps distances below it
    nanoflann::RadiusResultSet<float, std::uint32_t> result(bound, found);
    index_->findNeighbors(result, q, nanoflann::SearchParams(32, 0.f, false));
    if (this->sorted_results_) {
      sortedOut(found, max_nn, bound, k_indices, k_sqr_distances);
      return static_cast<int>(k_indices.size());
    }
    if (max_nn > 0 && found.size() > max_nn) {
      // The max_nn closest, as FLANN's bounded radius search.
      auto closer = [](const auto& a, const auto& b) {
        return a.second < b.second || (a.second == b.second && a.first < b.first);
      };
      std::nth_element(found.begin(), found.begin() + max_nn, found.end(), closer);
      found.resize(max_nn);
    }
    k_indices.resize(found.size());
    k_sqr_distances.resize(found.size());
    for (std::size_t i = 0; i < found.size(); ++i) {
      k_indices[i] = points_.original[found[i].first];
      k_sqr_distances[i] = found[i].second;
    }
    return static_cast<int>(found.size());
  }

  /// Points in the tree (the finite ones of the cloud or of its indices).
  std::size_t size() const { return points_.size(); }

 private:
  static constexpr std::size_t kLeafSize = 10;

  /// nanoflann's dataset interface over the packed coordinates.
  struct Adaptor {
    const NanoKdTree* tree;
    std::size_t kdtree_get_point_count() const { return tree->points_.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const { return tree->points_.xyz[3 * i + dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor, float>, Adaptor, 3,
                                                    std::uint32_t>;

  /// `found` ascending by (distance, tree index), the first `max_nn` of them (all when 0), into the
  /// outputs (NeighbourKeys.hpp).
  void sortedOut(const std::vector<std::pair<std::uint32_t, float>>& found, unsigned int max_nn, float bound,
                 pcl::Indices& k_indices, std::vector<float>& k_sqr_distances) const {
    thread_local std::vector<std::uint64_t> keys;
    keys.resize(found.size());
    for (std::size_t i = 0; i < found.size(); ++i) keys[i] = neighbourKey(found[i].second, found[i].first);
    sortNeighbourKeys(keys, max_nn, bound);
    keysOut(keys, points_.original, k_indices, k_sqr_distances);
  }

  /// The shared lists that answer a sorted query within `radius` of `point`, when it is one of
  /// the input cloud's own points (SharedNeighbours.hpp), else null.
  const SharedNeighbours* sharedFor(const PointT& point, double radius) const {
    if (shared_.empty() || !this->sorted_results_) return nullptr;
    const PointT* first = this->input_->data();
    const std::less<const PointT*> before;
    if (before(&point, first) || !before(&point, first + this->input_->size())) return nullptr;
    const SharedNeighbours* best = nullptr;  // the smallest lists that cover `radius`
    for (const auto& l : shared_) {
      if (l->radius() >= radius && l->cloudSize() == this->input_->size() && (!best || l->radius() < best->radius()))
        best = l.get();
    }
    return best;
  }

  TreePoints points_;
  SharedNeighboursList shared_;
  Adaptor adaptor_{this};
  std::unique_ptr<Index> index_;
  TreeScope scope_;
};

}  // namespace loopscope::core
