// FPFH of our own, bit-identical to PCL's (FpfhKernel.hpp says why and how).
#include "features/pcl/FpfhKernel.hpp"

#include <pcl/common/point_tests.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "cloud/SearchMeter.hpp"
#include "features/pcl/PairFeatures.hpp"

namespace loopscope::core::features::fpfh {
namespace {

constexpr int kBins = 11;                       // nr_bins_f1_, nr_bins_f2_, nr_bins_f3_
constexpr double kPi = 3.14159265358979323846;  // M_PI

/// static_cast<int>(std::floor(v)) clamped to [0, kBins) as PCL's x86-64 code computes it (a NaN
/// or out-of-range cast gives INT_MIN, so 0). No floor call: for 0 <= v < 2^31 it truncates.
inline int bin(double v) {
  if (!(v >= 0.0) || !(v < 2147483648.0)) return 0;
  const int h = static_cast<int>(v);
  return h >= kBins ? kBins - 1 : h;
}

/// One pair's three SPFH bins as PCL's computePointSPFHSignature takes them (zeros for a
/// degenerate pair), added to a point's bin counts.
inline void countPair(bool defined, float f1, float f2, float f3, std::uint32_t* counts) {
  const float dPi = 1.0f / (2.0f * static_cast<float>(kPi));  // d_pi_
  if (!defined) f1 = f2 = f3 = 0.f;
  ++counts[bin(kBins * ((f1 + kPi) * dPi))];
  ++counts[kBins + bin(kBins * ((f2 + 1.0) * 0.5))];
  ++counts[2 * kBins + bin(kBins * ((f3 + 1.0) * 0.5))];
}

/// pcl::computePairFeatures zeroes the points' and normals' w before it reads them.
struct PointsAndNormals {
  const pcl::PointCloud<pcl::PointXYZ>& surface;
  const pcl::PointCloud<pcl::Normal>& normals;
  Eigen::Vector4f point(pcl::index_t i) const {
    const auto& q = surface[static_cast<std::size_t>(i)];
    return {q.x, q.y, q.z, 0.f};
  }
  Eigen::Vector4f normal(pcl::index_t i) const {
    const auto& q = normals[static_cast<std::size_t>(i)];
    return {q.normal_x, q.normal_y, q.normal_z, 0.f};
  }
};

/// Buffers of one chunk of SPFH points.
struct ChunkScratch {
  pcl::Indices list;
  std::vector<float> dist;
  std::vector<std::uint32_t> counts;    ///< 33 bin counts per point of the chunk
  std::vector<std::uint32_t> size;      ///< each point's neighbour count
  std::vector<std::uint32_t> received;  ///< pairs a point got from the chunk's points before it
  std::vector<std::uint64_t> receivedSum;
};

/// The SPFH rows of the SPFH points at positions [a, b) of `points` (ascending; `position[i]` is
/// point i's position where `used[i]`), into `hist`.
///
/// PCL adds the same increment, 100 / (neighbours - 1), for every pair of a point, so a bin is
/// that increment added as many times as pairs fall in it, in any order: the SPFH needs the bin
/// counts only. And a pair gives the same bins both ways round wherever the source test picks the
/// same point (pfh::pairFeatures' sameReversed): so a pair of two points of the chunk is computed
/// once, by the first, and counted for both. The radius test is symmetric (the same float
/// squared distance either way), so a point gets from the points before it exactly the pairs its
/// own list names; that is checked (count and index sum), and a point where it fails is counted
/// from its own list alone.
void spfhChunk(const PointsAndNormals& pn, const pcl::search::Search<pcl::PointXYZ>& tree, double radius,
               const std::vector<pcl::index_t>& points, const std::vector<std::uint8_t>& used,
               const std::vector<int>& position, std::size_t a, std::size_t b, ChunkScratch& s,
               std::vector<std::uint8_t>& none, float* hist) {
  const std::size_t len = b - a;
  s.counts.assign(len * kLength, 0);
  s.size.assign(len, 0);
  s.received.assign(len, 0);
  s.receivedSum.assign(len, 0);
  for (std::size_t j = a; j < b; ++j) {
    const pcl::index_t p = points[j];
    const auto& pp = pn.surface[static_cast<std::size_t>(p)];
    if (!pcl::isFinite(pp) || tree.radiusSearch(pp, radius, s.list, s.dist, 0) == 0) {
      none[j] = 1;
      continue;
    }
    s.size[j - a] = static_cast<std::uint32_t>(s.list.size());
    std::uint32_t* own = s.counts.data() + (j - a) * kLength;
    const Eigen::Vector4f p1 = pn.point(p), n1 = pn.normal(p);
    std::uint32_t before = 0;
    std::uint64_t beforeSum = 0;
    for (const pcl::index_t q : s.list) {
      if (q == p) continue;
      const auto qi = static_cast<std::size_t>(q);
      const std::size_t jq = used[qi] ? static_cast<std::size_t>(position[qi]) : b;  // b: not in the chunk
      const bool inChunk = jq >= a && jq < b;
      if (inChunk && jq < j) {  // counted when that point was
        ++before;
        beforeSum += static_cast<std::uint64_t>(q);
        continue;
      }
      float f1 = 0.f, f2 = 0.f, f3 = 0.f;
      bool same = false;
      const Eigen::Vector4f p2 = pn.point(q), n2 = pn.normal(q);
      const bool defined = pfh::pairFeatures(p1, n1, p2, n2, f1, f2, f3, &same);
      countPair(defined, f1, f2, f3, own);
      if (!inChunk) continue;
      std::uint32_t* theirs = s.counts.data() + (jq - a) * kLength;
      if (same) {
        countPair(defined, f1, f2, f3, theirs);
      } else {
        float g1 = 0.f, g2 = 0.f, g3 = 0.f;
        const bool reversed = pfh::pairFeatures(p2, n2, p1, n1, g1, g2, g3);  // before g1..g3 are read
        countPair(reversed, g1, g2, g3, theirs);
      }
      ++s.received[jq - a];
      s.receivedSum[jq - a] += static_cast<std::uint64_t>(p);
    }
    if (before != s.received[j - a] || beforeSum != s.receivedSum[j - a]) {
      std::fill(own, own + kLength, 0u);  // not symmetric here: p's own list alone
      for (const pcl::index_t q : s.list) {
        if (q == p) continue;
        float f1 = 0.f, f2 = 0.f, f3 = 0.f;
        const bool defined = pfh::pairFeatures(p1, n1, pn.point(q), pn.normal(q), f1, f2, f3);
        countPair(defined, f1, f2, f3, own);
      }
    }
  }
  for (std::size_t j = a; j < b; ++j) {
    if (none[j]) continue;
    const float incr = 100.0f / static_cast<float>(s.size[j - a] - 1);
    const std::uint32_t* c = s.counts.data() + (j - a) * kLength;
    float* h = hist + j * kLength;
    for (int k = 0; k < kLength; ++k) {
      float v = 0.f;  // PCL's running sum of the same increment
      for (std::uint32_t t = 0; t < c[k]; ++t) v += incr;
      h[k] = v;
    }
  }
}

/// weightPointSPFHSignature over a keypoint's neighbours (their SPFH rows `row[i]`).
void weight(const std::vector<float>& hist, const std::vector<int>& row, const pcl::Indices& nn,
            const std::vector<float>& d2, float* out) {
  double sum[3] = {0.0, 0.0, 0.0};
  std::fill(out, out + kLength, 0.f);
  for (std::size_t i = 0; i < nn.size(); ++i) {
    if (d2[i] == 0) continue;
    const float w = 1.0f / d2[i];  // PCL weights by the squared distance
    const float* h = hist.data() + static_cast<std::size_t>(row[static_cast<std::size_t>(nn[i])]) * kLength;
    for (int f = 0; f < 3; ++f) {
      for (int b = f * kBins; b < (f + 1) * kBins; ++b) {
        const float v = h[b] * w;
        sum[f] += v;
        out[b] += v;
      }
    }
  }
  for (int f = 0; f < 3; ++f) {
    const double factor = sum[f] != 0 ? 100.0 / sum[f] : sum[f];  // the histograms sum to 100
    for (int b = f * kBins; b < (f + 1) * kBins; ++b) out[b] = static_cast<float>(out[b] * factor);
  }
}

}  // namespace

bool describeRows(const pcl::PointCloud<pcl::PointXYZ>& keypoints, const pcl::PointCloud<pcl::PointXYZ>& surface,
                  const pcl::PointCloud<pcl::Normal>& normals, const pcl::search::Search<pcl::PointXYZ>& tree,
                  double radius, int threads, const CancelToken& cancel, float* rows) {
  const std::size_t n = keypoints.size();
  std::vector<pcl::Indices> nn(n);
  std::vector<std::vector<float>> d2(n);
  // The caller's search meter on the workers too (their searches count as its), held by each task:
  // that reference also orders the workers' last use of it before the caller drops it.
  const std::shared_ptr<SearchMeter> meter = SearchMeter::current();
  tbb::task_arena arena(std::max(1, threads));
  // Each keypoint's support, searched once (PCL: twice).
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& r) {
      SearchMeterScope metered(meter);
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        if (cancel.cancelled()) return;
        if (!pcl::isFinite(keypoints[k]) || tree.radiusSearch(keypoints[k], radius, nn[k], d2[k], 0) == 0) {
          nn[k].clear();
          d2[k].clear();
        }
      }
    });
  });
  if (cancel.cancelled()) return false;
  // The points whose SPFH is needed, ascending (PCL's std::set order), and each one's row.
  std::vector<std::uint8_t> used(surface.size(), 0);
  for (const auto& list : nn)
    for (const pcl::index_t i : list) used[static_cast<std::size_t>(i)] = 1;
  std::vector<pcl::index_t> points;
  std::vector<int> row(surface.size(), 0);  // PCL's lookup: 0 where a point has no SPFH
  for (std::size_t i = 0; i < surface.size(); ++i) {
    if (!used[i]) continue;
    row[i] = static_cast<int>(points.size());
    points.push_back(static_cast<pcl::index_t>(i));
  }
  std::vector<float> hist(points.size() * kLength, 0.f);
  std::vector<std::uint8_t> none(points.size(), 0);
  // Chunks of consecutive SPFH points: a submap's points are stored scan line by scan line, so
  // most of a point's neighbours are in its chunk, and their pairs are computed once.
  const std::size_t workers = static_cast<std::size_t>(std::max(1, threads));
  const std::size_t chunk = std::max<std::size_t>(1024, (points.size() + 3 * workers - 1) / (3 * workers));
  const std::size_t chunks = (points.size() + chunk - 1) / chunk;
  const PointsAndNormals pn{surface, normals};
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      SearchMeterScope metered(meter);
      thread_local ChunkScratch scratch;
      for (std::size_t c = r.begin(); c != r.end(); ++c) {
        if (cancel.cancelled()) return;
        spfhChunk(pn, tree, radius, points, used, row, c * chunk, std::min(points.size(), (c + 1) * chunk), scratch,
                  none, hist.data());
      }
    });
  });
  if (cancel.cancelled()) return false;
  for (std::size_t j = 0; j < points.size(); ++j)
    if (none[j]) row[static_cast<std::size_t>(points[j])] = 0;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& r) {
      SearchMeterScope metered(meter);
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        float* out = rows + k * kLength;
        if (nn[k].empty()) {
          std::fill(out, out + kLength, std::numeric_limits<float>::quiet_NaN());
          continue;
        }
        weight(hist, row, nn[k], d2[k], out);
      }
    });
  });
  return !cancel.cancelled();
}

}  // namespace loopscope::core::features::fpfh
