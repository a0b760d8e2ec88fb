#pragma once
// Private to core: what code without PCL needs of SharedNeighbours.hpp: the lists' type, how they
// are made, and the scope that hands them to the trees.
#include <cstddef>
#include <memory>
#include <utility>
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

/// Makes `lists` the shared neighbours of the trees given a cloud on this thread while alive.
class SharedNeighboursScope {
 public:
  explicit SharedNeighboursScope(SharedNeighboursList lists) : previous_(std::move(current_)) {
    current_ = std::move(lists);
  }
  ~SharedNeighboursScope() { current_ = std::move(previous_); }
  SharedNeighboursScope(const SharedNeighboursScope&) = delete;
  SharedNeighboursScope& operator=(const SharedNeighboursScope&) = delete;

  /// The lists of the innermost scope alive on this thread (none outside any).
  static const SharedNeighboursList& current() { return current_; }

 private:
  SharedNeighboursList previous_;
  static inline thread_local SharedNeighboursList current_;
};

}  // namespace loopscope::core
