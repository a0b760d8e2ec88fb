// SIFT3D (pcl::SIFTKeypoint) and SUSAN3D (pcl::SUSANKeypoint): the detectors that read a
// per-point intensity. Coloured clouds use PCL's grey value (0.299 r + 0.587 g + 0.114 b);
// geometry-only clouds use height z for SIFT (PCL's "SIFT on z" tutorial) and the normal
// test alone for SUSAN (intensity test switched off with a negative threshold).
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/keypoints/sift_keypoint.h>
#include <pcl/keypoints/susan.h>

#include "base/OmpThreads.hpp"
#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"
#include "features/pcl/FeatureBackends.hpp"

namespace loopscope::core::features {
namespace {

Status failed(const char* what, const std::string& why) {
  return makeError(ErrorCode::Internal, std::string(what) + " failed: " + why);
}

pcl::PointCloud<pcl::PointXYZI>::Ptr withIntensity(const Cloud& cloud, bool heightAsIntensity) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  out->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& p = (*out)[i];
    p.getVector3fMap() = cloud.points[i];
    p.intensity = heightAsIntensity ? cloud.points[i].z() : 0.f;
  }
  out->is_dense = false;
  return out;
}

/// pcl::SIFTKeypoint throws away the search method it is given: its initCompute() installs a
/// FLANN tree of its own (sorted results), whose every query in Debian's build opens an OpenMP
/// region (NanoKdTree.hpp: a futex system call per query; about a third of SIFT3D's time). This
/// puts our tree back after it. Sorted the same way (by squared distance, ties by point index,
/// as FLANN's DistanceIndex), with the same float distances and the same strict radius, it
/// returns the same neighbours in the same order, so the keypoints are PCL's (tested against
/// PCL's own tree).
template <class PointIn>
class SiftOnNanoTree : public pcl::SIFTKeypoint<PointIn, pcl::PointWithScale> {
 protected:
  bool initCompute() override {
    if (!pcl::SIFTKeypoint<PointIn, pcl::PointWithScale>::initCompute()) return false;
    this->tree_ = pcl::make_shared<NanoKdTree<PointIn>>(true);
    return true;
  }
};

template <class PointIn>
Keypoints runSift(const Cloud& cloud, const typename pcl::PointCloud<PointIn>::Ptr& in, const SiftSettings& s,
                  bool pclTree) {
  SiftOnNanoTree<PointIn> ours;
  pcl::SIFTKeypoint<PointIn, pcl::PointWithScale> plain;
  pcl::SIFTKeypoint<PointIn, pcl::PointWithScale>& sift = pclTree ? plain : ours;
  sift.setInputCloud(in);
  sift.setScales(static_cast<float>(s.minScaleM), s.octaves, s.scalesPerOctave);
  sift.setMinimumContrast(static_cast<float>(s.minContrast));
  pcl::PointCloud<pcl::PointWithScale> out;
  sift.compute(out);
  std::vector<Eigen::Vector3f> pos;
  std::vector<float> resp;
  for (const auto& p : out) {
    if (!pcl::isFinite(p)) continue;
    pos.push_back(p.getVector3fMap());
    resp.push_back(p.scale);
  }
  return keypointsFromPositions(cloud, pos, resp);
}

/// Non-maximum suppression of SUSAN responses (corner strength g - USAN area, larger is
/// stronger): keep a point when no responding point within `radius` is stronger. PCL 1.13's own
/// step indexes its response cloud with input-cloud indices (out-of-bounds reads, results
/// change between runs), so PCL runs with it off and this replaces it.
void suppressNonMaxima(std::vector<Eigen::Vector3f>& pos, std::vector<float>& resp, double radius) {
  if (pos.empty()) return;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : pos) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  NanoKdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<Eigen::Vector3f> keptPos;
  std::vector<float> keptResp;
  pcl::Indices nn;
  std::vector<float> d2;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    tree.radiusSearch((*cloud)[i], radius, nn, d2);
    bool isMax = true;
    for (auto j : nn) isMax = isMax && resp[static_cast<std::size_t>(j)] <= resp[i];
    if (isMax) {
      keptPos.push_back(pos[i]);
      keptResp.push_back(resp[i]);
    }
  }
  pos.swap(keptPos);
  resp.swap(keptResp);
}

template <class PointIn>
Keypoints runSusan(const Cloud& cloud, const typename pcl::PointCloud<PointIn>::Ptr& in, const SusanSettings& s,
                   float intensityThreshold, int threads) {
  pcl::SUSANKeypoint<PointIn, pcl::PointXYZI, pcl::Normal> susan;
  susan.setInputCloud(in);
  susan.setSearchMethod(pcl::make_shared<NanoKdTree<PointIn>>());
  susan.setNormals(pcl_convert::toNormals(cloud));
  susan.setRadius(static_cast<float>(s.radiusM));
  susan.setDistanceThreshold(static_cast<float>(s.distanceThreshold));
  susan.setAngularThreshold(static_cast<float>(s.angularThreshold));
  susan.setIntensityThreshold(intensityThreshold);
  susan.setNonMaxSupression(false);  // see suppressNonMaxima
  susan.setGeometricValidation(s.geometricValidation);
  susan.setNumberOfThreads(ompThreads(threads));
  pcl::PointCloud<pcl::PointXYZI> out;
  susan.compute(out);
  std::vector<Eigen::Vector3f> pos;
  std::vector<float> resp;
  for (const auto& p : out) {
    if (!pcl::isFinite(p)) continue;
    pos.push_back(p.getVector3fMap());
    resp.push_back(p.intensity);
  }
  if (s.nonMaxSuppression) suppressNonMaxima(pos, resp, s.radiusM);
  return keypointsFromPositions(cloud, pos, resp);
}

}  // namespace

Result<Keypoints> detectSift(const Cloud& cloud, const SiftSettings& s, bool useColor, bool pclOwnTree) {
  try {
    if (useColor) return runSift<pcl::PointXYZRGB>(cloud, pcl_convert::toXYZRGB(cloud), s, pclOwnTree);
    return runSift<pcl::PointXYZI>(cloud, withIntensity(cloud, true), s, pclOwnTree);
  } catch (const std::exception& e) {
    return failed("SIFT3D", e.what());
  }
}

Result<Keypoints> detectSusan(const Cloud& cloud, const SusanSettings& s, int threads) {
  try {
    if (cloud.hasColor()) {
      return runSusan<pcl::PointXYZRGB>(cloud, pcl_convert::toXYZRGB(cloud), s,
                                        static_cast<float>(s.intensityThreshold), threads);
    }
    return runSusan<pcl::PointXYZI>(cloud, withIntensity(cloud, false), s, -1.f, threads);
  } catch (const std::exception& e) {
    return failed("SUSAN3D", e.what());
  }
}

}  // namespace loopscope::core::features
