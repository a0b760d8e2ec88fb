#include "loopscope/core/base/AtomicFile.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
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

std::size_t removeStaleTempFiles(const std::string& dir, bool recursive) {
  std::size_t removed = 0;
  std::error_code ec;
  auto consider = [&](const fs::directory_entry& e) {
    const std::string name = e.path().filename().string();
    const auto tmp = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || tmp == std::string::npos || !e.is_regular_file(ec)) return;
    const std::string rest = name.substr(tmp + 5);  // PID-X
    const auto dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos || rest.find_first_not_of("0123456789") != dash) return;
    const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
    if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) {
      if (fs::remove(e.path(), ec)) ++removed;
    }
  };
  if (recursive) {
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      consider(*it);
  } else {
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
      consider(*it);
  }
  return removed;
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
