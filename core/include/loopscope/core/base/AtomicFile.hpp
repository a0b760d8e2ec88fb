#pragma once
// Atomic file writes: temp file in the same folder, flush + fsync, rename over the target.
// A crash or kill mid-write leaves either the old file or the new one, never a truncated one.
#include <cstdint>
#include <string>

#include "loopscope/core/base/Status.hpp"

namespace loopscope::core {

Status writeFileAtomically(const std::string& path, const std::string& contents);

/// Removes the temporary files writeFileAtomically left in `dir` (and below it, if `recursive`)
/// when its process was killed mid-write: ".NAME.tmp-PID-X" whose PID no longer runs. A living
/// writer's temporary file is left alone. Returns how many were removed.
std::size_t removeStaleTempFiles(const std::string& dir, bool recursive = false);
/// The largest file readWholeFile reads (manifests, configs, results, ASCII clouds, checksums):
/// 4 GiB, about 10^8 ASCII points. Bigger files are refused with a message, not read until memory runs out.
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t(4) << 30;

/// The whole of a regular file (pipes, devices and folders are refused: a FIFO would block).
Result<std::string> readWholeFile(const std::string& path);

}  // namespace loopscope::core
