#pragma once
// Private to core: header checks done before PCL's readers see a file, because PCL 1.13's PCD
// reader crashes on some malformed headers instead of returning an error.
#include <cstdint>
#include <string>

#include "loopscope/core/base/Status.hpp"

namespace loopscope::core {

/// The most points (or PLY elements) a cloud file may claim: 2^31 - 1, PCL's index range. A
/// header claiming more, or more than the file's size can hold, is refused before anything is
/// allocated.
constexpr std::uint64_t kMaxCloudPoints = 2147483647ull;

/// The largest |coordinate| a loaded point may have, metres (after any offset): beyond ~1e19
/// the squared distances every neighbour search compares overflow single precision, so a
/// kd-tree can no longer tell near from far and each query visits every point (fuzz_cloud: a
/// 25,600-point PLY at 1e35 m took 2 s to `info`, 27 s under ASan). No survey coordinate comes
/// near it (ECEF is 6.4e6 m).
constexpr double kMaxCoordinateM = 1e18;
/// An error naming `path` when `maxAbs` (the largest finite |coordinate| as stored) exceeds
/// kMaxCoordinateM.
Status checkCoordinateMagnitude(const std::string& path, double maxAbs);

/// Checks the PCD header, that the data section is as long as the header says and that the
/// claimed points fit the file (ascii: two characters a value; compressed: LZF's ratio).
Status checkPcdFile(const std::string& path);
/// Checks the PLY magic, format line, end_header, that the element counts fit the file and that
/// a range grid matches the vertex count.
Status checkPlyFile(const std::string& path);

}  // namespace loopscope::core
