#pragma once
// Private to core: what code without PCL needs of SharedNeighbours.hpp.
#include <cstddef>
#include <memory>
#include <vector>

#include "loopscope/core/base/Progress.hpp"
#include "loopscope/core/cloud/Cloud.hpp"

namespace loopscope::core {

class SharedNeighbours;
using SharedNeighboursList = std::vector<std::shared_ptr<const SharedNeighbours>>;

/// The lists of `cloud`'s points at `radius` (the exact value the trees will be asked with), on
/// the calling arena's threads. Null when cancelled, or when they would hold more than
/// `maxEntries` neighbours (the memory they would take is then better left to the searches).
std::shared_ptr<const SharedNeighbours> buildSharedNeighbours(const Cloud& cloud, double radius, std::size_t maxEntries,
                                                              const CancelToken& cancel);

}  // namespace loopscope::core
