// SHOT and CSHOT of our own, bit-identical to PCL's (ShotKernel.hpp says why and how). Compiled
// with -ffp-contract=off (core/CMakeLists.txt): a fused multiply-add would round differently.
#include "features/pcl/ShotKernel.hpp"

#include <pcl/common/point_tests.h>
#include <pcl/features/shot.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "cloud/NeighbourKeys.hpp"
#include "cloud/SearchMeter.hpp"

namespace loopscope::core::features::shot {
namespace {

// PCL's constants (shot.hpp), the same literals.
constexpr double kRad45 = 0.78539816339744830961566084581988;
constexpr double kRad90 = 1.5707963267948966192313216916398;
constexpr double kRad135 = 2.3561944901923449288469825374596;
constexpr double kRadPi78 = 2.7488935718910690836548129603691;
constexpr int kSectors = 32;  // nr_grid_sector_ and maxAngularSectors_
constexpr int kShapeBins = 10;
constexpr int kColorBins = 30;

/// Eigen's Vector4f dot under SSE: lane products, then (p0 + p2) + (p1 + p3).
inline float dot4(const float* a, const float* b) {
  const float p0 = a[0] * b[0], p1 = a[1] * b[1], p2 = a[2] * b[2], p3 = a[3] * b[3];
  return (p0 + p2) + (p1 + p3);
}

/// One channel of a neighbour's vote (shape or colour): its bins start at `Offset` in the
/// descriptor, `Bins` + 1 to a volume (compile-time, so the modulos are multiplications).
template <int Offset, int Bins>
struct Channel {
  double bin;  ///< the neighbour's fractional bin, then its distance to the nearest bin centre
  int step = 0, volume = 0;
  double weight = 0.0;

