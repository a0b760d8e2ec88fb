#pragma once
// Closed-form weighted rotation / rigid fits (Horn 1987; Arun, Huang, Blostein 1987).
#include <Eigen/Geometry>
#include <vector>

namespace loopscope::core {

/// argmin_R sum_i w_i ||b_i - R a_i||^2 over SO(3), no centring (for translation-invariant
/// measurements). Empty `weights` means all ones. The SVD's reflection is corrected.
Eigen::Matrix3d weightedRotation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                 const std::vector<double>& weights = {});

/// argmin_T sum_i w_i ||tgt_i - T src_i||^2 over SE(3) (centred Kabsch). Returns T_target_source.
Eigen::Isometry3d weightedRigidFit(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                                   const std::vector<double>& weights = {});

/// sum_i (a_i - c)(a_i - c)^T over the i whose weight is > 0.5 (all when `weights` is empty),
/// as six scalar sums.
Eigen::Matrix3d scatterMatrix(const std::vector<Eigen::Vector3d>& a, const Eigen::Vector3d& c = Eigen::Vector3d::Zero(),
                              const std::vector<double>& weights = {});
/// Ratio of the second to the first singular value of the centred point spread (0 for
/// coincident or collinear points, ~1 for a well-spread set). Rotation is unobservable when
/// this is ~0.
double spreadRank2Ratio(const std::vector<Eigen::Vector3d>& points);
/// spreadRank2Ratio(points) >= ratio, decided without the eigen solver when the spread's
/// invariants already bound the ratio well above `ratio` (the common, well-spread case).
bool spreadRank2AtLeast(const std::vector<Eigen::Vector3d>& points, double ratio);

}  // namespace loopscope::core
