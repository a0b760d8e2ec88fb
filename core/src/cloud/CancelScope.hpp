#pragma once
// Private to core: makes PCL's long loops stop soon after a cancel request.
//
// PCL's detectors, descriptors and normal estimation run one loop over the cloud (OpenMP
// parallel where PCL wants it) with no way to interrupt it, and an exception thrown inside an
// OpenMP region terminates the process. Every one of those loops asks our search tree
// (NanoKdTree) for neighbours, so the tree is where we stop them: a tree built while a
// CancelScope is alive on the calling thread keeps that scope's token, and once the token is
// set it answers every query with no neighbours. The rest of PCL's loop then finishes in
// milliseconds (nothing to sum), and the caller, seeing the token, throws the result away and
// reports "cancelled". Results are unchanged while the token is not set.
#include <optional>

#include "loopscope/core/base/Progress.hpp"

namespace loopscope::core {

class CancelScope {
 public:
  explicit CancelScope(const CancelToken& token) : previous_(current_) { current_ = token; }
  ~CancelScope() { current_ = previous_; }
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

  /// The token of the innermost scope alive on this thread, if any.
  static const std::optional<CancelToken>& current() { return current_; }

 private:
  std::optional<CancelToken> previous_;
  static inline thread_local std::optional<CancelToken> current_;
};

}  // namespace loopscope::core
