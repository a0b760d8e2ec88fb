// 3DSC and USC on Debian's precompiled PCL instantiations, parallel over keypoints in TBB
// chunks (ParallelFeature.hpp), bit-identical to one single-threaded PCL compute().
//
// 3DSC reproducibility: PCL 1.13's ShapeContext3DEstimation draws each keypoint's reference
// x-axis from a member std::mt19937 (seeded 12345 unless constructed with random = true) that
// keeps running from keypoint to keypoint, so a descriptor depends on how many keypoints were
// described before it by the same estimator. We always use a fresh estimator seeded with
// ShapeContextSettings::seed (default 12345, PCL's own), so a call is reproducible, and every
// parallel chunk fast-forwards its generator by the draws the single-threaded run would have
// made before the chunk's first keypoint: 3 per keypoint that reaches the x-axis step (finite
// point, a neighbour within the radius, finite normal at the nearest neighbour; 3dsc.hpp
// computePoint). The same draws are replayed (not discard()ed) so the distribution's
// behaviour at the boundaries is reproduced exactly.
//
// Speed: both descriptors weight every neighbour of a keypoint by 1 / (number of surface
// points within the point-density radius of that neighbour), and PCL runs that radius search
// afresh for every (keypoint, neighbour) pair: with a 15 r support that is ~700 searches per
// keypoint, most of them for points already counted for an overlapping keypoint. The parallel
// path therefore gives PCL a search tree that remembers each surface point's density count
// (DensityCountingTree). PCL 1.13 uses only the count of that search (3dsc.hpp / usc.hpp
// computePoint), so the descriptors stay bit-identical to PCL's own single-threaded compute()
// on the same (uncached) tree, which the tests check.
#include <pcl/common/point_tests.h>
#include <pcl/features/3dsc.h>
#include <pcl/features/usc.h>

#include <algorithm>
#include <atomic>
#include <vector>

#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "features/pcl/ParallelFeature.hpp"
#include "features/pcl/ReferenceFrames.hpp"

namespace loopscope::core::features {
namespace {

using Sc3d = pcl::ShapeContext3DEstimation<pcl::PointXYZ, pcl::Normal, pcl::ShapeContext1980>;
using Usc = pcl::UniqueShapeContext<pcl::PointXYZ, pcl::UniqueShapeContext1960, pcl::ReferenceFrame>;

/// Gives access to PCL's generator (protected members) to seed and fast-forward it.
class SeekableSc3d : public Sc3d {
 public:
  void seek(unsigned seed, std::size_t draws) {
    rng_.seed(seed);
    for (std::size_t i = 0; i < draws; ++i) (void)rnd();
  }
};

/// A kd-tree over the surface that answers the point-density query (a radius search of exactly
/// `densityRadius` around a surface point, by index) from a per-point cache of counts. The
/// first query of a point runs the real search; later queries, from any thread, reuse its
/// count. The returned index / distance vectors have the right length but unspecified
/// contents: PCL's 3DSC and USC read only the count. Every other search goes to the kd-tree.
class DensityCountingTree : public NanoKdTree<pcl::PointXYZ> {
 public:
  explicit DensityCountingTree(double densityRadius)
      : NanoKdTree<pcl::PointXYZ>(false), densityRadius_(densityRadius) {}

  void setInputCloud(const PointCloudConstPtr& cloud, const IndicesConstPtr& indices = IndicesConstPtr()) override {
    NanoKdTree<pcl::PointXYZ>::setInputCloud(cloud, indices);
    counts_ = std::vector<std::atomic<int>>(cloud ? cloud->size() : 0);
    for (auto& c : counts_) c.store(-1, std::memory_order_relaxed);
  }

