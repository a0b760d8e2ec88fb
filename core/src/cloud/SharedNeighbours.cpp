#include "cloud/SharedNeighbours.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "cloud/CancelScope.hpp"
#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"

namespace loopscope::core {
namespace {

std::shared_ptr<const SharedNeighbours> build(const Cloud& cloud, double radius, std::size_t maxEntries,
                                              const CancelToken& cancel) {
  const auto xyz = pcl_convert::toXYZ(cloud);
  // Outside any scope's lists: this tree searches. Its queries answer nothing once `cancel` is
  // set, and the lists are then dropped (checked after every query).
  const SharedNeighboursScope none{SharedNeighboursList{}};
  const CancelScope cancellable(cancel);
  NanoKdTree<pcl::PointXYZ> tree(true);
  tree.setInputCloud(xyz);
  const std::size_t n = xyz->size();
  // Chunks of consecutive points, each filling its own part, joined in order.
  struct Part {
    std::vector<std::size_t> counts;
    pcl::Indices indices;
    std::vector<float> sqrDistances;
  };
  const std::size_t chunks = std::max<std::size_t>(1, std::min<std::size_t>(64, n / 256));
  std::vector<Part> parts(chunks);
  std::atomic<std::size_t> total{0};
  std::atomic<bool> stop{false};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    pcl::Indices nn;
    std::vector<float> d2;
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      Part& part = parts[c];
      const std::size_t begin = n * c / chunks, end = n * (c + 1) / chunks;
      part.counts.reserve(end - begin);
      for (std::size_t i = begin; i < end; ++i) {
        if (stop.load(std::memory_order_relaxed)) return;
        const int found = tree.radiusSearch((*xyz)[i], radius, nn, d2);
        part.counts.push_back(static_cast<std::size_t>(found));
        part.indices.insert(part.indices.end(), nn.begin(), nn.end());
        part.sqrDistances.insert(part.sqrDistances.end(), d2.begin(), d2.end());
        if (total.fetch_add(nn.size(), std::memory_order_relaxed) + nn.size() > maxEntries || cancel.cancelled()) {
          stop = true;
        }
      }
    }
  });
  if (stop.load()) return nullptr;
  std::vector<std::size_t> offsets;
  offsets.reserve(n + 1);
  offsets.push_back(0);
  pcl::Indices indices;
  std::vector<float> sqrDistances;
  indices.reserve(total.load());
  sqrDistances.reserve(total.load());
  for (Part& p : parts) {
    for (std::size_t k : p.counts) offsets.push_back(offsets.back() + k);
    indices.insert(indices.end(), p.indices.begin(), p.indices.end());
    sqrDistances.insert(sqrDistances.end(), p.sqrDistances.begin(), p.sqrDistances.end());
    p = Part{};
  }
  TreePoints points;
  points.pack(*xyz, nullptr);
  return std::make_shared<const SharedNeighbours>(std::move(points), radius, std::move(offsets), std::move(indices),
                                                  std::move(sqrDistances));
}

}  // namespace

std::shared_ptr<const SharedNeighbours> buildSharedNeighbours(const Cloud& cloud, double radius, std::size_t maxEntries,
                                                              const CancelToken& cancel) {
  if (cloud.empty() || !(radius > 0.0)) return nullptr;
  try {
    return build(cloud, radius, maxEntries, cancel);
  } catch (const std::bad_alloc&) {
    return nullptr;  // an optimisation only: the trees search
  }
}

}  // namespace loopscope::core
