#pragma once
// Private to core: what the two search trees (NanoKdTree.hpp, FlannKdTree.hpp) share. The points
// a tree is built on: the finite ones of a cloud, or of its indices, in that order, packed as
// x, y, z with their cloud index (as PCL's tree leaves out the points its representation calls
// invalid). And the scope a tree was made in: a CancelScope's token, after which it answers no
// neighbours, and a SearchMeterScope's meter, which counts its queries.
#include <pcl/pcl_base.h>  // pcl::IndicesConstPtr
#include <pcl/point_cloud.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "cloud/CancelScope.hpp"
#include "cloud/SearchMeter.hpp"

namespace loopscope::core {

template <class PointT>
bool finitePoint(const PointT& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

class TreeScope {
 public:
  TreeScope() : cancel_(CancelScope::current()), meter_(SearchMeter::current()) {}
  bool stopped() const { return cancel_ && cancel_->cancelled(); }

  /// The start of a query: empties the outputs; false when there is nothing to answer (`askable`
  /// false: no tree built, or what the tree itself refuses, as NanoKdTree a radius or k that is not
  /// positive; a non-finite query point; the scope cancelled), else counts the query.
  template <class PointT>
  bool begin(bool askable, const PointT& query, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances) const {
    k_indices.clear();
    k_sqr_distances.clear();
    if (!askable || !finitePoint(query) || stopped()) return false;
    if (meter_) meter_->count();
    return true;
  }

 private:
  std::optional<CancelToken> cancel_;   ///< the CancelScope's token when the tree was made
  std::shared_ptr<SearchMeter> meter_;  ///< the SearchMeterScope's meter when the tree was made
};

struct TreePoints {
  std::vector<float> xyz;              ///< x, y, z of each point in the tree
  std::vector<pcl::index_t> original;  ///< its index in the cloud

  /// The finite points of `cloud` (of `indices` when given, in their order).
  template <class PointT>
  void pack(const pcl::PointCloud<PointT>& cloud, const pcl::Indices* indices) {
    const std::size_t n = indices ? indices->size() : cloud.size();
    xyz.clear();
    original.clear();
    xyz.reserve(3 * n);
    original.reserve(n);
    auto add = [&](pcl::index_t i) {
      const PointT& p = cloud[static_cast<std::size_t>(i)];
      if (!finitePoint(p)) return;
      xyz.insert(xyz.end(), {p.x, p.y, p.z});
      original.push_back(i);
    };
    if (indices) {
      for (auto i : *indices) add(i);
    } else {
      for (std::size_t i = 0; i < cloud.size(); ++i) add(static_cast<pcl::index_t>(i));
    }
  }
  /// The points of `cloud` (or of `indices`) for a new tree: true when there are any to build on
  /// and `scope` is not cancelled (a cancelled scope builds no tree: seconds on 10^7 points).
  template <class PointT>
  bool load(const std::shared_ptr<const pcl::PointCloud<PointT>>& cloud, const pcl::IndicesConstPtr& indices,
            const TreeScope& scope) {
    if (!cloud) {
      clear();
      return false;
    }
    pack(*cloud, indices.get());
    return size() > 0 && !scope.stopped();
  }
  std::size_t size() const { return original.size(); }
  void clear() {
    xyz.clear();
    original.clear();
  }
};

}  // namespace loopscope::core
