// PFH, PFHRGB, FPFH, SHOT and CSHOT (SHOTColor) on Debian's precompiled PCL instantiations.
// PFH/PFHRGB in parallel mode: our pair-feature kernels (PairFeatures.hpp) over the same tree
// searches, on TBB threads, bit-identical to PCL's single-threaded class; PclSingleThread runs
// PCL's class. FPFH, SHOT and CSHOT run our kernels (FpfhKernel.hpp,
// ShotKernel.hpp), bit-identical to PCL's single-threaded classes.
#include <pcl/common/point_tests.h>
#include <pcl/features/fpfh.h>
#include <pcl/features/pfh.h>
#include <pcl/features/pfhrgb.h>
#include <pcl/features/shot.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <limits>
#include <type_traits>

#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "features/pcl/FpfhKernel.hpp"
#include "features/pcl/PairFeatures.hpp"
#include "features/pcl/ParallelFeature.hpp"
#include "features/pcl/ShotKernel.hpp"

namespace loopscope::core::features {
namespace {

template <class PointT>
typename pcl::search::KdTree<PointT>::Ptr sharedTree(const typename pcl::PointCloud<PointT>::Ptr& surface) {
  // sorted = false, as the tree PCL's features make for themselves when given none.
  auto tree = pcl::make_shared<NanoKdTree<PointT>>(false);
  tree->setInputCloud(surface);
  return tree;
}

Status failed(const char* what, const std::string& why) {
  return makeError(ErrorCode::Internal, std::string(what) + " failed: " + why);
}

/// One PCL estimator `e` (plain or OMP) over all keypoints, given our shared tree.
template <class E, class PointT, class PointOut, class Field>
Result<RawDescriptors> runOmp(const char* name, E& e, const Cloud& cloud, const std::vector<int>& keypoints,
                              double radius, int dim, typename pcl::PointCloud<PointT>::Ptr surface, Field field) {
  RawDescriptors raw;
  raw.allocate(keypoints.size(), dim);  // appendRows writes every row
  try {
    e.setInputCloud(selectPoints(*surface, keypoints));
    e.setSearchSurface(surface);
    e.setInputNormals(pcl_convert::toNormals(cloud));
    e.setRadiusSearch(radius);
    e.setSearchMethod(sharedTree<PointT>(surface));
    pcl::PointCloud<PointOut> out;
    e.compute(out);
    if (out.size() != keypoints.size()) return failed(name, "PCL returned no descriptors (check the radius)");
    appendRows(out, dim, field, raw.values.data());
  } catch (const std::exception& ex) {
    return failed(name, ex.what());
  }
  return raw;
}

/// PFH (125) or PFHRGB (250) with our pair kernels on `threads` threads: for each keypoint the
/// same radius search PCL's estimator makes (same tree, same neighbour order), then the
/// histogram of PairFeatures.hpp. Bit-identical to runOmp with PCL's PFHEstimation / PFHRGBEstimation.
/// PFHRGB with `alone`: each keypoint from the ratios of `carryIn` (one per keypoint; empty:
/// zeros), none passed on to the next, and `alone` gets what each did with them.
template <class PointT>
Result<RawDescriptors> pairHistograms(const char* name, const Cloud& cloud, const std::vector<int>& keypoints,
                                      double radius, bool rgb, int threads,
                                      const typename pcl::PointCloud<PointT>::Ptr& surface, const CancelToken& cancel,
                                      PfhRgbCarries* alone = nullptr,
                                      const std::vector<pfh::PfhRgbCarry>& carryIn = {}) {
  const int dim = rgb ? 250 : 125;
  const std::size_t n = keypoints.size();
  RawDescriptors raw;
  try {
    raw.reset(n, dim);
    const auto normals = pcl_convert::toNormals(cloud);
    if (normals->size() != surface->size()) return failed(name, "the cloud has no normals for every point");
    const auto input = selectPoints(*surface, keypoints);
    const auto tree = sharedTree<PointT>(surface);
    std::vector<pfh::PfhRgbCarryUse> uses(rgb ? n : 0);
    std::vector<pfh::PfhRgbCarry> carries(rgb ? n : 0);
    struct Scratch {
      pcl::Indices nn;
      std::vector<float> d2;
      pfh::Neighbourhood nb;
    };
    // One keypoint, as PFHEstimation / PFHRGBEstimation::computeFeature (non-dense input) does it.
    auto describe = [&](std::size_t k, Scratch& s, pfh::PfhRgbCarry& carry) {
      float* row = raw.values.data() + k * static_cast<std::size_t>(dim);
      const PointT& q = (*input)[k];
      if (!rgb && (!pcl::isFinite(q) || tree->radiusSearch(q, radius, s.nn, s.d2, 0) == 0)) {
        std::fill(row, row + dim, std::numeric_limits<float>::quiet_NaN());
        return pfh::PfhRgbCarryUse{};
      }
      if (rgb) tree->radiusSearch(q, radius, s.nn, s.d2, 0);  // PFHRGB describes even an empty neighbourhood
      s.nb.clear();
      for (const auto i : s.nn) {
        const PointT& p = (*surface)[static_cast<std::size_t>(i)];
        const pcl::Normal& nr = (*normals)[static_cast<std::size_t>(i)];
        s.nb.points.emplace_back(p.x, p.y, p.z, 0.f);
        s.nb.normals.emplace_back(nr.normal_x, nr.normal_y, nr.normal_z, 0.f);
        if constexpr (std::is_same_v<PointT, pcl::PointXYZRGB>) {
          s.nb.r.push_back(p.r);
          s.nb.g.push_back(p.g);
          s.nb.b.push_back(p.b);
        }
      }
      if (!rgb) {
        pfh::pfhHistogram(s.nb, row);
        return pfh::PfhRgbCarryUse{};
      }
      return pfh::pfhRgbHistogram(s.nb, carry, row);
    };
    tbb::task_arena arena(std::max(1, threads));
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& r) {
        thread_local Scratch scratch;
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
          if (cancel.cancelled()) return;
          // PCL's colour ratios at the start of compute(): zeros
          pfh::PfhRgbCarry carry = carryIn.empty() ? pfh::PfhRgbCarry{} : carryIn[k];
          const auto use = describe(k, scratch, carry);
          if (rgb) {
            uses[k] = use;
            carries[k] = carry;
          }
        }
      });
    });
    if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, std::string(name) + ": cancelled");
    if (alone) {
      alone->uses = std::move(uses);
      alone->left = std::move(carries);
      return raw;
    }
    // PFHRGB: PCL's colour ratios run on from keypoint to keypoint within one compute(). Redo the
    // (rare) keypoints whose degenerate pairs read them before setting their own.
    if (rgb) {
      Scratch again;
      for (auto [k, in] : pfh::carriedInto(uses, carries)) describe(k, again, in);
    }
  } catch (const std::exception& e) {
    return failed(name, e.what());
  }
  return raw;
}

