#include "loopscope/core/base/FileLock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

namespace loopscope::core {
namespace fs = std::filesystem;

Result<FileLock> FileLock::acquire(const std::string& path, const std::string& what, Mode mode) {
  std::error_code ec;
  const bool folder = fs::is_directory(path, ec);
  const int fd = folder ? ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)
                        : ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    return makeError(ErrorCode::IoError, path + ": cannot open it to lock " + what + " (" + std::strerror(errno) + ")");
  if (::flock(fd, (mode == Mode::Shared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK)
      return makeError(ErrorCode::InvalidInput, what + " is in use by another loopscope process (lock " + path +
                                                    "); wait for it to finish, or choose another folder");
    return makeError(ErrorCode::IoError, path + ": cannot lock " + what + " (" + std::strerror(err) + ")");
  }
  FileLock lock;
  lock.fd_ = fd;
  return lock;
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

std::string datasetLockPath(const std::string& datasetDir) {
  std::error_code ec;
  fs::path dir = fs::absolute(datasetDir, ec).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "ds/" names ds
  return (dir.parent_path() / ("." + dir.filename().string() + ".build-lock")).string();
}

}  // namespace loopscope::core
