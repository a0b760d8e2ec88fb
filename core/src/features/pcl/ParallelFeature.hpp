#pragma once
// Private to core: runs a PCL feature estimator over the keypoints in chunks, in parallel
// (TBB), with output identical to one single-threaded compute() over all keypoints.
//
// Why identical: every chunk uses its own estimator (PCL keeps per-point scratch state in
// members) on the same input, normals and surface, and shares one pre-built search tree
// (PCL rebuilds the tree only when its input differs, and const radius searches are
// thread-safe, which PCL's own OMP classes rely on). Per-point results depend only on the
// point and the tree, except 3DSC's random x-axis, which the caller fast-forwards per chunk.
#include <pcl/point_cloud.h>
#include <pcl/search/kdtree.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <numeric>

#include "cloud/CancelScope.hpp"
#include "cloud/SearchMeter.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "loopscope/core/base/Progress.hpp"

namespace loopscope::core::features {

/// Copies PCL's descriptor array of each output point into RawDescriptors rows.
/// `field(point)` returns a pointer to `dim` floats.
template <class PointOut, class Field>
void appendRows(const pcl::PointCloud<PointOut>& out, int dim, Field field, float* dst) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::memcpy(dst + i * static_cast<std::size_t>(dim), field(out[i]), sizeof(float) * static_cast<std::size_t>(dim));
  }
}

/// Runs `make(begin, end)` estimators on chunks [begin, end) of `n` keypoints. `make` returns a
/// configured estimator (shared_ptr) whose input is the keypoint cloud; this sets the chunk
/// indices, computes, and writes rows to `dst`. Returns false if any chunk failed or `cancel` was
/// set (chunks it stopped left their rows unwritten).
template <class PointOut, class Make, class Field>
bool computeChunked(std::size_t n, int threads, int dim, Make make, Field field, float* dst,
                    const CancelToken& cancel) {
  if (n == 0) return true;
  const std::size_t chunks = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, threads)) * 8);
  std::atomic<bool> failed{false};
  // Trees an estimator makes on a worker thread stop and count as one made here would.
  const std::shared_ptr<SearchMeter> meter = SearchMeter::current();
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      SearchMeterScope metered(meter);
      CancelScope cancellable(cancel);
      for (std::size_t c = r.begin(); c != r.end(); ++c) {
        if (failed.load() || cancel.cancelled()) return;
        const std::size_t begin = n * c / chunks, end = n * (c + 1) / chunks;
        if (begin == end) continue;
        auto idx = pcl::make_shared<pcl::Indices>(end - begin);
        std::iota(idx->begin(), idx->end(), static_cast<pcl::index_t>(begin));
        auto est = make(begin, end);
        est->setIndices(idx);
        pcl::PointCloud<PointOut> part;
        try {
          est->compute(part);
        } catch (...) {
          failed = true;
          return;
        }
        if (part.size() != end - begin) {
          failed = true;
          return;
        }
        appendRows(part, dim, field, dst + begin * static_cast<std::size_t>(dim));
      }
    });
  });
  return !failed.load() && !cancel.cancelled();
}

/// Keypoint cloud: the submap points at `keypoints`, in that order.
template <class PointT>
typename pcl::PointCloud<PointT>::Ptr selectPoints(const pcl::PointCloud<PointT>& cloud,
                                                   const std::vector<int>& keypoints) {
  auto out = pcl::make_shared<pcl::PointCloud<PointT>>();
  out->reserve(keypoints.size());
  for (int i : keypoints) out->push_back(cloud[static_cast<std::size_t>(i)]);
  out->is_dense = false;
  return out;
}

}  // namespace loopscope::core::features
