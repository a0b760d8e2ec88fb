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
#include "cloud/FlannKdTree.hpp"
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

using Harris6D = pcl::HarrisKeypoint6D<pcl::PointXYZRGB, pcl::PointXYZI, pcl::Normal>;

// Harris6D keeps the normals and intensity gradients it makes in private members, which its
// protected response and refinement steps read. The one standard way in: an explicit
// instantiation may name a private member ([temp.spec] 13.9.1), and this one hands out a pointer
// to it through a friend function.
template <class Tag, typename Tag::type Member>
struct PrivateMember {
  friend typename Tag::type memberOf(Tag) { return Member; }
};
struct Harris6DNormals {
  using type = pcl::PointCloud<pcl::Normal>::Ptr Harris6D::*;
  friend type memberOf(Harris6DNormals);
};
struct Harris6DGradients {
  using type = pcl::PointCloud<pcl::IntensityGradient>::Ptr Harris6D::*;
  friend type memberOf(Harris6DGradients);
};
template struct PrivateMember<Harris6DNormals, &Harris6D::normals_>;
template struct PrivateMember<Harris6DGradients, &Harris6D::intensity_gradients_>;

/// PCL's HarrisKeypoint6D with the normals and intensity gradients it makes for itself searched
/// on FlannKdTree. Its detectKeypoints builds both estimators with their own FLANN trees, and
/// the gradient estimator runs an OpenMP team of every core: each of its queries opened a nested
/// OpenMP region, 38 % of Harris6D's time in futex calls (perf, issue 17). Here the same two
/// PCL classes run single-threaded on the same FLANN index (so the same neighbours in the same
/// order, and the same bits), and the rest is PCL's own steps in PCL's order: the gradients
/// normalised (PCL's constant 200 on the squared length), responseTomasi, the maxima over the
/// search tree, refineCorners. Tested to give PCL's keypoints bit for bit.
class Harris6DOnFlannTrees : public Harris6D {
 public:
  Harris6DOnFlannTrees(const Harris6DSettings& s)
      : Harris6D(static_cast<float>(s.radiusM), static_cast<float>(s.threshold)),
        threshold_(static_cast<float>(s.threshold)),
        nonMax_(s.nonMaxSuppression),
        refine_(s.refine) {
    setNonMaxSupression(nonMax_);
    setRefine(refine_);
    setNumberOfThreads(1);
  }

 protected:
  void detectKeypoints(pcl::PointCloud<pcl::PointXYZI>& output) override {
    auto& normals = this->*memberOf(Harris6DNormals{});
    auto& gradients = this->*memberOf(Harris6DGradients{});
    if (surface_->isOrganized() || !normals->empty()) {
      Harris6D::detectKeypoints(output);  // PCL's integral-image normals, or normals given
      return;
    }
    pcl::NormalEstimation<pcl::PointXYZRGB, pcl::Normal> ne;
    ne.setInputCloud(surface_);
    ne.setSearchMethod(pcl::make_shared<FlannKdTree<pcl::PointXYZRGB>>());
    ne.setRadiusSearch(search_radius_);
    ne.compute(*normals);

    auto grey = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
    grey->resize(surface_->size());
    for (std::size_t i = 0; i < surface_->size(); ++i) {
      const auto& p = (*surface_)[i];
      auto& q = (*grey)[i];
      q.x = p.x;
      q.y = p.y;
      q.z = p.z;
      // PCL's grey value, in double as there: (0.114 b + 0.587 g + 0.2989 r) / 256.
      q.intensity = static_cast<float>(0.00390625 * (0.114 * float(p.b) + 0.5870 * float(p.g) + 0.2989 * float(p.r)));
    }
    pcl::copyPointCloud(*surface_, *grey);  // PCL's header and flags
    pcl::IntensityGradientEstimation<pcl::PointXYZI, pcl::Normal, pcl::IntensityGradient> ge;
    ge.setInputCloud(grey);
    ge.setInputNormals(normals);
    ge.setRadiusSearch(search_radius_);
    ge.setSearchMethod(pcl::make_shared<FlannKdTree<pcl::PointXYZI>>());
    ge.setNumberOfThreads(1);
    ge.compute(*gradients);
    for (auto& g : *gradients) {
      float len = g.gradient_x * g.gradient_x + g.gradient_y * g.gradient_y + g.gradient_z * g.gradient_z;
      if (len > 200.0) {
        len = static_cast<float>(1.0 / std::sqrt(len));
        g.gradient_x *= len;
        g.gradient_y *= len;
        g.gradient_z *= len;
      } else {
        g.gradient_x = g.gradient_y = g.gradient_z = 0;
      }
    }

    pcl::PointCloud<pcl::PointXYZI> response;
    response.reserve(input_->size());
    responseTomasi(response);
    if (!nonMax_) {
      output = response;
      output.is_dense = input_->is_dense;
      for (std::size_t i = 0; i < response.size(); ++i) keypoints_indices_->indices.push_back(static_cast<int>(i));
      return;
    }
    output.clear();
    output.reserve(response.size());
    pcl::Indices nn;
    std::vector<float> d2;
    for (std::size_t i = 0; i < response.size(); ++i) {
      if (!pcl::isFinite(response[i]) || response[i].intensity < threshold_) continue;
      tree_->radiusSearch(static_cast<pcl::index_t>(i), search_radius_, nn, d2);
      const bool isMax = std::none_of(nn.begin(), nn.end(),
                                      [&](pcl::index_t j) { return response[i].intensity < response[j].intensity; });
      if (!isMax) continue;
      output.push_back(response[i]);
      keypoints_indices_->indices.push_back(static_cast<int>(i));
    }
    if (refine_) refineCorners(output);
    output.height = 1;
    output.width = static_cast<std::uint32_t>(output.size());
    output.is_dense = true;
  }

 private:
  float threshold_;
  bool nonMax_;
  bool refine_;
};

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
// `pclOwnTrees`: PCL's class as it is (its normals and gradients on FLANN trees of its own).
Result<Keypoints> detectHarris6D(const Cloud& cloud, const Harris6DSettings& s, int /*threads*/, bool pclOwnTrees) {
  try {
    Harris6DOnFlannTrees ours(s);
    Harris6D plain(static_cast<float>(s.radiusM), static_cast<float>(s.threshold));
    plain.setNonMaxSupression(s.nonMaxSuppression);
    plain.setRefine(s.refine);
    plain.setNumberOfThreads(1);
    Harris6D& h = pclOwnTrees ? plain : ours;
    h.setInputCloud(pcl_convert::toXYZRGB(cloud));
    h.setSearchMethod(pcl::make_shared<NanoKdTree<pcl::PointXYZRGB>>());
    pcl::PointCloud<pcl::PointXYZI> out;
    h.compute(out);
    return fromIntensityCloud(cloud, out);
  } catch (const std::exception& e) {
    return failed("Harris6D", e.what());
  }
}

}  // namespace loopscope::core::features
