#pragma once
// Private to core: progress from inside PCL's long loops.
//
// PCL's normal estimation, detectors and descriptors run one loop over the cloud with no
// progress callback; on a cloud of 10^7 points that is minutes of silence. Every such loop asks
// our search tree (NanoKdTree) for neighbours, so the tree is where we count: a tree built while
// a SearchMeterScope is alive keeps that scope's meter, and each query it answers counts once.
// The meter turns the count into a fraction of the queries expected (one per point or keypoint
// per pass) and reports it at most every 0.5 % through the caller's ProgressFn, from whichever
// thread made the query (the callback must be thread-safe: terminalProgress locks, the GUI emits
// a queued signal). Results are unchanged.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>

#include "loopscope/core/base/Progress.hpp"

namespace loopscope::core {

class SearchMeter {
 public:
  /// Reports `what` from fraction `from` to `to` of the caller's progress as `expected` queries are made.
  SearchMeter(ProgressFn fn, std::string what, double expected, double from, double to)
      : fn_(std::move(fn)),
        what_(std::move(what)),
        expected_(std::max(1.0, expected)),
        from_(from),
        to_(to),
        step_(static_cast<unsigned long>(std::max(1.0, expected_ / 200.0))) {}

  void count() {
    const unsigned long n = done_.fetch_add(1, std::memory_order_relaxed) + 1;
    if (n % step_ == 0) report(n);
  }
  unsigned long queries() const { return done_.load(std::memory_order_relaxed); }

  /// The meter of the innermost scope alive on this thread, if any.
  static const std::shared_ptr<SearchMeter>& current() { return current_; }

 private:
  friend class SearchMeterScope;
  void report(unsigned long n) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock || !fn_) return;  // another thread is reporting: this tick is skipped
    // Passes over the cloud are not all known in advance: the fraction stops short of the end.
    const double f = std::min(0.99, static_cast<double>(n) / expected_);
    char text[160];
    if (expected_ >= 1e6)
      std::snprintf(text, sizeof(text), "%s: %.1f M of ~%.1f M neighbour searches", what_.c_str(), n / 1e6,
                    expected_ / 1e6);
    else
      std::snprintf(text, sizeof(text), "%s: %lu of ~%.0f neighbour searches", what_.c_str(), n, expected_);
    fn_(from_ + (to_ - from_) * f, text);
  }

  ProgressFn fn_;
  std::string what_;
  double expected_, from_, to_;
  unsigned long step_;
  std::atomic<unsigned long> done_{0};
  std::mutex mutex_;
  static inline thread_local std::shared_ptr<SearchMeter> current_;
};

/// Trees made on this thread while the scope is alive count their queries on `meter`.
class SearchMeterScope {
 public:
  explicit SearchMeterScope(std::shared_ptr<SearchMeter> meter) : previous_(SearchMeter::current_) {
    SearchMeter::current_ = std::move(meter);
  }
  ~SearchMeterScope() { SearchMeter::current_ = previous_; }
  SearchMeterScope(const SearchMeterScope&) = delete;
  SearchMeterScope& operator=(const SearchMeterScope&) = delete;

 private:
  std::shared_ptr<SearchMeter> previous_;
};

}  // namespace loopscope::core
