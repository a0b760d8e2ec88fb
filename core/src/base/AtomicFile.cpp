#include "loopscope/core/base/AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace loopscope::core {
namespace fs = std::filesystem;

namespace {
std::string tempNameFor(const fs::path& target) {
  std::random_device rd;
  std::ostringstream name;
  name << "." << target.filename().string() << ".tmp-" << ::getpid() << "-" << std::hex << rd();
  return (target.parent_path() / name.str()).string();
}
}  // namespace

Status writeFileAtomically(const std::string& path, const std::string& contents) {
  const fs::path target = fs::absolute(path);
  const std::string tmp = tempNameFor(target);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    return makeError(ErrorCode::IoError, path + ": cannot create a temporary file in " + target.parent_path().string() +
                                             " (" + std::strerror(errno) + ")");
  }
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      return makeError(ErrorCode::IoError, path + ": write failed (" + why + ")");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    return makeError(ErrorCode::IoError, path + ": flushing to disk failed (" + why + ")");
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    return makeError(ErrorCode::IoError, path + ": rename failed (" + why + ")");
  }
  // Make the rename itself durable.
  const int dirFd = ::open(target.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dirFd >= 0) {
    ::fsync(dirFd);
    ::close(dirFd);
  }
  return Status::ok();
}

Result<std::string> readWholeFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return makeError(ErrorCode::NotFound, path + ": file not found");
  // A FIFO would block for ever and /dev/zero never ends: only regular files, of a size a text
  // file loopscope reads can have.
  if (!fs::is_regular_file(path, ec))
    return makeError(ErrorCode::InvalidInput, path + ": not a regular file (a folder, device or pipe?)");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxTextFileBytes)
    return makeError(ErrorCode::InvalidInput,
                     path + ": " + std::to_string(size >> 20) + " MiB is larger than any file loopscope reads whole (" +
                         std::to_string(kMaxTextFileBytes >> 20) + " MiB); is it the right file?");
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::IoError, path + ": cannot be opened for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace loopscope::core
