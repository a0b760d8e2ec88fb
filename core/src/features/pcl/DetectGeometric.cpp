// ISS, HarrisKeypoint3D (Harris, Noble, Lowe, Tomasi, Curvature) and HarrisKeypoint6D.
// PCL's keypoint headers carry their template code; this is the only file including them
// (with DetectIntensity.cpp for SIFT/SUSAN). ISS and Harris3D run their OpenMP loops with
// setNumberOfThreads; Harris6D runs single-threaded (see detectHarris6D).
#include <Eigen/Eigenvalues>
#ifdef _OPENMP
#include <omp.h>  // PCL's iss_3d.hpp calls omp_* without including it (Eigen used to)
#endif
#include <pcl/common/io.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/intensity_gradient.h>
#include <pcl/features/normal_3d.h>
#include <pcl/keypoints/harris_3d.h>
#include <pcl/keypoints/iss_3d.h>
#include <pcl/keypoints/keypoint.h>
// PCL 1.13's harris_6d.hpp marks its OpenMP loops default(none) but omits variables they use
// (fixed upstream later), which GCC 12 rejects. OpenMP clauses are macro-expanded, so for this
// one header (its dependencies are included above) default(none) reads as default(shared),
// which is what the loops assume.
#define none shared
#include <pcl/keypoints/harris_6d.h>
#undef none

#include "base/OmpThreads.hpp"
#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"
#include "features/pcl/FeatureBackends.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"

namespace loopscope::core::features {
namespace {

using Iss = pcl::ISSKeypoint3D<pcl::PointXYZ, pcl::PointXYZ, pcl::Normal>;

/// ISS keeps lambda3 (its saliency, Zhong 2009) in a protected array; we report it.
class IssWithResponse : public Iss {
 public:
  float response(std::size_t i) const { return third_eigen_value_ ? static_cast<float>(third_eigen_value_[i]) : 0.f; }
};

Status failed(const char* what, const std::string& why) {
  return makeError(ErrorCode::Internal, std::string(what) + " failed: " + why);
}

Keypoints fromIntensityCloud(const Cloud& cloud, const pcl::PointCloud<pcl::PointXYZI>& out) {
  std::vector<Eigen::Vector3f> pos;
  std::vector<float> resp;
  pos.reserve(out.size());
  resp.reserve(out.size());
  for (const auto& p : out) {
    if (!pcl::isFinite(p)) continue;
    pos.push_back(p.getVector3fMap());
    resp.push_back(p.intensity);
  }
  return keypointsFromPositions(cloud, pos, resp);
}

}  // namespace

Result<Keypoints> detectIss(const Cloud& cloud, const IssSettings& s, int threads) {
  try {
    auto xyz = pcl_convert::toXYZ(cloud);
    IssWithResponse iss;
    iss.setInputCloud(xyz);
    iss.setSearchMethod(pcl::make_shared<NanoKdTree<pcl::PointXYZ>>());
    iss.setSalientRadius(s.salientRadiusM);
    iss.setNonMaxRadius(s.nonMaxRadiusM);
    iss.setThreshold21(s.gamma21);
    iss.setThreshold32(s.gamma32);
    iss.setMinNeighbors(s.minNeighbors);
    iss.setNumberOfThreads(ompThreads(threads));
    pcl::PointCloud<pcl::PointXYZ> out;
    iss.compute(out);
    Keypoints kp;
    if (auto idx = iss.getKeypointsIndices()) {
      for (auto i : idx->indices) {
        kp.indices.push_back(i);
        kp.responses.push_back(iss.response(static_cast<std::size_t>(i)));
      }
    }
    std::vector<Eigen::Vector3f> pos;
    for (int i : kp.indices) pos.push_back(cloud.points[static_cast<std::size_t>(i)]);
    return keypointsFromPositions(cloud, pos, kp.responses);  // sorts and de-duplicates
  } catch (const std::exception& e) {
    return failed("ISS", e.what());
  }
}

Result<Keypoints> detectHarris3D(const Cloud& cloud, const Harris3DSettings& s, HarrisMethod m, int threads,
                                 double curvatureRadiusM) {
  using H = pcl::HarrisKeypoint3D<pcl::PointXYZ, pcl::PointXYZI, pcl::Normal>;
  auto normals = pcl_convert::toNormals(cloud);  // the shared normals
  if (m == HarrisMethod::Curvature) {
    // PCL's curvature response is pcl::Normal::curvature, which the shared normals (a direction
    // per point) do not carry: left at 0 every response was 0, no point was a maximum of
    // anything, and "Curvature3D" returned a thinned copy of the cloud. Computed here as PCL's
    // NormalEstimation would have, at the normals' radius.
    auto curvature = surfaceCurvature(cloud, curvatureRadiusM > 0.0 ? curvatureRadiusM : s.radiusM);
    if (!curvature) return curvature.status();
    for (std::size_t i = 0; i < cloud.size(); ++i) normals->points[i].curvature = (*curvature)[i];
  }
  try {
    H h(static_cast<H::ResponseMethod>(static_cast<int>(m)), static_cast<float>(s.radiusM),
        static_cast<float>(s.threshold));
    h.setInputCloud(pcl_convert::toXYZ(cloud));
    h.setNormals(normals);
    h.setSearchMethod(pcl::make_shared<NanoKdTree<pcl::PointXYZ>>());
    h.setNonMaxSupression(s.nonMaxSuppression);
    h.setRefine(s.refine);
    h.setNumberOfThreads(ompThreads(threads));
    pcl::PointCloud<pcl::PointXYZI> out;
    h.compute(out);
    return fromIntensityCloud(cloud, out);
  } catch (const std::exception& e) {
    return failed("Harris3D", e.what());
  }
}

// PCL 1.13's HarrisKeypoint6D::responseTomasi appends responses from its OpenMP loop in thread
// order, and the non-maximum step then indexes them as if in input order: with more than one
// thread the keypoints change from run to run. It runs single-threaded here until PCL is fixed.
Result<Keypoints> detectHarris6D(const Cloud& cloud, const Harris6DSettings& s, int /*threads*/) {
  using H = pcl::HarrisKeypoint6D<pcl::PointXYZRGB, pcl::PointXYZI, pcl::Normal>;
  try {
    H h(static_cast<float>(s.radiusM), static_cast<float>(s.threshold));
    h.setInputCloud(pcl_convert::toXYZRGB(cloud));
    h.setSearchMethod(pcl::make_shared<NanoKdTree<pcl::PointXYZRGB>>());
    h.setNonMaxSupression(s.nonMaxSuppression);
    h.setRefine(s.refine);
    h.setNumberOfThreads(1);
    pcl::PointCloud<pcl::PointXYZI> out;
    h.compute(out);
    return fromIntensityCloud(cloud, out);
  } catch (const std::exception& e) {
    return failed("Harris6D", e.what());
  }
}

}  // namespace loopscope::core::features
