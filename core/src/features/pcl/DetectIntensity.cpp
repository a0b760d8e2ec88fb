// SIFT3D (pcl::SIFTKeypoint) and SUSAN3D (pcl::SUSANKeypoint): the detectors that read a
// per-point intensity. Coloured clouds use PCL's grey value (0.299 r + 0.587 g + 0.114 b);
// geometry-only clouds use height z for SIFT (PCL's "SIFT on z" tutorial) and the normal
// test alone for SUSAN (intensity test switched off with a negative threshold).
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/keypoints/sift_keypoint.h>
#include <pcl/keypoints/susan.h>

#include <algorithm>
#include <array>
#include <functional>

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
///
/// The tree also answers SIFT's second search of each point from its first. Per octave,
/// computeScaleSpace asks every point's neighbours within 3 times the largest scale (sorted),
/// then findScaleSpaceExtrema its 25 nearest, of which it reads only the set (the minimum and
/// maximum of their DoG values). When the sorted list holds more than k points and its k-th and
/// (k+1)-th distances are clearly apart (no tie to break, and apart by far more than the
/// rounding of a tree's pruning bounds, so no search could have kept another set) and inside
/// the radius by as much, its first k are that set; otherwise the tree is searched.
template <class PointIn>
class SiftTree : public NanoKdTree<PointIn> {
  using Base = NanoKdTree<PointIn>;

 public:
  using Base::nearestKSearch;
  using Base::radiusSearch;
  SiftTree() : Base(true) {}

  void setInputCloud(const typename Base::PointCloudConstPtr& cloud,
                     const pcl::IndicesConstPtr& indices = pcl::IndicesConstPtr()) override {
    Base::setInputCloud(cloud, indices);
    // About 230 bytes a point: a cloud above half a million points searches twice instead.
    const bool memo = !indices && cloud && cloud->size() <= kMaxMemoPoints;
    memo_.assign(memo ? cloud->size() : 0, Memo{});
  }

  int radiusSearch(const PointIn& point, double radius, pcl::Indices& k_indices, std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override {
    const int n = Base::radiusSearch(point, radius, k_indices, k_sqr_distances, max_nn);
    if (Memo* m = memoOf(point); m && max_nn == 0 && this->sorted_results_) {
      m->bound = static_cast<float>(radius * radius);
      m->size = static_cast<std::size_t>(n);
      m->kept = std::min<std::size_t>(m->size, kKept);
      std::copy_n(k_indices.begin(), m->kept, m->indices.begin());
      std::copy_n(k_sqr_distances.begin(), m->kept, m->d2.begin());
    }
    return n;
  }

  int nearestKSearch(const PointIn& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    const Memo* m = memoOf(point);
    const auto kk = static_cast<std::size_t>(k);
    if (m && k > 0 && m->size > kk && kk < m->kept) {
      const float last = m->d2[kk - 1], next = m->d2[kk];
      // 1e-4 relative: nanoflann's and FLANN's float pruning bounds err by about 1e-6.
      if (next - last > 1e-4f * next && next < m->bound * (1.f - 1e-4f)) {
        k_indices.assign(m->indices.begin(), m->indices.begin() + k);
        k_sqr_distances.assign(m->d2.begin(), m->d2.begin() + k);
        return k;
      }
    }
    return Base::nearestKSearch(point, k, k_indices, k_sqr_distances);
  }

 private:
  static constexpr std::size_t kKept = 26;  ///< PCL's SIFT asks 25, and the 26th tells them apart
  static constexpr std::size_t kMaxMemoPoints = std::size_t(1) << 19;
  struct Memo {
    std::size_t size = 0, kept = 0;  ///< size 0: no list (or an empty one)
    float bound = 0.f;               ///< the list's squared radius
    std::array<int, kKept> indices{};
    std::array<float, kKept> d2{};
  };
  Memo* memoOf(const PointIn& point) const {
    if (memo_.empty()) return nullptr;
    const PointIn* first = this->input_->data();
    const std::less<const PointIn*> before;
    if (before(&point, first) || !before(&point, first + memo_.size())) return nullptr;
    return &memo_[static_cast<std::size_t>(&point - first)];
  }
  mutable std::vector<Memo> memo_;  ///< by input point; SIFT runs on one thread
};

template <class PointIn>
class SiftOnNanoTree : public pcl::SIFTKeypoint<PointIn, pcl::PointWithScale> {
 protected:
  bool initCompute() override {
    if (!pcl::SIFTKeypoint<PointIn, pcl::PointWithScale>::initCompute()) return false;
    this->tree_ = pcl::make_shared<SiftTree<PointIn>>();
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
