#pragma once
// Running work on a given number of threads, for callers outside core that do not see TBB.
#include <functional>

namespace loopscope::core {

/// Runs `work` in a TBB arena of `threads` workers (0 = all cores); the parallel loops inside
/// core's stages then use at most that many threads.
void runWithThreads(int threads, const std::function<void()>& work);

}  // namespace loopscope::core
