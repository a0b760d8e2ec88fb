#pragma once
// Private to core: the thread count of OpenMP regions (PCL's *OMP estimators, our own loops).

namespace loopscope::core {

/// `requested` (at least 1), or 1 in a ThreadSanitizer build: libgomp is not instrumented, so
/// TSan sees none of its barriers and would report every hand-over between its threads. The TBB
/// parallelism (descriptor chunks, matching, the compatibility graph, the study's jobs) is what the
/// tsan stage checks (docs/reliability.md, "Sanitizers"). Defined in OmpThreads.cpp, which the
/// tsan build instruments, so that files it leaves uninstrumented (the detectors) ask it too.
unsigned ompThreads(int requested);

}  // namespace loopscope::core
