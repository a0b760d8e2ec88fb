#pragma once
// The kill / disk-full matrix of docs/reliability.md: run loopscope-batch and SIGKILL it at seeded
// points of an uninterrupted run's time; a small tmpfs that can be filled to the last byte.
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace loopscope::test {

/// Every regular file under `dir` (path relative to it -> bytes); empty when `dir` is missing.
inline std::map<std::string, std::string> filesUnder(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    out[std::filesystem::relative(e.path(), dir).string()] = ss.str();
  }
  return out;
}

/// Names of the temporary files writeFileAtomically leaves only when killed (".NAME.tmp-PID-X").
inline std::vector<std::string> tempFilesUnder(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& [name, bytes] : filesUnder(dir))
    if (name.find(".tmp") != std::string::npos || name.find(".partial") != std::string::npos) out.push_back(name);
  return out;
}

/// Milliseconds an uninterrupted `loopscope-batch ARGS...` takes, and its exit code.
struct TimedRun {
  int rc = -1;
  double ms = 0.0;
};

namespace detail {
inline pid_t spawnBatch(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(LOOPSCOPE_BATCH_EXE));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) {
      dup2(devnull, 1);
      dup2(devnull, 2);
    }
    execv(LOOPSCOPE_BATCH_EXE, argv.data());
    _exit(127);
  }
  return pid;
}
inline int exitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace detail

inline TimedRun timedBatch(const std::vector<std::string>& args) {
  TimedRun r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = detail::spawnBatch(args);
  if (pid < 0) return r;
  int status = 0;
  waitpid(pid, &status, 0);
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r.rc = detail::exitCode(status);
  return r;
}

/// Runs `loopscope-batch ARGS...` and SIGKILLs it after `delayMs`. Returns true when the kill came
/// while it was still running, false when it had already exited.
inline bool batchKilledAfter(const std::vector<std::string>& args, double delayMs) {
  const pid_t pid = detail::spawnBatch(args);
  if (pid < 0) return false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long>(delayMs * 1e3));
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return true;
}

/// Kill points: for each seed one time drawn uniformly in 5..95 % of `wholeMs`.
inline std::vector<double> killDelaysMs(double wholeMs, std::initializer_list<unsigned> seeds) {
  std::vector<double> out;
  for (unsigned seed : seeds) {
    std::mt19937 rng(seed);
    out.push_back(std::uniform_real_distribution<double>(0.05, 0.95)(rng) * wholeMs);
  }
  return out;
}

/// A tmpfs of `size` (mount(8) syntax: "64k") mounted at `at` for the object's life; needs root.
class SmallDisk {
 public:
  SmallDisk(const std::filesystem::path& at, const std::string& size) : at_(at) {
    std::filesystem::create_directories(at);
    mounted_ = ::mount("tmpfs", at.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    if (!mounted_)
      why_ =
          std::string("cannot mount a small tmpfs here (") + std::strerror(errno) + "; needs root): disk-full untested";
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(at_.c_str(), MNT_DETACH);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::filesystem::path& path() const { return at_; }
  /// Takes every free byte left (a file `.filler`), so the next write fails with ENOSPC.
  void fill() const {
    const int fd = ::open((at_ / ".filler").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) return;
    const std::string block(4096, 'x');
    while (::write(fd, block.data(), block.size()) > 0) {
    }
    while (::write(fd, block.data(), 1) > 0) {
    }
    ::close(fd);
  }

 private:
  std::filesystem::path at_;
  bool mounted_ = false;
  std::string why_;
};

}  // namespace loopscope::test