  /// The bin interpolation (PCL: binDistance, step_index, intWeight). PCL's floor(bin + 0.5) is
  /// a truncation here: bin is in [0, Bins] (a clamped cosine or colour distance, scaled).
  void start(int desc, float* shot) {
    step = static_cast<int>(bin + 0.5);
    volume = Offset + desc * (Bins + 1);
    bin -= step;
    weight = (1 - std::abs(bin));
    if (bin > 0)
      shot[volume + ((step + 1) % Bins)] += static_cast<float>(bin);
    else
      shot[volume + ((step - 1 + Bins) % Bins)] -= static_cast<float>(bin);
  }
  /// Adds `v` to the bin of this step in volume `desc`.
  void add(float* shot, int desc, double v) const { shot[Offset + desc * (Bins + 1) + step] += static_cast<float>(v); }
  void sub(float* shot, int desc, double v) const { shot[Offset + desc * (Bins + 1) + step] -= static_cast<float>(v); }
};

/// Per-thread buffers.
struct Scratch {
  pcl::Indices nn, lrfNn;
  std::vector<float> d2, lrfD2;
  std::vector<std::uint64_t> sorted;             ///< (squared distance bits, index), see sortAsFlann
  Eigen::Matrix<double, Eigen::Dynamic, 4> vij;  // getLocalRF's, kept between keypoints
  std::vector<double> shape, color;
};

/// `nn` / `d2`, found within `radius`, ascending by (squared distance, index): FLANN's sorted
/// order (NeighbourKeys.hpp; its bucket sort, the tree's bound float(radius^2)).
void sortAsFlann(const pcl::Indices& nn, const std::vector<float>& d2, double radius, Scratch& s) {
  s.sorted.resize(nn.size());
  for (std::size_t i = 0; i < nn.size(); ++i) s.sorted[i] = neighbourKey(d2[i], static_cast<std::uint32_t>(nn[i]));
  sortNeighbourKeys(s.sorted, 0, static_cast<float>(radius * radius));
}

/// PCL's SHOTLocalReferenceFrameEstimation::getLocalRF of `q` over the neighbours in s.sorted
/// (FLANN's sorted order) within `radius`: 9 floats (x, y, z axes), false (NaN) where PCL's is.
template <class PointT>
bool localFrame(const PointT& q, const pcl::PointCloud<PointT>& surface, double radius, Scratch& s, float* out) {
  Eigen::Matrix3f rf;
  const Eigen::Vector4f& central_point = q.getVector4fMap();
  auto& vij = s.vij;
  if (static_cast<std::size_t>(vij.rows()) < s.sorted.size()) vij.resize(static_cast<Eigen::Index>(s.sorted.size()), 4);
  Eigen::Matrix3d cov_m = Eigen::Matrix3d::Zero();
  double distance = 0.0;
  double sum = 0.0;
  int valid_nn_points = 0;
  for (const std::uint64_t key : s.sorted) {
    const float d2 = keyDistance(key);
    Eigen::Vector4f pt = surface[keyIndex(key)].getVector4fMap();
    if (pt.head<3>() == central_point.head<3>()) continue;
    vij.row(valid_nn_points).matrix() = (pt - central_point).cast<double>();
    vij(valid_nn_points, 3) = 0;
    distance = radius - std::sqrt(static_cast<double>(d2));
    // PCL: cov_m += distance * (v^T v), which Eigen evaluates as (distance v_i) v_j.
    const double v[3] = {vij(valid_nn_points, 0), vij(valid_nn_points, 1), vij(valid_nn_points, 2)};
    for (int i = 0; i < 3; ++i) {
      const double dv = distance * v[i];
      for (int j = 0; j < 3; ++j) cov_m(i, j) += dv * v[j];
    }
    sum += distance;
    valid_nn_points++;
  }
  const auto invalid = [out] {
    std::fill(out, out + 9, std::numeric_limits<float>::quiet_NaN());
    return false;
  };
  if (valid_nn_points < 5) return invalid();
  cov_m /= sum;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov_m);
  const double& e1c = solver.eigenvalues()[0];
  const double& e2c = solver.eigenvalues()[1];
  const double& e3c = solver.eigenvalues()[2];
  if (!std::isfinite(e1c) || !std::isfinite(e2c) || !std::isfinite(e3c)) return invalid();
  Eigen::Vector4d v1 = Eigen::Vector4d::Zero();
  Eigen::Vector4d v3 = Eigen::Vector4d::Zero();
  v1.head<3>().matrix() = solver.eigenvectors().col(2);
  v3.head<3>().matrix() = solver.eigenvectors().col(0);
  // Each axis points to where most neighbours are; a tie is broken by the 5 around the median.
  const auto orient = [&](Eigen::Vector4d& v) {
    int plus = 0;
    for (int ne = 0; ne < valid_nn_points; ne++)
      if (vij.row(ne).dot(v) >= 0) plus++;
    plus = 2 * plus - valid_nn_points;
    if (plus == 0) {
      const int points = 5;
      const int medianIndex = valid_nn_points / 2;
      for (int i = -points / 2; i <= points / 2; i++)
        if (vij.row(medianIndex - i).dot(v) > 0) plus++;
      if (plus < points / 2 + 1) v *= -1;
    } else if (plus < 0) {
      v *= -1;
    }
  };
  orient(v1);
  orient(v3);
  rf.row(0).matrix() = v1.head<3>().cast<float>();
  rf.row(2).matrix() = v3.head<3>().cast<float>();
  rf.row(1).matrix() = rf.row(2).cross(rf.row(0));
  for (int d = 0; d < 3; ++d) {
    out[d] = rf.row(0)[d];
    out[3 + d] = rf.row(1)[d];
    out[6 + d] = rf.row(2)[d];
  }
  return true;
}

/// PCL's interpolateSingleChannel (shape) or interpolateDoubleChannel (shape and colour).
template <bool Color, class PointT>
void interpolate(const ShotInput<PointT>& in, std::size_t k, const float* f, Scratch& s, float* shot) {
  const PointT& q = in.keypoints[k];
  const float fx[4] = {f[0], f[1], f[2], 0.f}, fy[4] = {f[3], f[4], f[5], 0.f}, fz[4] = {f[6], f[7], f[8], 0.f};
  const double radius1_2 = in.radius / 2, radius3_4 = (in.radius * 3) / 4, radius1_4 = in.radius / 4;
  for (std::size_t i = 0; i < s.nn.size(); ++i) {
    if (!std::isfinite(s.shape[i])) continue;
    const PointT& p = in.surface[static_cast<std::size_t>(s.nn[i])];
    const float delta[4] = {p.x - q.x, p.y - q.y, p.z - q.z, 0.f};
    const double distance = std::sqrt(static_cast<double>(s.d2[i]));
    if (std::abs(distance - 0.0) < 1E-15) continue;
    double x = dot4(delta, fx), y = dot4(delta, fy), z = dot4(delta, fz);
    if (std::abs(y) < 1E-30) y = 0;
    if (std::abs(x) < 1E-30) x = 0;
    if (std::abs(z) < 1E-30) z = 0;
    const int bit4 = ((y > 0) || ((y == 0.0) && (x < 0))) ? 1 : 0;
    const int bit3 = ((x > 0) || ((x == 0.0) && (y > 0))) ? !bit4 : bit4;
    int desc = ((bit4 << 3) + (bit3 << 2)) << 1;
    if ((x * y > 0) || (x == 0.0))
      desc += (std::abs(x) >= std::abs(y)) ? 0 : 4;
    else
      desc += (std::abs(x) > std::abs(y)) ? 4 : 0;
    desc += z > 0 ? 1 : 0;
    desc += (distance > radius1_2) ? 2 : 0;

    Channel<0, kShapeBins> shape{s.shape[i]};
    Channel<kShapeLength, kColorBins> color{Color ? s.color[i] : 0.0};
    // `op` on the shape channel, then on the colour channel of CSHOT (PCL's order).
    const auto each = [&](auto&& op) {
      op(shape);
      if constexpr (Color) op(color);
    };
    each([&](auto& c) { c.start(desc, shot); });

    if (distance > radius1_2) {  // the outer sphere
      const double rd = (distance - radius3_4) / radius1_2;
      if (distance > radius3_4) {
        each([&](auto& c) { c.weight += 1 - rd; });
      } else {
        each([&](auto& c) {
          c.weight += 1 + rd;
          c.sub(shot, desc - 2, rd);
        });
      }
    } else {  // the inner sphere
      const double rd = (distance - radius1_4) / radius1_2;
      if (distance < radius1_4) {
        each([&](auto& c) { c.weight += 1 + rd; });
      } else {
        each([&](auto& c) {
          c.weight += 1 - rd;
          c.add(shot, desc + 2, rd);
        });
      }
    }

    double inclinationCos = z / distance;
    if (inclinationCos < -1.0) inclinationCos = -1.0;
    if (inclinationCos > 1.0) inclinationCos = 1.0;
    const double inclination = std::acos(inclinationCos);
    if (inclination > kRad90 || (std::abs(inclination - kRad90) < 1e-30 && z <= 0)) {
      const double id = (inclination - kRad135) / kRad90;
      if (inclination > kRad135) {
        each([&](auto& c) { c.weight += 1 - id; });
      } else {
        each([&](auto& c) {
          c.weight += 1 + id;
          c.sub(shot, desc + 1, id);
        });
      }
    } else {
      const double id = (inclination - kRad45) / kRad90;
      if (inclination < kRad45) {
        each([&](auto& c) { c.weight += 1 + id; });
      } else {
        each([&](auto& c) {
          c.weight += 1 - id;
          c.add(shot, desc - 1, id);
        });
      }
    }

    if (y != 0.0 || x != 0.0) {
      const double azimuth = std::atan2(y, x);
      const int sel = desc >> 2;
      const double span = kRad45, start = -kRadPi78;
      double ad = (azimuth - (start + span * sel)) / span;
      ad = (std::max)(-0.5, std::min(ad, 0.5));
      if (ad > 0) {
        const int next = (desc + 4) % kSectors;
        each([&](auto& c) {
          c.weight += 1 - ad;
          c.add(shot, next, ad);
        });
      } else {
        const int previous = (desc - 4 + kSectors) % kSectors;
        each([&](auto& c) {
          c.weight += 1 + ad;
          c.sub(shot, previous, ad);
        });
      }
    }
    each([&](auto& c) { shot[c.volume + c.step] += static_cast<float>(c.weight); });
  }
}

/// One keypoint, as SHOTEstimation / SHOTColorEstimation::computeFeature and computePointSHOT
/// do it, with its frame as SHOTEstimationBase::initCompute makes it.
template <bool Color, class PointT>
void describeOne(const ShotInput<PointT>& in, const std::vector<Lab>* surfaceLab, std::size_t k, Scratch& s,
                 float* row) {
  constexpr int length = Color ? kColorShapeLength : kShapeLength;
  const PointT& q = in.keypoints[k];
  const auto nanRow = [row] { std::fill(row, row + length, std::numeric_limits<float>::quiet_NaN()); };
  // The frame estimator's search of a non-finite point finds nothing: no frame, a NaN row.
  if (!pcl::isFinite(q)) return nanRow();
  const std::size_t found = static_cast<std::size_t>(in.tree.radiusSearch(q, in.radius, s.nn, s.d2, 0));
  if (in.lrfRadius == in.radius) {
    sortAsFlann(s.nn, s.d2, in.radius, s);
  } else {
    in.tree.radiusSearch(q, in.lrfRadius, s.lrfNn, s.lrfD2, 0);
    sortAsFlann(s.lrfNn, s.lrfD2, in.lrfRadius, s);
  }
  float f[9];
  if (!localFrame(q, in.surface, in.lrfRadius, s, f) || found == 0) return nanRow();
  const std::size_t m = s.nn.size();
  if (m < 5) return nanRow();  // PCL: "Neighborhood has less than 5 vertexes"
  // createBinDistanceShape
  s.shape.resize(m);
  const float fz[4] = {f[6], f[7], f[8], 0.f};
  for (std::size_t i = 0; i < m; ++i) {
    const float* n = in.normals[static_cast<std::size_t>(s.nn[i])].data_n;
    if (!std::isfinite(n[0]) || !std::isfinite(n[1]) || !std::isfinite(n[2])) {
      s.shape[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    double cosine = dot4(n, fz);
    if (cosine > 1.0) cosine = 1.0;
    if (cosine < -1.0) cosine = -1.0;
    s.shape[i] = ((1.0 + cosine) * kShapeBins) / 2;
  }
  if constexpr (Color) {
    float lRef, aRef, bRef;
    pcl::SHOTColorEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::SHOT1344>::RGB2CIELAB(q.r, q.g, q.b, lRef, aRef, bRef);
    lRef /= 100.0f;
    aRef /= 120.0f;
    bRef /= 120.0f;
    s.color.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
      const Lab& c = (*surfaceLab)[static_cast<std::size_t>(s.nn[i])];
      double d = (std::fabs(lRef - c.l) + ((std::fabs(aRef - c.a) + std::fabs(bRef - c.b)) / 2)) / 3;
      if (d > 1.0) d = 1.0;
      if (d < 0.0) d = 0.0;
      s.color[i] = d * kColorBins;
    }
  }
  std::fill(row, row + length, 0.f);
  interpolate<Color>(in, k, f, s, row);
  // normalizeHistogram: the L2 norm in double of float squares
  double norm = 0;
  for (int j = 0; j < length; ++j) norm += row[j] * row[j];
  norm = std::sqrt(norm);
  const auto divisor = static_cast<float>(norm);
  for (int j = 0; j < length; ++j) row[j] /= divisor;
}

}  // namespace

std::vector<Lab> labColours(const pcl::PointCloud<pcl::PointXYZRGB>& cloud) {
  std::vector<Lab> out(cloud.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cloud.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const auto& p = cloud[i];
                        Lab& c = out[i];
                        pcl::SHOTColorEstimation<pcl::PointXYZRGB, pcl::Normal, pcl::SHOT1344>::RGB2CIELAB(
                            p.r, p.g, p.b, c.l, c.a, c.b);
                        c.l /= 100.0f;
                        c.a /= 120.0f;
                        c.b /= 120.0f;
                      }
                    });
  return out;
}

