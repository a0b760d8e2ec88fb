#include "loopscope/core/raw/LaserLog.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace loopscope::core::raw {
namespace {
constexpr char kMagic[8] = {'L', 'S', 'L', 'A', 'S', 'E', 'R', '1'};
// Record: float64 t, float32 ranges[n], uint8 intensity[n].
std::uint64_t recordSize(int n) {
  return 8 + 5ull * static_cast<std::uint64_t>(n);
}
/// The stream failed: the system's reason (errno from the write that failed, e.g. ENOSPC).
Status writeFailed(const std::string& path) {
  const int err = errno;
  return makeError(ErrorCode::IoError,
                   path + ": write failed (" + (err ? std::strerror(err) : "the stream reported an error") + ")");
}
}  // namespace

Status LaserLogWriter::open(const std::string& path, int pointsPerLine) {
  path_ = path;
  pointsPerLine_ = pointsPerLine;
  errno = 0;
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) return makeError(ErrorCode::IoError, path + ": cannot be created");
  out_.write(kMagic, 8);
  const std::uint32_t n = static_cast<std::uint32_t>(pointsPerLine), reserved = 0;
  out_.write(reinterpret_cast<const char*>(&n), 4);
  out_.write(reinterpret_cast<const char*>(&reserved), 4);
  return out_ ? Status::ok() : writeFailed(path);
}

Status LaserLogWriter::write(const LaserLine& line) {
  if (static_cast<int>(line.ranges.size()) != pointsPerLine_ || line.intensity.size() != line.ranges.size()) {
    return makeError(ErrorCode::InvalidInput,
                     path_ + ": a laser line must have " + std::to_string(pointsPerLine_) + " points");
  }
  errno = 0;
  out_.write(reinterpret_cast<const char*>(&line.t), 8);
  out_.write(reinterpret_cast<const char*>(line.ranges.data()), static_cast<std::streamsize>(4 * line.ranges.size()));
  out_.write(reinterpret_cast<const char*>(line.intensity.data()), static_cast<std::streamsize>(line.intensity.size()));
  return out_ ? Status::ok() : writeFailed(path_);
}

Status LaserLogWriter::close() {
  errno = 0;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  if (!ok) {
    const Status failed = writeFailed(path_);
    out_.close();
    return failed;
  }
  out_.close();
  return out_ ? Status::ok() : writeFailed(path_);
}

Status LaserLogReader::open(const std::string& path) {
  path_ = path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return makeError(ErrorCode::NotFound, path + ": laser log not found");
  in_.open(path, std::ios::binary);
  char magic[8];
  std::uint32_t n = 0, reserved = 0;
  in_.read(magic, 8);
  in_.read(reinterpret_cast<char*>(&n), 4);
  in_.read(reinterpret_cast<char*>(&reserved), 4);
  if (!in_ || std::memcmp(magic, kMagic, 8) != 0 || n == 0 || n > 100000) {
    return makeError(ErrorCode::InvalidInput, path + ": not a loopscope laser log (bad header)");
  }
  pointsPerLine_ = static_cast<int>(n);
  recordBytes_ = recordSize(pointsPerLine_);
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if ((size - kHeaderBytes) % recordBytes_ != 0) {
    return makeError(ErrorCode::InvalidInput, path + ": truncated laser log (last record incomplete)");
  }
  count_ = static_cast<std::size_t>((size - kHeaderBytes) / recordBytes_);
  return Status::ok();
}

double LaserLogReader::timeOf(std::size_t index) {
  double t = std::nan("");
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(kHeaderBytes + index * recordBytes_));
  in_.read(reinterpret_cast<char*>(&t), 8);
  return t;
}

Result<LaserLine> LaserLogReader::read(std::size_t index) {
  if (index >= count_) return makeError(ErrorCode::InvalidInput, path_ + ": line index out of range");
  LaserLine line;
  line.ranges.resize(static_cast<std::size_t>(pointsPerLine_));
  line.intensity.resize(static_cast<std::size_t>(pointsPerLine_));
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(kHeaderBytes + index * recordBytes_));
  in_.read(reinterpret_cast<char*>(&line.t), 8);
  in_.read(reinterpret_cast<char*>(line.ranges.data()), 4 * pointsPerLine_);
  in_.read(reinterpret_cast<char*>(line.intensity.data()), pointsPerLine_);
  if (!in_) return makeError(ErrorCode::IoError, path_ + ": read failed");
  return line;
}

std::pair<std::size_t, std::size_t> LaserLogReader::linesBetween(double t0, double t1) {
  auto lowerBound = [&](double t) {
    std::size_t lo = 0, hi = count_;
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (timeOf(mid) < t)
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };
  const std::size_t first = lowerBound(t0);
  std::size_t last = lowerBound(std::nextafter(t1, 1e300));
  return {first, std::max(first, last)};
}

}  // namespace loopscope::core::raw