  int radiusSearch(const PointCloud& cloud, pcl::index_t index, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override {
    const bool densityQuery = &cloud == input_.get() && radius == densityRadius_ && max_nn == 0 && index >= 0 &&
                              static_cast<std::size_t>(index) < counts_.size();
    if (!densityQuery)
      return NanoKdTree<pcl::PointXYZ>::radiusSearch(cloud, index, radius, k_indices, k_sqr_distances, max_nn);
    auto& slot = counts_[static_cast<std::size_t>(index)];
    int n = slot.load(std::memory_order_relaxed);
    if (n < 0) {
      n = NanoKdTree<pcl::PointXYZ>::radiusSearch(cloud, index, radius, k_indices, k_sqr_distances, 0);
      slot.store(n, std::memory_order_relaxed);  // racing threads store the same count
      return n;
    }
    k_indices.resize(static_cast<std::size_t>(n));
    k_sqr_distances.resize(static_cast<std::size_t>(n));
    return n;
  }

 private:
  double densityRadius_;
  mutable std::vector<std::atomic<int>> counts_;
};

Status failed(const char* what, const std::string& why) {
  return makeError(ErrorCode::Internal, std::string(what) + " failed: " + why);
}

}  // namespace

Result<RawDescriptors> describe3dsc(const Cloud& cloud, const std::vector<int>& keypoints,
                                    const ShapeContextSettings& s, bool parallel, int threads,
                                    const CancelToken& cancel) {
  constexpr int kDim = 1980;
  RawDescriptors raw;
  raw.allocate(keypoints.size(), kDim);  // appendRows writes every row
  auto surface = pcl_convert::toXYZ(cloud);
  auto normals = pcl_convert::toNormals(cloud);
  auto input = selectPoints(*surface, keypoints);
  const auto seed = static_cast<unsigned>(s.seed);
  auto configure = [&](SeekableSc3d& e) {
    e.setInputCloud(input);
    e.setSearchSurface(surface);
    e.setInputNormals(normals);
    e.setRadiusSearch(s.radiusM);
    e.setMinimalRadius(s.minRadiusM);
    e.setPointDensityRadius(s.pointDensityRadiusM);
  };
  auto field = [](const pcl::ShapeContext1980& p) { return p.descriptor; };
  try {
    if (!parallel) {
      SeekableSc3d e;
      e.seek(seed, 0);
      configure(e);
      e.setSearchMethod(pcl::make_shared<NanoKdTree<pcl::PointXYZ>>(false));  // no density cache
      pcl::PointCloud<pcl::ShapeContext1980> out;
      e.compute(out);
      if (out.size() != keypoints.size()) return failed("3DSC", "PCL returned no descriptors (check the radii)");
      appendRows(out, kDim, field, raw.values.data());
      return raw;
    }
    auto tree = pcl::make_shared<DensityCountingTree>(s.pointDensityRadiusM);
    tree->setInputCloud(surface);
    // Draws before each keypoint: the same search PCL does (Feature::searchForNeighbors on the
    // same tree), then 3 draws when computePoint reaches the x-axis.
    std::vector<std::size_t> drawsBefore(keypoints.size() + 1, 0);
    // When every normal is finite the search decides nothing: a keypoint is a surface point, so
    // its radius search finds at least itself, and whichever neighbour is nearest has a finite
    // normal. Then the draws follow from the keypoint being finite, without a second radius
    // search per keypoint (the pre-pass below was ~15 % of the parallel run's work).
    const bool normalsFinite =
        std::all_of(normals->begin(), normals->end(), [](const pcl::Normal& q) { return pcl::isNormalFinite(q); });
    if (normalsFinite && s.radiusM > 0.0) {
      for (std::size_t i = 0; i < keypoints.size(); ++i)
        drawsBefore[i + 1] = drawsBefore[i] + (pcl::isFinite((*input)[i]) ? 3 : 0);
    } else {
      std::vector<std::uint8_t> draws(keypoints.size(), 0);
      tbb::task_arena arena(std::max(1, threads));
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keypoints.size()), [&](const auto& r) {
          pcl::Indices nn;
          std::vector<float> d2;
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            if (!pcl::isFinite((*input)[i])) continue;
            if (tree->radiusSearch(*input, static_cast<pcl::index_t>(i), s.radiusM, nn, d2, 0) == 0) continue;
            const auto best = std::distance(d2.begin(), std::min_element(d2.begin(), d2.end()));
            if (pcl::isNormalFinite((*normals)[static_cast<std::size_t>(nn[static_cast<std::size_t>(best)])]))
              draws[i] = 3;
          }
        });
      });
      for (std::size_t i = 0; i < keypoints.size(); ++i) drawsBefore[i + 1] = drawsBefore[i] + draws[i];
    }
    auto make = [&](std::size_t begin, std::size_t) {
      auto e = pcl::make_shared<SeekableSc3d>();
      e->seek(seed, drawsBefore[begin]);
      configure(*e);
      e->setSearchMethod(tree);
      return e;
    };
    if (!computeChunked<pcl::ShapeContext1980>(keypoints.size(), threads, kDim, make, field, raw.values.data(),
                                               cancel)) {
      if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "3DSC: cancelled");
      return failed("3DSC", "PCL returned no descriptors (check the radii)");
    }
  } catch (const std::exception& e) {
    return failed("3DSC", e.what());
  }
  return raw;
}

Result<RawDescriptors> describeUsc(const Cloud& cloud, const std::vector<int>& keypoints, const UscSettings& s,
                                   bool parallel, int threads, const CancelToken& cancel) {
  constexpr int kDim = 1960;
  RawDescriptors raw;
  raw.allocate(keypoints.size(), kDim);  // appendRows writes every row
  auto surface = pcl_convert::toXYZ(cloud);
  auto input = selectPoints(*surface, keypoints);
  auto configure = [&](Usc& e) {
    e.setInputCloud(input);
    e.setSearchSurface(surface);
    e.setRadiusSearch(s.radiusM);
    e.setMinimalRadius(s.minRadiusM);
    e.setPointDensityRadius(s.pointDensityRadiusM);
    e.setLocalRadius(s.localRadiusM);
  };
  auto field = [](const pcl::UniqueShapeContext1960& p) { return p.descriptor; };
  try {
    if (!parallel) {
      Usc e;
      configure(e);
      e.setSearchMethod(pcl::make_shared<NanoKdTree<pcl::PointXYZ>>(false));  // no density cache
      pcl::PointCloud<pcl::UniqueShapeContext1960> out;
      e.compute(out);
      if (out.size() != keypoints.size()) return failed("USC", "PCL returned no descriptors (check the radii)");
      appendRows(out, kDim, field, raw.values.data());
      return raw;
    }
    auto tree = pcl::make_shared<DensityCountingTree>(s.pointDensityRadiusM);
    tree->setInputCloud(surface);
    // The frames once, not per chunk (ReferenceFrames.hpp).
    const auto frames = ReferenceFrames<pcl::PointXYZ>::compute("USC", input, surface, s.localRadiusM, threads, cancel);
    if (!frames) return frames.status();
    auto make = [&](std::size_t begin, std::size_t end) {
      auto e = pcl::make_shared<Usc>();
      configure(*e);
      e->setSearchMethod(tree);
      e->setInputReferenceFrames(frames->chunk(begin, end));
      return e;
    };
    if (!computeChunked<pcl::UniqueShapeContext1960>(keypoints.size(), threads, kDim, make, field, raw.values.data(),
                                                     cancel)) {
      if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "USC: cancelled");
      return failed("USC", "PCL returned no descriptors (check the radii)");
    }
  } catch (const std::exception& e) {
    return failed("USC", e.what());
  }
  return raw;
}

}  // namespace loopscope::core::features
