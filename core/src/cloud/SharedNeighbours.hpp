#pragma once
// Private to core: the sorted radius neighbours of every point of one cloud at one radius, made
// once and answered to every NanoKdTree built on the same points while a SharedNeighboursScope
// holding them is alive on the thread that gives the tree its cloud.
//
// Why: the repeatability protocol runs eight detectors on each perturbed copy of a submap, and
// six of them search the same cloud at the same radius (the four Harris3D responses, Harris6D
// and SUSAN at 4 resolutions, ISS's non-maximum radius): each asks every point's neighbours, the
// response step and the non-maximum step once each, on a tree of its own. PCL cannot share them
// (every class builds and queries its own tree). The lists here are made by the same NanoKdTree
// code on the same packed points, so an answer from them is the answer the tree would give, in
// the same order: the detectors' bits do not change (tests compare with the tree).
//
// A tree uses the lists only when its packed points equal theirs (the finite points, in the same
// order, compared in full when the tree is given its cloud), its results are sorted, the radius
// is at most theirs (a smaller radius is answered by a prefix of each list), and the query point
// is one of the tree's own cloud's points (PCL queries by index or by a reference into its input
// cloud). Every other query searches the tree. The lists hold the points' coordinates as they
// were when made: a cloud changed in place after a tree was given it is not one to use them on
// (no caller here does; PCL re-gives a tree its cloud only when the pointer changes).
#include <pcl/point_cloud.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <vector>

#include "cloud/SharedNeighboursFwd.hpp"
#include "cloud/TreePoints.hpp"

namespace loopscope::core {

class SharedNeighbours {
 public:
  /// Lists for `points` (a tree's packed points) at `radius`: `offsets` has one entry per cloud
  /// point plus one, so cloud index i owns [offsets[i], offsets[i + 1]) of `indices` and `sqrDistances`.
  SharedNeighbours(TreePoints points, double radius, std::vector<std::size_t> offsets, pcl::Indices indices,
                   std::vector<float> sqrDistances)
      : points_(std::move(points)),
        radius_(radius),
        offsets_(std::move(offsets)),
        indices_(std::move(indices)),
        sqrDistances_(std::move(sqrDistances)) {}

  double radius() const { return radius_; }
  std::size_t cloudSize() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  std::size_t entries() const { return indices_.size(); }
  bool samePoints(const TreePoints& p) const { return p.original == points_.original && p.xyz == points_.xyz; }

  /// The neighbours of cloud point `i` within `radius` (at most the lists' own), the first
  /// `max_nn` of them (all when 0), as the sorted tree returns them. Returns their count, or -1
  /// when only the tree can tell (below).
  ///
  /// Sorted by distance, the neighbours within a smaller radius are a prefix of the list: those
  /// closer than the tree's own bound for that radius (float(radius^2), strictly). One exception:
  /// nanoflann prunes a branch when its float lower bound on the branch's distance, updated level
  /// by level (bound + cut - previous cut, each term at most the new bound), exceeds the search's
  /// bound. Its rounding, at most 3 float epsilons of the bound per level, can prune a point whose
  /// distance is just below a smaller radius's bound, which the larger search kept: such a point
  /// is within 20 x 3 x 6e-8 = 4e-6 of the bound (relative) on a tree 20 levels deep (10^7
  /// points). When the prefix's last distance is within 1e-4 of the bound (25 times that), the
  /// tree is asked instead.
  int copy(std::size_t i, double radius, unsigned int max_nn, pcl::Indices& k_indices,
           std::vector<float>& k_sqr_distances) const {
    const auto b = sqrDistances_.begin() + static_cast<std::ptrdiff_t>(offsets_[i]);
    auto e = sqrDistances_.begin() + static_cast<std::ptrdiff_t>(offsets_[i + 1]);
    if (radius != radius_) {
      const auto bound = static_cast<float>(radius * radius);
      e = std::lower_bound(b, e, bound);
      if (e != b && *(e - 1) >= bound * (1.f - 1e-4f)) return -1;
    }
    std::size_t n = static_cast<std::size_t>(e - b);
    if (max_nn > 0) n = std::min<std::size_t>(n, max_nn);
    const auto ib = indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[i]);
    k_indices.assign(ib, ib + static_cast<std::ptrdiff_t>(n));
    k_sqr_distances.assign(b, b + static_cast<std::ptrdiff_t>(n));
    return static_cast<int>(n);
  }

 private:
  TreePoints points_;
  double radius_;
  std::vector<std::size_t> offsets_;
  pcl::Indices indices_;
  std::vector<float> sqrDistances_;
};

/// The lists of the innermost SharedNeighboursScope on this thread whose points are `points`.
inline SharedNeighboursList matchingSharedNeighbours(const TreePoints& points) {
  SharedNeighboursList out;
  for (const auto& l : SharedNeighboursScope::current()) {
    if (l && l->samePoints(points)) out.push_back(l);
  }
  return out;
}

}  // namespace loopscope::core
