// loopscope_features_bench: every detector and descriptor on a submap-like cloud (synthetic
// 5 m x 5 m seabed with rocks, 0.05 m voxels, coloured), our time vs PCL's plain
// single-threaded class in the same run, plus KD-tree vs brute-force matching per dimension
// and the correct-match fraction against a rotated, noisy copy.
//   loopscope_features_bench [--quick] [--cloud SUBMAP.pcd] [--descriptors PFH,SHOT,...]
//                            [--detectors ISS,SIFT3D,...] [--keypoints N]
//   (--quick: fewer keypoints, no correctness table; --cloud: time on a real/demo submap instead
//   of the synthetic seabed, e.g. a submap of the demo dataset; --descriptors: only those
//   descriptors, no detectors (unless --detectors) and no matching, e.g. under perf; --detectors:
//   only those detectors; --keypoints: how many, default
//   1000, 200 with --quick)
// Times are the best of 3 runs; "cpu%" is our CPU time over wall time (200% = both cores of a
// 2-core machine). A ratio near 1 with cpu% near 100 means other processes held the cores.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/geometry/Se3.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "support/SyntheticSeabed.hpp"

using namespace loopscope::core;

namespace {
using Clock = std::chrono::steady_clock;

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
double lastCpuPct = 0.0;  ///< CPU time / wall time of the last timeMs() run, percent

/// Best of `reps` runs, milliseconds. Sets lastCpuPct (200% = both cores busy for us).
double timeMs(const std::function<void()>& fn, int reps) {
  double best = 1e300;
  for (int i = 0; i < reps; ++i) {
    const double c0 = cpuSeconds();
    const auto t0 = Clock::now();
    fn();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (ms < best) {
      best = ms;
      lastCpuPct = 100.0 * (cpuSeconds() - c0) * 1000.0 / std::max(ms, 1e-9);
    }
  }
  return best;
}

std::vector<int> everyNth(std::size_t n, std::size_t count) {
  std::vector<int> out;
  const std::size_t step = std::max<std::size_t>(1, n / count);
  for (std::size_t i = 0; i < n && out.size() < count; i += step) out.push_back(static_cast<int>(i));
  return out;
}

bool sameDescriptors(const Descriptors& a, const Descriptors& b) {
  return a.keypointIndices == b.keypointIndices && a.data.rows() == b.data.rows() &&
         (a.data.size() == 0 ||
          std::memcmp(a.data.data(), b.data.data(), sizeof(float) * static_cast<std::size_t>(a.data.size())) == 0);
}

Cloud rotatedNoisy(const Cloud& c, double angleRad, double sigma, std::uint32_t seed) {
  Eigen::Isometry3d T = rotationAboutVertical(angleRad);
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.05);
  Cloud out = transformCloud(c, T);
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.f, static_cast<float>(sigma));
  for (auto& p : out.points) p += Eigen::Vector3f(n(rng), n(rng), n(rng));
  out.normals.clear();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string cloudPath, only, onlyDetectors;
  std::size_t keypointCount = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--cloud" && i + 1 < argc)
      cloudPath = argv[++i];
    else if (a == "--descriptors" && i + 1 < argc)
      only = "," + std::string(argv[++i]) + ",";
    else if (a == "--detectors" && i + 1 < argc)
      onlyDetectors = "," + std::string(argv[++i]) + ",";
    else if (a == "--keypoints" && i + 1 < argc)
      keypointCount = static_cast<std::size_t>(std::max(1, std::atoi(argv[++i])));
    else {
      std::fprintf(stderr,
                   "usage: loopscope_features_bench [--quick] [--cloud SUBMAP.pcd] [--descriptors A,B] "
                   "[--detectors A,B] [--keypoints N]\n");
      return 2;
    }
  }
  auto wanted = [&](const std::string& d) { return only.empty() || only.find("," + d + ",") != std::string::npos; };
  Cloud seabed;
  if (cloudPath.empty()) {
    seabed = loopscope::test::makeSyntheticSeabed();
  } else {
    auto loaded = loadCloud(cloudPath);
    if (!loaded) {
      std::fprintf(stderr, "error: %s\n", loaded.status().message().c_str());
      return 1;
    }
    seabed = std::move(loaded).value();
  }
  const double res = estimateResolution(seabed);
  const FeatureSettings s = FeatureSettings::scaled(cloudPath.empty() ? 0.05 : res);
  Cloud withN = seabed;
  estimateNormals(withN, s.normals.radiusM);
  std::printf("cloud: %s, %zu points, %s, resolution %.4f m; profile scaled; threads %d\n\n",
              cloudPath.empty() ? "synthetic seabed" : cloudPath.c_str(), seabed.size(),
              seabed.hasColor() ? "coloured" : "no colour", res, s.threads);

  std::printf("%-12s %9s %11s %6s %11s %7s\n", "detector", "keypoints", "ours [ms]", "cpu%", "PCL-1t [ms]", "ratio");
  std::vector<int> issKeypoints;
  std::vector<int> allKeypoints;  // every detector's, for the overlap line
  for (const auto& d : only.empty() || !onlyDetectors.empty() ? detectorNames() : std::vector<std::string>{}) {
    if (!onlyDetectors.empty() && onlyDetectors.find("," + d + ",") == std::string::npos) continue;
    Result<Keypoints> kp = makeError(ErrorCode::Internal, "");
    const int reps = quick ? 1 : 3;
    const double ours = timeMs([&] { kp = detectKeypoints(withN, d, s, ExecutionMode::Parallel); }, reps);
    const double cpu = lastCpuPct;
    const double pcl = timeMs([&] { (void)detectKeypoints(withN, d, s, ExecutionMode::PclSingleThread); }, reps);
    if (!kp) {
      std::printf("%-12s error: %s\n", d.c_str(), kp.status().message().c_str());
      continue;
    }
    if (d == "ISS") issKeypoints = kp->indices;
    allKeypoints.insert(allKeypoints.end(), kp->indices.begin(), kp->indices.end());
    std::printf("%-12s %9zu %11.1f %6.0f %11.1f %7.2f\n", d.c_str(), kp->size(), ours, cpu, pcl, pcl / ours);
  }

  if (!allKeypoints.empty()) {
    const std::size_t sum = allKeypoints.size();
    std::sort(allKeypoints.begin(), allKeypoints.end());
    const auto distinct =
        static_cast<std::size_t>(std::unique(allKeypoints.begin(), allKeypoints.end()) - allKeypoints.begin());
    std::printf("keypoints of all detectors: %zu, of them distinct points: %zu (%.0f %%)\n", sum, distinct,
                100.0 * static_cast<double>(distinct) / static_cast<double>(sum));
  }
  const std::vector<int> keypoints = everyNth(withN.size(), keypointCount ? keypointCount : quick ? 200 : 1000);
  std::printf("\n%zu keypoints (every n-th point)\n", keypoints.size());
  std::printf("%-8s %5s %7s %11s %6s %11s %7s %10s\n", "descr.", "dim", "valid", "ours [ms]", "cpu%", "PCL-1t [ms]",
              "ratio", "identical");
  for (const auto& d : descriptorNames()) {
    if (!wanted(d)) continue;
    Result<Descriptors> ours = makeError(ErrorCode::Internal, ""), ref = makeError(ErrorCode::Internal, "");
    const int reps = quick ? 1 : 3;  // best of 3: the machine is shared
    const double tOurs =
        timeMs([&] { ours = computeDescriptors(withN, keypoints, d, s, ExecutionMode::Parallel); }, reps);
    const double cpu = lastCpuPct;
    const double tRef =
        timeMs([&] { ref = computeDescriptors(withN, keypoints, d, s, ExecutionMode::PclSingleThread); }, reps);
    if (!ours || !ref) {
      std::printf("%-8s error: %s\n", d.c_str(), (!ours ? ours : ref).status().message().c_str());
      continue;
    }
    std::printf("%-8s %5d %7zu %11.1f %6.0f %11.1f %7.2f %10s\n", d.c_str(), ours->dimension, ours->size(), tOurs, cpu,
                tRef, tRef / tOurs, sameDescriptors(*ours, *ref) ? "yes" : "no");
  }

  if (!only.empty()) return 0;
  // Matching backends per dimension: random histogram-like descriptors, n x n.
  std::printf("\nmatching (mutual, exact)\n%6s %6s %12s %15s %8s\n", "n", "dim", "kdtree [ms]", "bruteforce [ms]",
              "agree");
  for (int n : quick ? std::vector<int>{300} : std::vector<int>{1000, 5000}) {
    for (int dim : {8, 16, 33, 64, 125, 250, 352, 1344, 1980}) {
      if (n > 1000 && dim > 125) continue;
      std::mt19937 rng(7);
      std::gamma_distribution<float> g(0.5f, 1.f);
      auto make = [&] {
        Descriptors d;
        d.dimension = dim;
        d.data.resize(n, dim);
        for (int i = 0; i < n; ++i) {
          d.keypointIndices.push_back(i);
          for (int j = 0; j < dim; ++j) d.data(i, j) = g(rng);
        }
        return d;
      };
      const Descriptors a = make(), b = make();
      std::vector<Correspondence> ck, cb;
      MatchSettings m;
      const double tk = timeMs([&] { ck = matchDescriptors(a, b, m, MatchBackend::KdTree); }, 1);
      const double tb = timeMs([&] { cb = matchDescriptors(a, b, m, MatchBackend::BruteForce); }, 1);
      bool agree = ck.size() == cb.size();
      for (std::size_t i = 0; agree && i < ck.size(); ++i) {
        agree = ck[i].sourceIndex == cb[i].sourceIndex && ck[i].targetIndex == cb[i].targetIndex;
      }
      std::printf("%6d %6d %12.1f %15.1f %8s\n", n, dim, tk, tb, agree ? "yes" : "no");
    }
  }
  if (quick) return 0;

  // Correct-match fraction: source vs a copy rotated 30 deg about z, 0.005 m noise.
  const double angle = 30.0 * M_PI / 180.0;
  Eigen::Isometry3d T = rotationAboutVertical(angle);
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.05);
  const Cloud moved = rotatedNoisy(seabed, angle, 0.005, 3);
  std::printf(
      "\ncorrect-match fraction (match within 2 voxels of the truth), target = source rotated 30 deg + "
      "5 mm noise\n%-12s",
      "");
  for (const auto& d : descriptorNames()) std::printf(" %8s", d.c_str());
  std::printf("\n");
  for (const auto& det : detectorNames()) {
    std::printf("%-12s", det.c_str());
    for (const auto& d : descriptorNames()) {
      auto r = matchFeatures(seabed, moved, det, d, s);
      if (!r || !r->ok()) {
        std::printf(" %8s", r ? "none" : "err");
        continue;
      }
      int good = 0;
      for (const auto& c : r->correspondences) {
        const Eigen::Vector3d p = T * seabed.points[static_cast<std::size_t>(c.sourceIndex)].cast<double>();
        good += (p - moved.points[static_cast<std::size_t>(c.targetIndex)].cast<double>()).norm() < 0.1 ? 1 : 0;
      }
      std::printf(" %3d/%-4zu", good, r->correspondences.size());
    }
    std::printf("\n");
  }
  return 0;
}
