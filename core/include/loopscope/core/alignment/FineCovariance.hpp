#pragma once
// Uncertainty of a fine alignment: the 6x6 covariance of T_target_source at the ICP solution.
//
// Model (docs/alignment.md, "Uncertainty"): the point-to-plane residuals r_i = n_i . (T p_i - q_i)
// of the pairs at the solution, weighted by the Geman-McClure kernel at its final scale, as the
// ICP's last iteration weighs them. Gauss-Newton information H = sum w_i J_i J_i^T with
// J_i = [ (T p_i) x n_i ; n_i ], residual variance s^2 = sum w_i r_i^2 / (sum w_i - 6), and
// C = k s^2 H^-1 (Censi's Hessian estimate, ICRA 2007, without its data-derivative term).
// Neighbouring points are not independent measurements: they share the surface patch their
// normal was fitted on. k = (weighted pairs) / (occupied cells of the correlation length), so
// the information counts one measurement per patch, not per point; without k a 30,000-point
// submap claims a tenth of a millimetre.
//
// Convention: a left perturbation in the target frame, twist [phi; rho] (rotation first, as
// Se3.hpp): T_true = exp(xi) T_est with xi ~ N(0, C); radians and metres.
#include <Eigen/Geometry>
#include <cstddef>
#include <string>

#include "loopscope/core/cloud/Cloud.hpp"
#include "loopscope/core/geometry/Se3.hpp"

namespace loopscope::core {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct FineCovarianceSettings {
  double maxCorrespondenceDistanceM = 0.5;  ///< pairs farther apart are ignored, metres
  double kernelScaleM = 0.0;                ///< Geman-McClure scale, metres (<= 0: half the source resolution)
  double correlationLengthM = 0.0;          ///< patch size of one measurement, metres (<= 0: 4 x resolution)
  double normalRadiusM = 0.0;               ///< target normals when it has none, metres (<= 0: 4 x resolution)
};

struct FineCovariance {
  bool valid = false;
  std::string reason;                      ///< why not valid (too few pairs, no normals)
  Matrix6d covariance = Matrix6d::Zero();  ///< [phi; rho], rad^2 / m^2, see above
  double residualSigmaM = 0.0;             ///< s
  double pairWeight = 0.0;                 ///< sum of the kernel weights
  std::size_t pairs = 0;                   ///< pairs within the correspondence distance
  std::size_t patches = 0;                 ///< occupied correlation cells
  double inflation = 1.0;                  ///< k

  /// Standard deviations: rotation about x, y, z (degrees), translation along x, y, z (metres).
  Vector6d standardDeviations() const;
  /// The 1-sigma translation along the least-constrained direction (metres) and that unit direction.
  double worstTranslationSigmaM(Eigen::Vector3d* direction = nullptr) const;
};

FineCovariance estimateFineCovariance(const Cloud& source, const Cloud& target,
                                      const Eigen::Isometry3d& T_target_source,
                                      const FineCovarianceSettings& settings = {});

/// The covariance of a right perturbation, T_true = T_est exp(xi_r): Ad(T^-1) C Ad(T^-1)^T.
Matrix6d toRightPerturbation(const Matrix6d& leftCovariance, const Eigen::Isometry3d& T);
/// The inverse of a covariance whose eigenvalues are floored at 1e-12 of the largest, so an
/// unobservable direction gets a tiny, finite information instead of an infinite variance.
Matrix6d informationFromCovariance(const Matrix6d& covariance);

}  // namespace loopscope::core