/// SHOT (352) or CSHOT (1344) on `threads` threads with our kernel (ShotKernel.hpp),
/// bit-identical to one compute() of PCL's single-threaded class on our shared tree (runOmp).
template <class PointT>
Result<RawDescriptors> shotRows(const char* name, const Cloud& cloud, const std::vector<int>& keypoints, double radius,
                                float lrfRadius, bool color, const typename pcl::PointCloud<PointT>::Ptr& surface,
                                int threads, const CancelToken& cancel) {
  const int dim = color ? shot::kColorShapeLength : shot::kShapeLength;
  RawDescriptors raw;
  raw.allocate(keypoints.size(), dim);  // describeRows writes every row
  try {
    const auto normals = pcl_convert::toNormals(cloud);
    if (normals->size() != surface->size()) return failed(name, "the cloud has no normals for every point");
    const auto input = selectPoints(*surface, keypoints);
    const auto tree = sharedTree<PointT>(surface);
    std::vector<shot::Lab> lab;
    if constexpr (std::is_same_v<PointT, pcl::PointXYZRGB>) {
      if (color) lab = shot::labColours(*surface);
    }
    // The radius SHOTEstimationBase::initCompute gives its frame estimator (lrf_radius_ is a float).
    const double frameRadius = lrfRadius > 0 ? static_cast<double>(lrfRadius) : radius;
    const shot::ShotInput<PointT> in{*input, *surface, *normals, *tree, radius, frameRadius};
    if (!shot::describeRows(in, color ? &lab : nullptr, threads, cancel, raw.values.data()))
      return makeError(ErrorCode::Cancelled, std::string(name) + ": cancelled");
  } catch (const std::exception& ex) {
    return failed(name, ex.what());
  }
  return raw;
}

}  // namespace

