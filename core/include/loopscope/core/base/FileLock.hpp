#pragma once
// An exclusive advisory lock (flock) on a folder or a lock file, held for the lifetime of the
// object. Two loopscope processes writing one output folder would interleave their files; the
// second one is refused instead. The kernel drops the lock when its process dies, so a killed
// run never leaves a stale lock behind.
#include <string>

#include "loopscope/core/base/Status.hpp"

namespace loopscope::core {

class FileLock {
 public:
  /// Exclusive: one holder (a writer). Shared: any number of holders (readers, e.g. windows that
  /// have a dataset open), and no exclusive holder meanwhile.
  enum class Mode { Exclusive, Shared };
  /// Locks `path`: a folder that exists, or a lock file that is created when missing. `what`
  /// names the thing for the message ("results folder R", "dataset D").
  static Result<FileLock> acquire(const std::string& path, const std::string& what, Mode mode = Mode::Exclusive);

  FileLock() = default;
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();

  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// The lock file of dataset folder `datasetDir`: `.NAME.build-lock` beside it (the folder itself
/// is replaced by a build). A build into it holds it exclusively, a window that has it open shared,
/// so `build --force` cannot swap a dataset out from under an open window.
std::string datasetLockPath(const std::string& datasetDir);

}  // namespace loopscope::core
