#pragma once
// Robust rotation by graduated non-convexity with a truncated-least-squares cost
// (Yang, Antonante, Tzoumas, Carlone, "Graduated Non-Convexity for Robust Spatial
// Perception", RA-L 2020), as TEASER's rotation stage.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace loopscope::core {

struct GncTlsSettings {
  /// TLS threshold c-bar on the residual norm ||b_i - R a_i||, metres. For TEASER's
  /// translation-invariant measurements this is 2 * the point noise bound.
  double noiseBoundM = 0.1;
  double gncFactor = 1.4;   ///< mu <- gncFactor * mu each outer iteration (GNC paper)
  int maxIterations = 100;  ///< outer GNC iterations
  /// Stop when the weighted cost changes by less than this fraction of itself (GNC paper:
  /// "until convergence of the cost"), or when all weights are binary.
  double costThreshold = 1e-6;
};

struct GncTlsResult {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  std::vector<double> weights;  ///< final GNC weight per measurement, in [0, 1]
  std::vector<int> inliers;     ///< measurements with weight > 0.5, ascending
  int iterations = 0;
  bool converged = false;
  bool valid = false;
  std::string reason;  ///< why it is invalid
};

/// Minimises sum_i min(||b_i - R a_i||^2 / c^2, 1) over SO(3). Each iteration is a weighted
/// Horn/Kabsch SVD followed by the TLS weight update of GNC (RA-L 2020, Eq. 14).
GncTlsResult solveRotationGncTls(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                 const GncTlsSettings& settings = {});
/// The same into `out`, reusing its buffers' memory (for callers that solve many problems).
void solveRotationGncTls(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                         const GncTlsSettings& settings, GncTlsResult& out);

/// The rotation stage over all pairs of a point set (TIMs a_ij = src_j - src_i, b_ij = tgt_j -
/// tgt_i) when its first GNC-TLS iteration is already the answer: the least-squares rotation
/// fits every pair within `noiseBoundM`, so solveRotationGncTls on those n (n - 1) / 2 TIMs would
/// stop there with all weights 1. Computed in O(n) instead of O(n^2): the pairs' cross-covariance
/// is n x the centred one (sum_{i<j} a_ij b_ij^T = n sum_i (s_i - s)(t_i - t)^T), and a pair's
/// residual is the difference of two points' residuals d_i = t_i - R s_i. Returns false when
/// some pair does not fit (then run GNC-TLS on the TIMs); `fit`, the least-squares rigid fit
/// (weightedRigidFit) whose rotation is the answer, is set only on true.
bool allPairsRotationFits(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                          double noiseBoundM, Eigen::Isometry3d& fit);

}  // namespace loopscope::core