Result<RawDescriptors> describePfh(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                   bool rgb, bool parallel, int threads, const CancelToken& cancel) {
  if (rgb) {
    auto surface = pcl_convert::toXYZRGB(cloud);
    if (parallel)
      return pairHistograms<pcl::PointXYZRGB>("PFHRGB", cloud, keypoints, s.radiusM, true, threads, surface, cancel);
    pcl::PFHRGBEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::PFHRGBSignature250> e;
    return runOmp<decltype(e), pcl::PointXYZRGB, pcl::PFHRGBSignature250>(
        "PFHRGB", e, cloud, keypoints, s.radiusM, 250, surface,
        [](const pcl::PFHRGBSignature250& p) { return p.histogram; });
  }
  auto surface = pcl_convert::toXYZ(cloud);
  if (parallel)
    return pairHistograms<pcl::PointXYZ>("PFH", cloud, keypoints, s.radiusM, false, threads, surface, cancel);
  pcl::PFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::PFHSignature125> e;
  return runOmp<decltype(e), pcl::PointXYZ, pcl::PFHSignature125>(
      "PFH", e, cloud, keypoints, s.radiusM, 125, surface, [](const pcl::PFHSignature125& p) { return p.histogram; });
}

Result<RawDescriptors> describePfhRgbAlone(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                           int threads, const CancelToken& cancel, PfhRgbCarries& carries,
                                           const std::vector<pfh::PfhRgbCarry>& carryIn) {
  if (!carryIn.empty() && carryIn.size() != keypoints.size())
    return failed("PFHRGB", "one carried colour ratio per keypoint expected");
  return pairHistograms<pcl::PointXYZRGB>("PFHRGB", cloud, keypoints, s.radiusM, true, threads,
                                          pcl_convert::toXYZRGB(cloud), cancel, &carries, carryIn);
}

Result<RawDescriptors> describeFpfh(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                    bool parallel, int threads, const CancelToken& cancel) {
  if (!parallel) {
    pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> e;
    return runOmp<decltype(e), pcl::PointXYZ, pcl::FPFHSignature33>(
        "FPFH", e, cloud, keypoints, s.radiusM, 33, pcl_convert::toXYZ(cloud),
        [](const pcl::FPFHSignature33& p) { return p.histogram; });
  }
  RawDescriptors raw;
  raw.allocate(keypoints.size(), fpfh::kLength);  // describeRows writes every row
  try {
    const auto surface = pcl_convert::toXYZ(cloud);
    const auto normals = pcl_convert::toNormals(cloud);
    if (normals->size() != surface->size()) return failed("FPFH", "the cloud has no normals for every point");
    const auto tree = sharedTree<pcl::PointXYZ>(surface);
    if (!fpfh::describeRows(*selectPoints(*surface, keypoints), *surface, *normals, *tree, s.radiusM, threads, cancel,
                            raw.values.data()))
      return makeError(ErrorCode::Cancelled, "FPFH: cancelled");
  } catch (const std::exception& ex) {
    return failed("FPFH", ex.what());
  }
  return raw;
}

Result<RawDescriptors> describeShot(const Cloud& cloud, const std::vector<int>& keypoints, const ShotSettings& s,
                                    bool color, bool parallel, int threads, const CancelToken& cancel) {
  const auto lrf = static_cast<float>(s.lrfRadiusM);
  if (color) {
    auto field = [](const pcl::SHOT1344& p) { return p.descriptor; };
    if (!parallel) {
      pcl::SHOTColorEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::SHOT1344> e;
      e.setLRFRadius(lrf);
      return runOmp<decltype(e), pcl::PointXYZRGB, pcl::SHOT1344>("CSHOT", e, cloud, keypoints, s.radiusM, 1344,
                                                                  pcl_convert::toXYZRGB(cloud), field);
    }
    return shotRows<pcl::PointXYZRGB>("CSHOT", cloud, keypoints, s.radiusM, lrf, true, pcl_convert::toXYZRGB(cloud),
                                      threads, cancel);
  }
  auto field = [](const pcl::SHOT352& p) { return p.descriptor; };
  if (!parallel) {
    pcl::SHOTEstimation<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> e;
    e.setLRFRadius(lrf);
    return runOmp<decltype(e), pcl::PointXYZ, pcl::SHOT352>("SHOT", e, cloud, keypoints, s.radiusM, 352,
                                                            pcl_convert::toXYZ(cloud), field);
  }
  return shotRows<pcl::PointXYZ>("SHOT", cloud, keypoints, s.radiusM, lrf, false, pcl_convert::toXYZ(cloud), threads,
                                 cancel);
}

}  // namespace loopscope::core::features
