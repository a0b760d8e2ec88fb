#include "loopscope/core/cloud/CloudOps.hpp"

#include <pcl/features/normal_3d_omp.h>
#include <pcl/kdtree/kdtree_flann.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <numeric>
#include <thread>

#include "base/OmpThreads.hpp"
#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"

namespace loopscope::core {

Cloud removeNonFinite(const Cloud& cloud) {
  std::vector<int> keep;
  keep.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.points[i].allFinite()) keep.push_back(static_cast<int>(i));
  }
  if (keep.size() == cloud.size() && !cloud.isOrganized()) return cloud;
  return cloud.select(keep);
}

Result<Cloud> voxelDownsample(const Cloud& input, double leafM) {
  if (!(leafM > 0.0) || !std::isfinite(leafM)) {
    return makeError(ErrorCode::InvalidInput, "voxel leaf size must be a positive number of metres");
  }
  const Cloud cloud = removeNonFinite(input);
  if (cloud.empty()) return makeError(ErrorCode::Empty, "voxel filter: the cloud has no valid points");
  const Bounds b = computeBounds(cloud);
  const Eigen::Vector3d extent = (b.extent().cast<double>() / leafM).array() + 1.0;
  if ((extent.array() > 2.0e6).any()) {
    return makeError(ErrorCode::InvalidInput,
                     "voxel filter: leaf " + std::to_string(leafM) +
                         " m is too small for a cloud this large (more than 2e6 cells per axis)");
  }
  using Key = std::uint64_t;
  const Eigen::Vector3d origin = b.min.cast<double>();
  const std::uint64_t nx = static_cast<std::uint64_t>(extent.x()) + 1;
  const std::uint64_t ny = static_cast<std::uint64_t>(extent.y()) + 1;
  std::vector<std::pair<Key, int>> keyed(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d q = ((cloud.points[i].cast<double>() - origin) / leafM).array().floor();
    const Key key = static_cast<Key>(q.x()) + nx * (static_cast<Key>(q.y()) + ny * static_cast<Key>(q.z()));
    keyed[i] = {key, static_cast<int>(i)};
  }
  std::sort(keyed.begin(), keyed.end());  // ties broken by index: deterministic

  Cloud out;
  const bool color = cloud.hasColor();
  const bool normals = cloud.hasNormals();
  const bool intensity = cloud.hasIntensity();
  const bool valid = color && cloud.colorValid.size() == cloud.size();
  for (std::size_t start = 0; start < keyed.size();) {
    std::size_t end = start;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d rgbSum = Eigen::Vector3d::Zero();
    Eigen::Vector3d nSum = Eigen::Vector3d::Zero();
    double iSum = 0.0;
    int coloredCount = 0;
    while (end < keyed.size() && keyed[end].first == keyed[start].first) {
      const auto i = static_cast<std::size_t>(keyed[end].second);
      sum += cloud.points[i].cast<double>();
      if (color && cloud.isColored(i)) {
        rgbSum += Eigen::Vector3d(cloud.colors[i][0], cloud.colors[i][1], cloud.colors[i][2]);
        ++coloredCount;
      }
      if (normals && cloud.normals[i].allFinite()) nSum += cloud.normals[i].cast<double>();
      if (intensity) iSum += cloud.intensity[i];
      ++end;
    }
    const double count = static_cast<double>(end - start);
    out.points.push_back((sum / count).cast<float>());
    if (color) {
      const Eigen::Vector3d c = coloredCount > 0 ? Eigen::Vector3d(rgbSum / coloredCount) : Eigen::Vector3d::Zero();
      out.colors.push_back({static_cast<std::uint8_t>(std::lround(c.x())),
                            static_cast<std::uint8_t>(std::lround(c.y())),
                            static_cast<std::uint8_t>(std::lround(c.z()))});
      if (valid) out.colorValid.push_back(coloredCount > 0 ? 1 : 0);
    }
    if (normals) {
      const double len = nSum.norm();
      out.normals.push_back(len > 1e-9 ? Eigen::Vector3f((nSum / len).cast<float>())
                                       : Eigen::Vector3f::Constant(std::nanf("")));
    }
    if (intensity) out.intensity.push_back(static_cast<float>(iSum / count));
    start = end;
  }
  return out;
}

Result<double> voxelForMaxPoints(const Cloud& cloud, std::size_t maxPoints) {
  if (maxPoints == 0) return makeError(ErrorCode::InvalidInput, "the largest number of points must be at least 1");
  const std::size_t n = countFinite(cloud);
  if (n <= maxPoints) return 0.0;
  // A survey submap is a surface: points go as 1 / leaf^2. Start a little below that guess and
  // grow by what the filter gives until it fits (each pass is one sort of the cloud; two or
  // three passes in practice), so the leaf is at most about 10 % larger than needed.
  double leaf =
      0.9 * estimateResolution(cloud, 5000) * std::sqrt(static_cast<double>(n) / static_cast<double>(maxPoints));
  if (!(leaf > 0.0) || !std::isfinite(leaf)) {
    const Bounds b = computeBounds(removeNonFinite(cloud));
    leaf = std::max(1e-6, static_cast<double>(b.extent().norm()) / std::cbrt(static_cast<double>(maxPoints)));
  }
  for (int pass = 0; pass < 40; ++pass) {
    auto v = voxelDownsample(cloud, leaf);
    if (!v) return v.status();
    if (v->size() <= maxPoints) return leaf;
    leaf *= std::clamp(std::sqrt(static_cast<double>(v->size()) / static_cast<double>(maxPoints)), 1.05, 2.0);
  }
  return makeError(ErrorCode::InvalidInput,
                   "no voxel size brings the cloud to " + std::to_string(maxPoints) + " points");
}

