#pragma once
// Correspondences from a CSV file, so the coarse solver can run on matches from any tool.
//
// Two forms are read:
//  - loopscope's own `match --out X.csv`: a header naming source_x, source_y, source_z,
//    target_x, target_y, target_z (any order, other columns ignored) and optionally
//    descriptor_distance (then used by the best-N cap);
//  - plain rows `sx,sy,sz,tx,ty,tz` (a 7th number is the descriptor distance), with or without
//    a header line, separated by commas, semicolons, tabs or spaces.
// '#' starts a comment line. Every value must be a finite number; the error names file and line.
#include <string>

#include "loopscope/core/alignment/Correspondences.hpp"
#include "loopscope/core/base/Status.hpp"

namespace loopscope::core {

/// Most rows read from a correspondence file: far above what the solver accepts after its cap
/// (20000), so a bigger file is refused before it fills memory.
inline constexpr std::size_t kMaxCsvCorrespondences = 10'000'000;

Result<Correspondences> readCorrespondencesCsv(const std::string& path);

/// Parses `text` as read from `origin` (for messages); the file reader and the fuzz target use it.
Result<Correspondences> parseCorrespondencesCsv(const std::string& text, const std::string& origin);

}  // namespace loopscope::core
