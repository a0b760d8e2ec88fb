#include "loopscope/core/alignment/teaser/GncTls.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "loopscope/core/geometry/Kabsch.hpp"

namespace loopscope::core {
namespace {

/// The rotation is unobservable when the kept measurements are all parallel: spinning about
/// their common direction leaves the cost unchanged. S = sum of a a^T over the kept ones.
void finishObservable(GncTlsResult& res, const Eigen::Matrix3d& S) {
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(S).singularValues();
  if (!(sv(0) > 0.0) || std::sqrt(sv(1) / sv(0)) < 1e-6) {
    res.reason = "rotation unobservable: the inlier measurements are all parallel (collinear points)";
    return;
  }
  res.valid = true;
}

}  // namespace

GncTlsResult solveRotationGncTls(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                 const GncTlsSettings& s) {
  GncTlsResult res;
  solveRotationGncTls(a, b, s, res);
  return res;
}

void solveRotationGncTls(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                         const GncTlsSettings& s, GncTlsResult& res) {
  res.R.setIdentity();
  res.weights.clear();
  res.inliers.clear();
  res.iterations = 0;
  res.converged = false;
  res.valid = false;
  res.reason.clear();
  const std::size_t n = a.size();
  if (b.size() != n) {
    res.reason = "GNC-TLS: measurement lists differ in length";
    return;
  }
  if (n < 2) {
    res.reason = "GNC-TLS: at least 2 measurements are needed for a rotation, got " + std::to_string(n);
    return;
  }
  if (!(s.noiseBoundM > 0.0) || !std::isfinite(s.noiseBoundM)) {
    res.reason = "GNC-TLS: noise bound must be a positive number of metres";
    return;
  }
  if (!(s.gncFactor > 1.0)) {
    res.reason = "GNC-TLS: the GNC factor must be > 1";
    return;
  }
  const double c2 = s.noiseBoundM * s.noiseBoundM;
  res.weights.assign(n, 1.0);
  thread_local std::vector<double> r2;
  r2.resize(n);
  double mu = 1.0;
  double prevCost = 0.0;
  for (int it = 0; it < s.maxIterations; ++it) {
    res.iterations = it + 1;
    res.R = weightedRotation(a, b, res.weights);
    double maxR2 = 0.0;
    const Eigen::Matrix3d& R = res.R;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& u = a[i];
      const double ex = b[i].x() - (R(0, 0) * u.x() + R(0, 1) * u.y() + R(0, 2) * u.z());
      const double ey = b[i].y() - (R(1, 0) * u.x() + R(1, 1) * u.y() + R(1, 2) * u.z());
      const double ez = b[i].z() - (R(2, 0) * u.x() + R(2, 1) * u.y() + R(2, 2) * u.z());
      r2[i] = ex * ex + ey * ey + ez * ez;
      maxR2 = std::max(maxR2, r2[i]);
    }
    if (it == 0) {
      // GNC paper, TLS: mu_0 = c^2 / (2 r_max^2 - c^2). If every residual already fits the
      // bound the least-squares solution is the TLS solution.
      if (maxR2 <= c2) {
        res.converged = true;
        res.inliers.resize(n);
        for (std::size_t i = 0; i < n; ++i) res.inliers[i] = static_cast<int>(i);
        // R is the least-squares one already.
        finishObservable(res, scatterMatrix(a, Eigen::Vector3d::Zero(), res.weights));
        return;
      }
      mu = c2 / (2.0 * maxR2 - c2);
    }
    // TLS weight update (GNC paper, Eq. 14): 1 inside, 0 outside, a ramp in between.
    const double lo = mu / (mu + 1.0) * c2;
    const double hi = (mu + 1.0) / mu * c2;
    double cost = 0.0;
    bool binary = true;
    for (std::size_t i = 0; i < n; ++i) {
      double w;
      if (r2[i] >= hi) {
        w = 0.0;
      } else if (r2[i] <= lo) {
        w = 1.0;
      } else {
        w = std::sqrt(c2 * mu * (mu + 1.0) / r2[i]) - mu;
        binary = false;
      }
      res.weights[i] = w;
      cost += w * r2[i];
    }
    if (it > 0 && (std::abs(cost - prevCost) < s.costThreshold * std::max(cost, c2) || binary)) {
      res.converged = true;
      break;
    }
    prevCost = cost;
    mu *= s.gncFactor;
  }
  res.R = weightedRotation(a, b, res.weights);
  for (std::size_t i = 0; i < n; ++i) {
    if (res.weights[i] > 0.5) res.inliers.push_back(static_cast<int>(i));
  }
  if (res.inliers.size() < 2) {
    res.reason = "GNC-TLS: fewer than 2 measurements fit the noise bound";
    return;
  }
  finishObservable(res, scatterMatrix(a, Eigen::Vector3d::Zero(), res.weights));
}

bool allPairsRotationFits(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                          double noiseBoundM, Eigen::Isometry3d& out) {
  const std::size_t n = std::min(src.size(), tgt.size());
  if (n < 2 || src.size() != tgt.size() || !(noiseBoundM > 0.0)) return false;
  const Eigen::Isometry3d rigid = weightedRigidFit(src, tgt);
  const Eigen::Matrix3d fit = rigid.linear();
  thread_local std::vector<Eigen::Vector3d> d;
  d.resize(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = tgt[i] - fit * src[i];
    mean += d[i];
  }
  mean /= static_cast<double>(n);
  const double c2 = noiseBoundM * noiseBoundM;
  double most = 0.0;
  for (const auto& v : d) most = std::max(most, (v - mean).squaredNorm());
  // |d_j - d_i| <= |d_i - mean| + |d_j - mean|: all pairs fit when twice the largest does.
  if (!(4.0 * most <= c2)) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d di = d[i];
      for (std::size_t j = i + 1; j < n; ++j) {
        if (!((d[j] - di).squaredNorm() <= c2)) return false;
      }
    }
  }
  out = rigid;
  return true;
}

}  // namespace loopscope::core
