#pragma once
// Private to core: the study results folder - the stamp (resume key), part files and the
// assembled tables, written from the parts in dataset order so they never depend on timing.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/study/StudyConfig.hpp"

namespace loopscope::core::study {

inline constexpr const char* kStampName = "study.json";

nlohmann::json makeStamp(const StudyConfig& config, const Manifest& manifest, const std::string& checksum,
                         int shardIndex, int shardCount, const std::vector<std::string>& submaps);
/// Same config, dataset checksum and shard.
bool sameStudy(const nlohmann::json& a, const nlohmann::json& b);
/// Which of those differ, for the refusal message.
std::string stampDifference(const nlohmann::json& a, const nlohmann::json& b);
/// Removes parts, cells and tables (not other files).
void clearResults(const std::string& outDir);

/// The part of one unit; nullopt when it is missing or damaged (then it counts as not done).
std::optional<nlohmann::json> readPart(const std::filesystem::path& p);
std::optional<nlohmann::json> readPart(const std::string& outDir, const std::string& kind, std::size_t index,
                                       const std::string& id);
bool partExists(const std::string& outDir, const std::string& kind, std::size_t index, const std::string& id);
Status writePart(const std::string& outDir, const std::string& kind, std::size_t index, const std::string& id,
                 const nlohmann::json& part);

/// Writes features.csv, pipeline.csv, cells/, repeatability.csv and summary.json from the
/// parts. `wallSeconds`: this run; `wallSecondsAllRuns`: with the runs it resumed (merge: the
/// shards' sum). Returns whether every unit of the folder's shard has a part.
/// An error naming `path` unless `stamp` has what the outputs are assembled from (shard "K/N",
/// units.lc and units.submap id arrays, config and featureSettings objects).
Status checkStamp(const nlohmann::json& stamp, const std::string& path);

Result<bool> assembleOutputs(const std::string& outDir, double wallSeconds, int jobs, double wallSecondsAllRuns);

}  // namespace loopscope::core::study
