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
// One comment is read: `# noise_bound_m=B` (match --out writes it: the noise bound align uses on
// those submaps), which `loopscope-batch coarse` takes when no --noise-bound is given.
#include <optional>
#include <string>

#include "loopscope/core/alignment/Correspondences.hpp"
#include "loopscope/core/base/Status.hpp"

namespace loopscope::core {

/// Most rows read from a correspondence file: far above what the solver accepts after its cap
/// (20000), so a bigger file is refused before it fills memory.
inline constexpr std::size_t kMaxCsvCorrespondences = 10'000'000;

/// The comment key of the noise bound line (`# noise_bound_m=0.096 ...`).
inline constexpr const char* kCsvNoiseBoundKey = "noise_bound_m";

/// What a correspondence file says about itself besides its rows.
struct CorrespondenceCsvNotes {
  std::optional<double> noiseBoundM;  ///< from `# noise_bound_m=B` (finite, > 0)
};

Result<Correspondences> readCorrespondencesCsv(const std::string& path, CorrespondenceCsvNotes* notes = nullptr);

/// The `# noise_bound_m=B (...)` line, newline included, that `match --out` and the GUI's
/// loop-closure export put before their CSV rows.
std::string noiseBoundCsvComment(double noiseBoundM);

/// Parses `text` as read from `origin` (for messages); the file reader and the fuzz target use it.
Result<Correspondences> parseCorrespondencesCsv(const std::string& text, const std::string& origin,
                                                CorrespondenceCsvNotes* notes = nullptr);

}  // namespace loopscope::core
