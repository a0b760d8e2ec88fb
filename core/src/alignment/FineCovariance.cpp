#include "loopscope/core/alignment/FineCovariance.hpp"

#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unordered_set>

#include "cloud/NanoKdTree.hpp"
#include "cloud/PclConvert.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"

namespace loopscope::core {
namespace {

/// Eigenvalues floored at 1e-12 of the largest; inverted when `invert`.
Matrix6d flooredSymmetric(const Matrix6d& M, bool invert) {
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(0.5 * (M + M.transpose()));
  Vector6d ev = es.eigenvalues();
  const double floor = std::max(1e-300, 1e-12 * ev.cwiseAbs().maxCoeff());
  for (int i = 0; i < 6; ++i) {
    ev(i) = std::max(ev(i), floor);
    if (invert) ev(i) = 1.0 / ev(i);
  }
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

std::uint64_t cellKey(const Eigen::Vector3d& p, double cell) {
  const auto q = [&](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / cell)) & 0x1fffff);
  };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

}  // namespace

Vector6d FineCovariance::standardDeviations() const {
  Vector6d s = covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  s.head<3>() *= 180.0 / M_PI;
  return s;
}

double FineCovariance::worstTranslationSigmaM(Eigen::Vector3d* direction) const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(covariance.bottomRightCorner<3, 3>());
  if (direction) *direction = es.eigenvectors().col(2);
  return std::sqrt(std::max(0.0, es.eigenvalues()(2)));
}

Matrix6d toRightPerturbation(const Matrix6d& C, const Eigen::Isometry3d& T) {
  // Ad(T^-1) for [phi; rho]: [[R^T, 0], [-R^T t^, R^T]].
  const Eigen::Matrix3d Rt = T.rotation().transpose();
  Matrix6d Ad = Matrix6d::Zero();
  Ad.topLeftCorner<3, 3>() = Rt;
  Ad.bottomRightCorner<3, 3>() = Rt;
  Ad.bottomLeftCorner<3, 3>() = -Rt * hat(T.translation());
  return Ad * C * Ad.transpose();
}

Matrix6d informationFromCovariance(const Matrix6d& covariance) {
  return flooredSymmetric(covariance, true);
}

FineCovariance estimateFineCovariance(const Cloud& sourceIn, const Cloud& targetIn, const Eigen::Isometry3d& T,
                                      const FineCovarianceSettings& s) {
  FineCovariance out;
  const Cloud source = removeNonFinite(sourceIn);
  Cloud target = removeNonFinite(targetIn);
  if (source.size() < 6 || target.size() < 6) {
    out.reason = "covariance: too few points (" + std::to_string(source.size()) + " source, " +
                 std::to_string(target.size()) + " target)";
    return out;
  }
  const double resolution = estimateResolution(source, 2000);
  const bool targetHasNormals =
      target.hasNormals() &&
      std::any_of(target.normals.begin(), target.normals.end(), [](const Eigen::Vector3f& n) { return n.allFinite(); });
  if (!targetHasNormals) {
    const double radius = s.normalRadiusM > 0.0 ? s.normalRadiusM : 4.0 * estimateResolution(target, 2000);
    if (const Status st = estimateNormals(target, radius); !st) {
      out.reason = "covariance: " + st.message();
      return out;
    }
  }
  const double scale = s.kernelScaleM > 0.0 ? s.kernelScaleM : 0.5 * resolution;
  const double cell = s.correlationLengthM > 0.0 ? s.correlationLengthM : 4.0 * resolution;
  if (!(scale > 0.0) || !(cell > 0.0)) {
    out.reason = "covariance: the source has no measurable resolution (all points coincide?)";
    return out;
  }
  NanoKdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(pcl_convert::toXYZ(target));
  const double max2 = s.maxCorrespondenceDistanceM * s.maxCorrespondenceDistanceM, s2 = scale * scale;
  Matrix6d H = Matrix6d::Zero();
  double sumWr2 = 0.0, sumW = 0.0;
  std::unordered_set<std::uint64_t> cells;
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  for (const auto& ps : source.points) {
    const Eigen::Vector3d p = T * ps.cast<double>();
    const pcl::PointXYZ query(float(p.x()), float(p.y()), float(p.z()));
    if (tree.nearestKSearch(query, 1, idx, d2) != 1 || d2[0] > max2) continue;
    const auto j = static_cast<std::size_t>(idx[0]);
    const Eigen::Vector3d n = target.normals[j].cast<double>();
    if (!n.allFinite()) continue;
    const double r = n.dot(p - target.points[j].cast<double>());
    const double w = s2 * s2 / ((s2 + r * r) * (s2 + r * r));  // Geman-McClure IRLS weight, w(0) = 1
    Vector6d J;
    J << p.cross(n), n;
    H.noalias() += w * J * J.transpose();
    sumWr2 += w * r * r;
    sumW += w;
    ++out.pairs;
    if (w > 0.5) cells.insert(cellKey(p, cell));
  }
  out.patches = cells.size();
  out.pairWeight = sumW;
  if (sumW <= 12.0 || out.patches < 6) {
    out.reason = "covariance: only " + std::to_string(out.pairs) + " point pairs (" + std::to_string(out.patches) +
                 " surface patches) at the solution";
    return out;
  }
  out.residualSigmaM = std::sqrt(sumWr2 / (sumW - 6.0));
  out.inflation = std::max(1.0, sumW / double(out.patches));
  const double variance = std::max(out.residualSigmaM * out.residualSigmaM, 1e-18);
  out.covariance = out.inflation * variance * flooredSymmetric(H, true);
  out.valid = out.covariance.allFinite();
  if (!out.valid) out.reason = "covariance: not finite";
  return out;
}

}  // namespace loopscope::core
