#include "loopscope/core/geometry/Kabsch.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace loopscope::core {
namespace {
double weightAt(const std::vector<double>& w, std::size_t i) {
  return w.empty() ? 1.0 : w[i];
}

/// R = argmax tr(R^T H^T) for H = sum w a b^T (Arun et al. 1987, with Umeyama's reflection fix).
Eigen::Matrix3d rotationFromCrossCovariance(const Eigen::Matrix3d& H) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return V * D * U.transpose();
}
}  // namespace

Eigen::Matrix3d weightedRotation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                 const std::vector<double>& weights) {
  // Nine scalar sums: Eigen's a * b^T builds a 3x3 temporary per term, and this runs once per
  // GNC iteration over up to 20000 measurements.
  double h[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weightAt(weights, i);
    if (w == 0.0) continue;
    const double ax = w * a[i].x(), ay = w * a[i].y(), az = w * a[i].z();
    const double bx = b[i].x(), by = b[i].y(), bz = b[i].z();
    h[0] += ax * bx;
    h[1] += ax * by;
    h[2] += ax * bz;
    h[3] += ay * bx;
    h[4] += ay * by;
    h[5] += ay * bz;
    h[6] += az * bx;
    h[7] += az * by;
    h[8] += az * bz;
  }
  Eigen::Matrix3d H;
  H << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8];
  return rotationFromCrossCovariance(H);
}

Eigen::Isometry3d weightedRigidFit(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                                   const std::vector<double>& weights) {
  const std::size_t n = std::min(src.size(), tgt.size());
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  double wsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weightAt(weights, i);
    cs += w * src[i];
    ct += w * tgt[i];
    wsum += w;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!(wsum > 0.0)) return T;
  cs /= wsum;
  ct /= wsum;
  // Nine scalar sums, each term (w a_r) b_c as Eigen's outer product forms it (the same
  // bits), without its 3x3 temporary per point.
  double h[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = weightAt(weights, i) * (src[i] - cs), b = tgt[i] - ct;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h[3 * r + c] += a(r) * b(c);
  }
  Eigen::Matrix3d H;
  H << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8];
  T.linear() = rotationFromCrossCovariance(H);
  T.translation() = ct - T.linear() * cs;
  return T;
}

Eigen::Matrix3d scatterMatrix(const std::vector<Eigen::Vector3d>& a, const Eigen::Vector3d& c,
                              const std::vector<double>& weights) {
  // Six scalar sums: Eigen's (a - c) (a - c)^T builds a 3x3 temporary per point.
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!weights.empty() && !(weights[i] > 0.5)) continue;
    const double x = a[i].x() - c.x(), y = a[i].y() - c.y(), z = a[i].z() - c.z();
    xx += x * x;
    xy += x * y;
    xz += x * z;
    yy += y * y;
    yz += y * z;
    zz += z * z;
  }
  Eigen::Matrix3d S;
  S << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return S;
}

double spreadRank2Ratio(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2) return 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  const Eigen::Matrix3d C = scatterMatrix(points, c);
  // C is symmetric positive semi-definite, so its singular values are its eigenvalues. The
  // closed-form 3x3 solver costs a fraction of an iterative SVD and gets the largest eigenvalue
  // and its eigenvector to rounding, but the smaller eigenvalues only to ~sqrt(eps) x the
  // largest (its cubic's roots); so the second comes from the 2x2 spread across the first
  // direction, whose closed form is exact to rounding.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(C);
  const double largest = eig.eigenvalues()(2);
  if (!(largest > 0.0)) return 0.0;
  const Eigen::Vector3d v = eig.eigenvectors().col(2);
  const Eigen::Vector3d e1 = v.unitOrthogonal(), e2 = v.cross(e1);
  const double a = e1.dot(C * e1), b = e1.dot(C * e2), d = e2.dot(C * e2);
  const double second = 0.5 * (a + d) + std::hypot(0.5 * (a - d), b);
  return std::sqrt(std::clamp(second / largest, 0.0, 1.0));
}

bool spreadRank2AtLeast(const std::vector<Eigen::Vector3d>& points, double ratio) {
  if (points.size() >= 2 && ratio > 0.0) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : points) c += p;
    c /= static_cast<double>(points.size());
    const Eigen::Matrix3d S = scatterMatrix(points, c);
    // With eigenvalues l1 >= l2 >= l3 >= 0 of S: l1 <= trace, and the sum of its principal 2x2
    // minors m2 = l1 l2 + l1 l3 + l2 l3 <= 3 l1 l2, so l2 / l1 >= m2 / (3 trace^2). The ratio
    // asked for is sqrt(l2 / l1); 1 % on top covers the rounding of m2 (where m2 is this large
    // against trace^2 it has no cancellation to speak of).
    const double trace = S.trace();
    const double m2 = S(0, 0) * S(1, 1) - S(0, 1) * S(0, 1) + S(0, 0) * S(2, 2) - S(0, 2) * S(0, 2) +
                      S(1, 1) * S(2, 2) - S(1, 2) * S(1, 2);
    if (trace > 0.0 && m2 >= 1.01 * 3.0 * ratio * ratio * trace * trace) return true;
  }
  return spreadRank2Ratio(points) >= ratio;
}

}  // namespace loopscope::core
