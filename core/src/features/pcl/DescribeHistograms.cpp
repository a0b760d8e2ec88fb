// PFH, PFHRGB, FPFH, SHOT and CSHOT (SHOTColor) on Debian's precompiled PCL instantiations.
// PFH/PFHRGB have no OMP class in PCL 1.13: they run in TBB chunks (ParallelFeature.hpp),
// bit-identical to the single-threaded class. FPFH and SHOT use PCL's OMP classes.
#include <pcl/features/fpfh.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/pfh.h>
#include <pcl/features/pfhrgb.h>
#include <pcl/features/shot.h>
#include <pcl/features/shot_omp.h>

#include "base/OmpThreads.hpp"
#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "features/pcl/ParallelFeature.hpp"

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

/// Plain single-threaded PCL, as a user would call it, or our chunked parallel version.
template <class Estimator, class PointT, class PointOut, class Field>
Result<RawDescriptors> runHistogram(const char* name, const Cloud& cloud, const std::vector<int>& keypoints,
                                    double radius, int dim, bool parallel, int threads,
                                    typename pcl::PointCloud<PointT>::Ptr surface, Field field,
                                    const CancelToken& cancel) {
  RawDescriptors raw;
  raw.dimension = dim;
  raw.values.assign(keypoints.size() * static_cast<std::size_t>(dim), 0.f);
  auto normals = pcl_convert::toNormals(cloud);
  auto input = selectPoints(*surface, keypoints);
  auto configure = [&](Estimator& e) {
    e.setInputCloud(input);
    e.setSearchSurface(surface);
    e.setInputNormals(normals);
    e.setRadiusSearch(radius);
  };
  try {
    if (!parallel) {
      Estimator e;
      configure(e);
      e.setSearchMethod(sharedTree<PointT>(surface));
      pcl::PointCloud<PointOut> out;
      e.compute(out);
      if (out.size() != keypoints.size()) return failed(name, "PCL returned no descriptors (check the radius)");
      appendRows(out, dim, field, raw.values.data());
      return raw;
    }
    auto tree = sharedTree<PointT>(surface);
    auto make = [&](std::size_t) {
      auto e = pcl::make_shared<Estimator>();
      configure(*e);
      e->setSearchMethod(tree);
      return e;
    };
    if (!computeChunked<PointOut>(keypoints.size(), threads, dim, make, field, raw.values.data(), cancel)) {
      if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, std::string(name) + ": cancelled");
      return failed(name, "PCL returned no descriptors (check the radius)");
    }
  } catch (const std::exception& e) {
    return failed(name, e.what());
  }
  return raw;
}

}  // namespace

Result<RawDescriptors> describePfh(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                   bool rgb, bool parallel, int threads, const CancelToken& cancel) {
  if (rgb) {
    using E = pcl::PFHRGBEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::PFHRGBSignature250>;
    return runHistogram<E, pcl::PointXYZRGB, pcl::PFHRGBSignature250>(
        "PFHRGB", cloud, keypoints, s.radiusM, 250, parallel, threads, pcl_convert::toXYZRGB(cloud),
        [](const pcl::PFHRGBSignature250& p) { return p.histogram; }, cancel);
  }
  using E = pcl::PFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::PFHSignature125>;
  return runHistogram<E, pcl::PointXYZ, pcl::PFHSignature125>(
      "PFH", cloud, keypoints, s.radiusM, 125, parallel, threads, pcl_convert::toXYZ(cloud),
      [](const pcl::PFHSignature125& p) { return p.histogram; }, cancel);
}

namespace {
template <class E, class PointT, class PointOut, class Field>
Result<RawDescriptors> runOmp(const char* name, E& e, const Cloud& cloud, const std::vector<int>& keypoints,
                              double radius, int dim, typename pcl::PointCloud<PointT>::Ptr surface, Field field) {
  RawDescriptors raw;
  raw.dimension = dim;
  raw.values.assign(keypoints.size() * static_cast<std::size_t>(dim), 0.f);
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
}  // namespace

Result<RawDescriptors> describeFpfh(const Cloud& cloud, const std::vector<int>& keypoints, const PfhSettings& s,
                                    bool parallel, int threads) {
  auto field = [](const pcl::FPFHSignature33& p) { return p.histogram; };
  if (!parallel) {
    pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> e;
    return runOmp<decltype(e), pcl::PointXYZ, pcl::FPFHSignature33>("FPFH", e, cloud, keypoints, s.radiusM, 33,
                                                                    pcl_convert::toXYZ(cloud), field);
  }
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> e;
  e.setNumberOfThreads(ompThreads(threads));
  return runOmp<decltype(e), pcl::PointXYZ, pcl::FPFHSignature33>("FPFH", e, cloud, keypoints, s.radiusM, 33,
                                                                  pcl_convert::toXYZ(cloud), field);
}

Result<RawDescriptors> describeShot(const Cloud& cloud, const std::vector<int>& keypoints, const ShotSettings& s,
                                    bool color, bool parallel, int threads) {
  const auto lrf = static_cast<float>(s.lrfRadiusM);
  if (color) {
    auto field = [](const pcl::SHOT1344& p) { return p.descriptor; };
    if (!parallel) {
      pcl::SHOTColorEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::SHOT1344> e;
      e.setLRFRadius(lrf);
      return runOmp<decltype(e), pcl::PointXYZRGB, pcl::SHOT1344>("CSHOT", e, cloud, keypoints, s.radiusM, 1344,
                                                                  pcl_convert::toXYZRGB(cloud), field);
    }
    pcl::SHOTColorEstimationOMP<pcl::PointXYZRGB, pcl::Normal, pcl::SHOT1344> e;
    e.setNumberOfThreads(ompThreads(threads));
    e.setLRFRadius(lrf);
    return runOmp<decltype(e), pcl::PointXYZRGB, pcl::SHOT1344>("CSHOT", e, cloud, keypoints, s.radiusM, 1344,
                                                                pcl_convert::toXYZRGB(cloud), field);
  }
  auto field = [](const pcl::SHOT352& p) { return p.descriptor; };
  if (!parallel) {
    pcl::SHOTEstimation<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> e;
    e.setLRFRadius(lrf);
    return runOmp<decltype(e), pcl::PointXYZ, pcl::SHOT352>("SHOT", e, cloud, keypoints, s.radiusM, 352,
                                                            pcl_convert::toXYZ(cloud), field);
  }
  pcl::SHOTEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> e;
  e.setNumberOfThreads(ompThreads(threads));
  e.setLRFRadius(lrf);
  return runOmp<decltype(e), pcl::PointXYZ, pcl::SHOT352>("SHOT", e, cloud, keypoints, s.radiusM, 352,
                                                          pcl_convert::toXYZ(cloud), field);
}

}  // namespace loopscope::core::features
