#pragma once
// Basic cloud operations shared by every stage.
#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/cloud/Cloud.hpp"

namespace loopscope::core {

/// Drops points with a non-finite coordinate; organisation is lost.
Cloud removeNonFinite(const Cloud& cloud);

/// Voxel-grid downsampling (centroid per voxel), leaf in metres (the study uses 0.05 m).
/// Colours, normals and intensity are averaged per voxel. Deterministic.
Result<Cloud> voxelDownsample(const Cloud& cloud, double leafM);

/// A voxel leaf (metres) that brings `cloud` to at most `maxPoints` points with voxelDownsample,
/// close to the smallest that would (tested: within 25 %); 0 when it has no more than that already. The feature stages
/// need time and memory in proportion to the points (docs/reliability.md, "Huge clouds").
Result<double> voxelForMaxPoints(const Cloud& cloud, std::size_t maxPoints);

/// Mean nearest-neighbour distance (metres) over finite points; 0 for fewer than 2 points.
/// `maxSamples` > 0 evaluates an evenly spaced subset for speed.
double estimateResolution(const Cloud& cloud, std::size_t maxSamples = 0);

/// Normal estimation by PCA over a radius (metres), oriented towards `viewpoint`.
/// Points with too few neighbours get NaN normals.
/// Surface variation per point, lambda_min / (lambda_0 + lambda_1 + lambda_2) of the
/// neighbourhood covariance within `radiusM` (what PCL's NormalEstimation puts in
/// pcl::Normal::curvature; NaN where there are too few neighbours). The Cloud type does not
/// carry it, so the detectors that read it (Curvature3D) compute it with this.
Result<std::vector<float>> surfaceCurvature(const Cloud& cloud, double radiusM);

Status estimateNormals(Cloud& cloud, double radiusM,
                       const Eigen::Vector3f& viewpoint = Eigen::Vector3f(0.f, 0.f, 1e6f));

}  // namespace loopscope::core

namespace loopscope::core {
/// For each finite point of `query`, the distance (metres) to its nearest point in `reference`.
std::vector<float> nearestDistances(const Cloud& query, const Cloud& reference);
/// For each finite point of `query`, the distance (metres) to the local surface of `reference`:
/// |n . (p - q)| with q its nearest reference point and n that point's normal (the plain point
/// distance where the reference has no normal). Points farther than `maxDistanceM` from any
/// reference point are left out (they are outside the overlap).
std::vector<float> pointToPlaneDistances(const Cloud& query, const Cloud& reference, float maxDistanceM);
/// Median of a list of values (0 for an empty list).
double median(std::vector<float> values);
}  // namespace loopscope::core
