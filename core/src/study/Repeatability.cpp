#include "loopscope/core/study/Repeatability.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include "cloud/SharedNeighbours.hpp"
#include "features/DetectorNeighbours.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/cloud/PointGrid.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/geometry/Se3.hpp"

namespace loopscope::core::study {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The neighbour lists the normals and `detectors` share on `cloud` (the same normals and
/// keypoints, fewer searches), and the normals on `cloud` (in place, made with the lists); the
/// time of both in `ms`.
Result<SharedNeighboursList> withNormals(Cloud& cloud, const std::vector<std::string>& detectors,
                                         const FeatureSettings& s, const CancelToken& cancel, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  SharedNeighboursList lists = features::shareDetectorNeighbours(cloud, detectors, s, true, cancel);
  Status st = Status::ok();
  {
    const SharedNeighboursScope scope(lists);
    st = estimateNormals(cloud, s.normals.radiusM);
  }
  ms = msSince(t0);
  if (!st) return st;
  return lists;
}

/// Keypoints of `detector` on `cloud` (normals already there) as points; time in `ms`.
Result<Keypoints> detectPoints(const Cloud& cloud, const std::string& detector, const FeatureSettings& s,
                               std::vector<Eigen::Vector3d>& points, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  auto k = detectKeypoints(cloud, detector, s);
  ms = msSince(t0);
  if (!k) return k.status();
  points.clear();
  for (int i : k->indices) points.push_back(cloud.points[static_cast<std::size_t>(i)].cast<double>());
  return k;
}

}  // namespace

std::size_t countWithin(const std::vector<Eigen::Vector3d>& query, const std::vector<Eigen::Vector3d>& reference,
                        double epsilonM) {
  const PointGrid grid(reference, epsilonM);
  std::size_t n = 0;
  for (const auto& q : query) n += grid.anyWithin(q, epsilonM) ? 1 : 0;
  return n;
}

std::vector<Result<RepeatabilitySweep>> measureRepeatabilityAll(
    const Cloud& cloud, const std::vector<std::string>& detectors, const FeatureSettings& settings,
    const std::vector<Perturbation>& perturbations, double epsilonM, std::uint32_t seed, const CancelToken& cancel) {
  const std::size_t n = detectors.size();
  std::vector<Result<RepeatabilitySweep>> out;
  auto all = [&](Status st) {
    out.assign(n, Result<RepeatabilitySweep>(st));
    return out;
  };
  std::vector<RepeatabilitySweep> sweeps(n);
  std::vector<Status> failed(n, Status::ok());
  std::vector<std::vector<Eigen::Vector3d>> k1(n);
  Cloud reference = cloud;
  double normalsMs = 0.0;
  {
    auto lists = withNormals(reference, detectors, settings, cancel, normalsMs);
    if (!lists) return all(lists.status());
    const SharedNeighboursScope scope(std::move(*lists));  // released before the copies' lists
    for (std::size_t d = 0; d < n; ++d) {
      sweeps[d].detector = detectors[d];
      double ms = 0.0;
      auto k = detectPoints(reference, detectors[d], settings, k1[d], ms);
      if (!k) failed[d] = k.status();
      sweeps[d].referenceDetectMs = normalsMs + ms;
    }
  }
  for (const auto& p : perturbations) {
    if (cancel.cancelled()) return all(makeError(ErrorCode::Cancelled, "cancelled"));
    const Eigen::Isometry3d T = rotationAboutVertical(p.rotationDeg * M_PI / 180.0);
    Cloud copy = transformCloud(cloud, T);
    if (p.noiseSigmaM > 0.0) {
      std::mt19937 rng(seed);
      std::normal_distribution<float> noise(0.f, static_cast<float>(p.noiseSigmaM));
      for (auto& q : copy.points) q += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
    }
    auto lists = withNormals(copy, detectors, settings, cancel, normalsMs);
    if (!lists) {
      for (auto& f : failed) {
        if (f) f = lists.status();
      }
      continue;
    }
    const Eigen::Isometry3d Tinv = T.inverse();
    const SharedNeighboursScope scope(std::move(*lists));
    for (std::size_t d = 0; d < n; ++d) {
      if (!failed[d]) continue;
      RepeatabilityMeasure m;
      m.perturbation = p;
      std::vector<Eigen::Vector3d> k2;
      double ms = 0.0;
      auto det = detectPoints(copy, detectors[d], settings, k2, ms);
      if (!det) {
        failed[d] = det.status();
        continue;
      }
      m.detectMs = normalsMs + ms;
      for (auto& q : k2) q = Tinv * q;
      m.k1 = k1[d].size();
      m.k2 = k2.size();
      m.repeatable = countWithin(k2, k1[d], epsilonM);
      m.r = m.k1 == 0 ? 0.0 : static_cast<double>(m.repeatable) / static_cast<double>(m.k1);
      sweeps[d].measures.push_back(m);
    }
  }
  out.clear();
  for (std::size_t d = 0; d < n; ++d) {
    out.push_back(failed[d] ? Result<RepeatabilitySweep>(std::move(sweeps[d])) : Result<RepeatabilitySweep>(failed[d]));
  }
  return out;
}

Result<RepeatabilitySweep> measureRepeatability(const Cloud& cloud, const std::string& detector,
                                                const FeatureSettings& settings,
                                                const std::vector<Perturbation>& perturbations, double epsilonM,
                                                std::uint32_t seed, const CancelToken& cancel) {
  return std::move(measureRepeatabilityAll(cloud, {detector}, settings, perturbations, epsilonM, seed, cancel).front());
}

}  // namespace loopscope::core::study
