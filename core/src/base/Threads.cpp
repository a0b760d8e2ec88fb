#include "loopscope/core/base/Threads.hpp"

#include <tbb/task_arena.h>

namespace loopscope::core {

void runWithThreads(int threads, const std::function<void()>& work) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute(work);
}

}  // namespace loopscope::core
