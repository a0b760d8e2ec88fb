#include "base/OmpThreads.hpp"

#include <algorithm>

namespace loopscope::core {

unsigned ompThreads(int requested) {
#if defined(__SANITIZE_THREAD__)
  (void)requested;
  return 1;
#else
  return static_cast<unsigned>(std::max(1, requested));
#endif
}

}  // namespace loopscope::core
