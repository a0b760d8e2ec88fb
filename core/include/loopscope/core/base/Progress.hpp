#pragma once
// Progress reporting and cooperative cancellation for long core calls.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

namespace loopscope::core {

/// Shared cancel flag. Copies share the same flag; setting it from any thread stops the work
/// at its next check.
class CancelToken {
 public:
  CancelToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void cancel() const { flag_->store(true); }
  bool cancelled() const { return flag_->load(); }
  void reset() const { flag_->store(false); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// fraction in [0, 1]; message says what is being done.
using ProgressFn = std::function<void(double fraction, const std::string& message)>;

inline void reportProgress(const ProgressFn& fn, double fraction, const std::string& message) {
  if (fn) fn(fraction, message);
}
/// A literal's message is made into a string only when someone listens (the coarse solver
/// reports 6 steps per solve of a few microseconds, most with no listener).
inline void reportProgress(const ProgressFn& fn, double fraction, const char* message) {
  if (fn) fn(fraction, std::string(message));
}

}  // namespace loopscope::core
