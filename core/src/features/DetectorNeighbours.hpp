#pragma once
// Private to core: neighbour lists several detectors share on one cloud (SharedNeighbours.hpp).
#include <string>
#include <vector>

#include "cloud/SharedNeighboursFwd.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"

namespace loopscope::core::features {

/// Lists for every radius at which two or more of `detectors` (with settings `s`) search
/// `cloud`'s own points on a sorted tree. Detections of `cloud` (or of a copy with the same
/// points) inside a SharedNeighboursScope holding them give the keypoints they give without it.
SharedNeighboursList shareDetectorNeighbours(const Cloud& cloud, const std::vector<std::string>& detectors,
                                             const FeatureSettings& s, const CancelToken& cancel);

}  // namespace loopscope::core::features