template <class PointT>
bool describeRows(const ShotInput<PointT>& in, const std::vector<Lab>* surfaceLab, int threads,
                  const CancelToken& cancel, float* rows) {
  const bool color = surfaceLab != nullptr;
  if constexpr (!std::is_same_v<PointT, pcl::PointXYZRGB>) {
    if (color) return false;  // CSHOT needs colours
  }
  const std::size_t length = color ? kColorShapeLength : kShapeLength;
  // The caller's search meter on the workers too (their searches count as its), held by each task:
  // that reference also orders the workers' last use of it before the caller drops it.
  const std::shared_ptr<SearchMeter> meter = SearchMeter::current();
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, in.keypoints.size(), 4),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        thread_local Scratch scratch;
                        SearchMeterScope metered(meter);
                        for (std::size_t k = r.begin(); k != r.end(); ++k) {
                          if (cancel.cancelled()) return;
                          float* row = rows + k * length;
                          if constexpr (std::is_same_v<PointT, pcl::PointXYZRGB>) {
                            if (color) {
                              describeOne<true>(in, surfaceLab, k, scratch, row);
                              continue;
                            }
                          }
                          describeOne<false>(in, surfaceLab, k, scratch, row);
                        }
                      });
  });
  return !cancel.cancelled();
}

template bool describeRows<pcl::PointXYZ>(const ShotInput<pcl::PointXYZ>&, const std::vector<Lab>*, int,
                                          const CancelToken&, float*);
template bool describeRows<pcl::PointXYZRGB>(const ShotInput<pcl::PointXYZRGB>&, const std::vector<Lab>*, int,
                                             const CancelToken&, float*);

}  // namespace loopscope::core::features::shot
