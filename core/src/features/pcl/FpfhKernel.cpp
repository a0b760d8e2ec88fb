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

#include "features/pcl/PairFeatures.hpp"

namespace loopscope::core::features::fpfh {
namespace {

constexpr int kBins = 11;                       // nr_bins_f1_, nr_bins_f2_, nr_bins_f3_
constexpr double kPi = 3.14159265358979323846;  // M_PI

/// PCL's clamped bin of one feature value (already scaled to [0, kBins) in double).
inline int bin(double scaled) {
  int h = static_cast<int>(std::floor(scaled));
  if (h < 0) h = 0;
  if (h >= kBins) h = kBins - 1;
  return h;
}

/// computePointSPFHSignature: point `p`'s SPFH from its neighbours `nn` into `hist` (33 zeros).
void spfh(const pcl::PointCloud<pcl::PointXYZ>& surface, const pcl::PointCloud<pcl::Normal>& normals, pcl::index_t p,
          const pcl::Indices& nn, float* hist) {
  const float dPi = 1.0f / (2.0f * static_cast<float>(kPi));  // d_pi_
  const float incr = 100.0f / static_cast<float>(nn.size() - 1);
  // pcl::computePairFeatures zeroes the points' and normals' w before it reads them.
  const auto point = [&](pcl::index_t i) {
    const auto& q = surface[static_cast<std::size_t>(i)];
    return Eigen::Vector4f(q.x, q.y, q.z, 0.f);
  };
  const auto normal = [&](pcl::index_t i) {
    const auto& q = normals[static_cast<std::size_t>(i)];
    return Eigen::Vector4f(q.normal_x, q.normal_y, q.normal_z, 0.f);
  };
  const Eigen::Vector4f p1 = point(p), n1 = normal(p);
  for (const pcl::index_t q : nn) {
    if (q == p) continue;
    float f1 = 0.f, f2 = 0.f, f3 = 0.f;  // PCL's values for a degenerate pair
    if (!pfh::pairFeatures(p1, n1, point(q), normal(q), f1, f2, f3)) f1 = f2 = f3 = 0.f;
    hist[bin(kBins * ((f1 + kPi) * dPi))] += incr;
    hist[kBins + bin(kBins * ((f2 + 1.0) * 0.5))] += incr;
    hist[2 * kBins + bin(kBins * ((f3 + 1.0) * 0.5))] += incr;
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
  tbb::task_arena arena(std::max(1, threads));
  // Each keypoint's support, searched once (PCL: twice).
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& r) {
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
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        thread_local pcl::Indices list;
                        thread_local std::vector<float> dist;
                        for (std::size_t j = r.begin(); j != r.end(); ++j) {
                          if (cancel.cancelled()) return;
                          const auto& p = surface[static_cast<std::size_t>(points[j])];
                          if (!pcl::isFinite(p) || tree.radiusSearch(p, radius, list, dist, 0) == 0) {
                            none[j] = 1;
                            continue;
                          }
                          spfh(surface, normals, points[j], list, hist.data() + j * kLength);
                        }
                      });
  });
  if (cancel.cancelled()) return false;
  for (std::size_t j = 0; j < points.size(); ++j)
    if (none[j]) row[static_cast<std::size_t>(points[j])] = 0;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& r) {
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