double estimateResolution(const Cloud& input, std::size_t maxSamples) {
  const Cloud cloud = removeNonFinite(input);
  if (cloud.size() < 2) return 0.0;
  auto pcl = pcl_convert::toXYZ(cloud);
  NanoKdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(pcl);
  const std::size_t stride = (maxSamples > 0 && cloud.size() > maxSamples) ? cloud.size() / maxSamples : 1;
  double sum = 0.0;
  std::size_t count = 0;
  pcl::Indices idx(2);
  std::vector<float> d2(2);
  for (std::size_t i = 0; i < cloud.size(); i += stride) {
    if (tree.nearestKSearch(pcl->points[i], 2, idx, d2) == 2) {
      sum += std::sqrt(static_cast<double>(d2[1]));
      ++count;
    }
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

namespace {

/// PCL's normal estimation (PCA over `radiusM`) of `cloud`: normals and surface variation.
Result<pcl::PointCloud<pcl::Normal>> pcaNormals(const Cloud& cloud, double radiusM, const Eigen::Vector3f& viewpoint,
                                                const char* what) {
  if (!(radiusM > 0.0)) return makeError(ErrorCode::InvalidInput, std::string(what) + " radius must be positive");
  if (cloud.empty()) return makeError(ErrorCode::Empty, std::string(what) + ": the cloud is empty");
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  // The calling thread's OpenMP thread count: all cores by default, a study job's share of
  // them inside the study (StudyRunner sets it per job).
#ifdef _OPENMP
  ne.setNumberOfThreads(ompThreads(omp_get_max_threads()));
#else
  ne.setNumberOfThreads(ompThreads(static_cast<int>(std::thread::hardware_concurrency())));
#endif
  ne.setInputCloud(pcl_convert::toXYZ(cloud));
  ne.setSearchMethod(pcl::make_shared<NanoKdTree<pcl::PointXYZ>>());
  ne.setRadiusSearch(radiusM);
  ne.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
  pcl::PointCloud<pcl::Normal> normals;
  try {
    ne.compute(normals);
  } catch (const std::exception& e) {
    return makeError(ErrorCode::Internal, std::string(what) + " failed: " + e.what());
  }
  return normals;
}

}  // namespace

Result<std::vector<float>> surfaceCurvature(const Cloud& cloud, double radiusM) {
  auto normals = pcaNormals(cloud, radiusM, Eigen::Vector3f(0.f, 0.f, 1e6f), "curvature estimation");
  if (!normals) return normals.status();
  std::vector<float> out(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) out[i] = normals->points[i].curvature;
  return out;
}

Status estimateNormals(Cloud& cloud, double radiusM, const Eigen::Vector3f& viewpoint) {
  auto normals = pcaNormals(cloud, radiusM, viewpoint, "normal estimation");
  if (!normals) return normals.status();
  cloud.normals.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud.normals[i] = normals->points[i].getNormalVector3fMap();
  return Status::ok();
}

}  // namespace loopscope::core

namespace loopscope::core {

std::vector<float> nearestDistances(const Cloud& query, const Cloud& reference) {
  std::vector<float> out;
  const Cloud ref = removeNonFinite(reference);
  if (ref.empty()) return out;
  auto refPcl = pcl_convert::toXYZ(ref);
  NanoKdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(refPcl);
  out.reserve(query.size());
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  for (const auto& p : query.points) {
    if (!p.allFinite()) continue;
    pcl::PointXYZ q(p.x(), p.y(), p.z());
    if (tree.nearestKSearch(q, 1, idx, d2) == 1) out.push_back(std::sqrt(d2[0]));
  }
  return out;
}

std::vector<float> pointToPlaneDistances(const Cloud& query, const Cloud& reference, float maxDistanceM) {
  std::vector<float> out;
  std::vector<int> keep;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    if (reference.points[i].allFinite()) keep.push_back(static_cast<int>(i));
  }
  if (keep.empty()) return out;
  const Cloud ref = reference.select(keep);
  auto refPcl = pcl_convert::toXYZ(ref);
  NanoKdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(refPcl);
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  for (const auto& p : query.points) {
    if (!p.allFinite()) continue;
    if (tree.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, idx, d2) != 1) continue;
    if (d2[0] > maxDistanceM * maxDistanceM) continue;
    const auto j = static_cast<std::size_t>(idx[0]);
    const bool normal = ref.hasNormals() && ref.normals[j].allFinite();
    out.push_back(normal ? std::abs(ref.normals[j].dot(p - ref.points[j])) : std::sqrt(d2[0]));
  }
  return out;
}

double median(std::vector<float> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace loopscope::core
