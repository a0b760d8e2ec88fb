#pragma once
// Private to core: neighbour lists several detectors share on one cloud (SharedNeighbours.hpp).
#include <string>
#include <vector>

#include "cloud/SharedNeighboursFwd.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"

namespace loopscope::core::features {

/// Lists for the searches two or more of `detectors` (with settings `s`), and the normal
/// estimation when `normalsToo`, make on `cloud`'s own points with a sorted tree: one list per
/// point at the largest of their radii, or none when fewer than two searches would share it.
/// Normals and detections of `cloud` (or of a copy with the same points) inside a
/// SharedNeighboursScope holding them give what they give without it.
SharedNeighboursList shareDetectorNeighbours(const Cloud& cloud, const std::vector<std::string>& detectors,
                                             const FeatureSettings& s, bool normalsToo, const CancelToken& cancel);

}  // namespace loopscope::core::features
