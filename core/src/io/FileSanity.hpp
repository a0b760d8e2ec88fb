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

/// Checks the PCD header, that the data section is as long as the header says and that the
/// claimed points fit the file (ascii: two characters a value; compressed: LZF's ratio).
Status checkPcdFile(const std::string& path);
/// Checks the PLY magic, format line, end_header, that the element counts fit the file and that
/// a range grid matches the vertex count.
Status checkPlyFile(const std::string& path);

}  // namespace loopscope::core
