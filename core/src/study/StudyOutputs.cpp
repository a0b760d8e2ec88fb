#include "study/StudyOutputs.hpp"

#include <filesystem>

#include "base/JsonUtil.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/base/Version.hpp"
#include "study/PaperComparison.hpp"
#include "study/StudyUnits.hpp"
#include "study/SuccessSensitivity.hpp"

namespace loopscope::core::study {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path partPath(const std::string& outDir, const std::string& kind, std::size_t index, const std::string& id) {
  return fs::path(outDir) / "parts" / partFileName(kind, index, id);
}

std::pair<int, int> shardOf(const json& stamp) {
  const std::string s = stamp.value("shard", std::string("1/1"));
  const auto slash = s.find('/');
  return {std::stoi(s.substr(0, slash)), std::stoi(s.substr(slash + 1))};
}

}  // namespace

std::optional<json> readPart(const std::filesystem::path& p) {
  if (!fs::exists(p)) return std::nullopt;
  auto text = readWholeFile(p.string());
  if (!text || !core::json_util::checkJsonDepth(*text, p.string())) return std::nullopt;  // a broken part: redone
  try {
    json j = json::parse(*text);
    if (j.is_object() && j.contains("kind")) return j;
  } catch (const std::exception&) {
  }
  return std::nullopt;  // a damaged part counts as missing and is redone
}

std::optional<json> readPart(const std::string& outDir, const std::string& kind, std::size_t index,
                             const std::string& id) {
  return readPart(partPath(outDir, kind, index, id));
}

json makeStamp(const StudyConfig& config, const Manifest& manifest, const std::string& checksum, int shardIndex,
               int shardCount, const std::vector<std::string>& submaps) {
  json lcs = json::array();
  for (const auto& lc : manifest.loopClosures) lcs.push_back(lc.id);
  return {{"config", json::parse(config.toJson())},
          {"dataset",
           {{"name", manifest.name},
            {"checksum", checksum},
            {"loopClosures", manifest.loopClosures.size()},
            {"submaps", manifest.submaps.size()}}},
          {"shard", std::to_string(shardIndex) + "/" + std::to_string(shardCount)},
          {"units", {{"lc", lcs}, {"submap", submaps}}}};
}

bool sameStudy(const json& a, const json& b) {
  return stampDifference(a, b).empty();
}

std::string stampDifference(const json& a, const json& b) {
  if (!a.is_object()) return "unreadable " + std::string(kStampName);
  std::string d;
  auto add = [&](const std::string& what) { d += (d.empty() ? "" : ", ") + what; };
  if (a.value("config", json()) != b.value("config", json())) add("the study config differs");
  const auto ca = a.contains("dataset") ? a["dataset"].value("checksum", "") : "";
  const auto cb = b.contains("dataset") ? b["dataset"].value("checksum", "") : "";
  if (ca != cb) add("the dataset checksum differs");
  if (a.value("shard", "") != b.value("shard", ""))
    add("shard " + a.value("shard", "?") + " vs " + b.value("shard", "?"));
  return d;
}

void clearResults(const std::string& outDir) {
  std::error_code ec;
  for (const char* name : {"parts", "cells", "topdown"}) fs::remove_all(fs::path(outDir) / name, ec);
  for (const char* name :
       {"features.csv", "pipeline.csv", "repeatability.csv", "summary.json", kStampName, "report.html", "report.pdf"}) {
    fs::remove(fs::path(outDir) / name, ec);
  }
}

bool partExists(const std::string& outDir, const std::string& kind, std::size_t index, const std::string& id) {
  return readPart(partPath(outDir, kind, index, id)).has_value();
}

Status writePart(const std::string& outDir, const std::string& kind, std::size_t index, const std::string& id,
                 const json& part) {
  return writeFileAtomically(partPath(outDir, kind, index, id).string(), part.dump(1) + "\n");
}

Result<bool> assembleOutputs(const std::string& outDir, double wallSeconds, int jobs, double wallSecondsAllRuns) {
  auto stampText = readWholeFile((fs::path(outDir) / kStampName).string());
  if (!stampText) return stampText.status();
  if (Status st = core::json_util::checkJsonDepth(*stampText, (fs::path(outDir) / kStampName).string()); !st) return st;
  const json stamp = json::parse(*stampText);
  const auto [k, n] = shardOf(stamp);
  auto inShard = [&, k = k, n = n](std::size_t i) {
    return static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1;
  };

  std::string features = std::string(kFeaturesHeader) + "\n", pipeline = std::string(kPipelineHeader) + "\n";
  std::string repeatability = std::string(kRepeatabilityHeader) + "\n";
  json missingLc = json::array(), missingSubmaps = json::array(), loadFailed = json::array();
  // Feature-evaluation stage sums (shared normals / keypoints counted once, see StudyUnits.cpp),
  // the full-pipeline runs, and the repeatability detections.
  json stageMs = {
      {"normals", 0.0}, {"detection", 0.0}, {"description", 0.0}, {"extraction", 0.0}, {"matching", 0.0},
      {"coarse", 0.0},  {"fine", 0.0},      {"total", 0.0},       {"pipeline", 0.0},   {"repeatabilityDetection", 0.0}};
  std::size_t lcDone = 0, submapsDone = 0, featureRows = 0, lcInShard = 0, submapsInShard = 0;
  std::error_code ec;
  fs::create_directories(fs::path(outDir) / "cells", ec);
  const auto& lcs = stamp["units"]["lc"];
  for (std::size_t i = 0; i < lcs.size(); ++i) {
    const std::string id = lcs[i].get<std::string>();
    auto part = readPart(partPath(outDir, "lc", i, id));
    if (!part) {
      if (inShard(i)) missingLc.push_back(id);
      continue;
    }
    lcInShard += inShard(i);
    ++lcDone;
    if ((*part)["status"] == "load_failed") loadFailed.push_back(id + ": " + (*part)["message"].get<std::string>());
    for (const auto& line : (*part)["features"]) features += line.get<std::string>() + "\n", ++featureRows;
    if (part->contains("pipeline")) pipeline += (*part)["pipeline"].get<std::string>() + "\n";
    for (const char* table : {"cells", "topdown"}) {
      if (!part->contains(table)) continue;
      std::string name = partFileName("lc", i, id);
      name = name.substr(8, name.size() - 8 - 5);  // drop "lc-NNNN-" and ".json"
      fs::create_directories(fs::path(outDir) / table, ec);
      if (Status st = writeFileAtomically((fs::path(outDir) / table / (name + ".csv")).string(),
                                          (*part)[table].get<std::string>());
          !st) {
        return st;
      }
    }
    for (const auto& [key, v] : (*part)["stageMs"].items()) stageMs[key] = stageMs.value(key, 0.0) + v.get<double>();
  }
  const auto& submaps = stamp["units"]["submap"];
  for (std::size_t i = 0; i < submaps.size(); ++i) {
    const std::string id = submaps[i].get<std::string>();
    auto part = readPart(partPath(outDir, "submap", i, id));
    if (!part) {
      if (inShard(i)) missingSubmaps.push_back(id);
      continue;
    }
    submapsInShard += inShard(i);
    ++submapsDone;
    if ((*part)["status"] == "load_failed")
      loadFailed.push_back("submap " + id + ": " + (*part)["message"].get<std::string>());
    for (const auto& line : (*part)["repeatability"]) repeatability += line.get<std::string>() + "\n";
    stageMs["repeatabilityDetection"] =
        stageMs["repeatabilityDetection"].get<double>() + (*part)["stageMs"].value("detection", 0.0);
  }
  const bool complete = missingLc.empty() && missingSubmaps.empty();
  for (const auto& [name, text] : {std::pair<const char*, const std::string&>{"features.csv", features},
                                   {"pipeline.csv", pipeline},
                                   {"repeatability.csv", repeatability}}) {
    if (Status st = writeFileAtomically((fs::path(outDir) / name).string(), text); !st) return st;
  }
  json versions = {{"loopscope", version()}};
  for (const auto& [lib, ver] : libraryVersions()) versions[lib] = ver;
  const json& cfg = stamp["config"];
  json summary = {{"software", versions},
                  {"config", cfg},
                  {"profile", stamp["featureSettings"].value("profile", "")},
                  {"resolutionM", stamp.value("resolutionM", 0.0)},
                  {"featureSettings", stamp["featureSettings"]},
                  {"alignment", stamp.value("alignment", json::object())},
                  {"seeds",
                   {{"repeatabilityNoise", cfg["repeatability"]["seed"]},
                    {"shapeContext3D", stamp["featureSettings"]["3DSC"].value("seed", 0)}}},
                  {"dataset", stamp["dataset"]},
                  {"shard", stamp["shard"]},
                  {"complete", complete},
                  {"counts",
                   {{"loopClosures", lcs.size()},
                    {"loopClosuresDone", lcDone},
                    {"submaps", submaps.size()},
                    {"submapsDone", submapsDone},
                    {"featureRows", featureRows},
                    {"pairs", cfg["detectors"].size() * cfg["descriptors"].size()}}},
                  {"missing", {{"loopClosures", missingLc}, {"submaps", missingSubmaps}}},
                  {"loadFailed", loadFailed},
                  {"wallSeconds", wallSeconds},
                  {"wallSecondsAllRuns", wallSecondsAllRuns},
                  {"jobs", jobs},
                  {"stageMs", stageMs}};
  if (stamp.contains("mergedFrom")) summary["mergedFrom"] = stamp["mergedFrom"];
  // The study beside the seed paper: mean success and rank correlations (PaperComparison.hpp).
  {
    const std::string criterion = stamp.value("alignment", json::object()).value("successCriterion", std::string());
    const csv::Table featureTable = csv::parse(features);
    const auto cmp = comparePaper(featureTable, csv::parse(repeatability), csv::parse(pipeline), criterion);
    summary["paperAgreement"] = json::parse(cmp["agreement"].dump());
    summary["successSensitivity"] = successSensitivity(featureTable)["overall"];
  }
  if (Status st = writeFileAtomically((fs::path(outDir) / "summary.json").string(), summary.dump(2) + "\n"); !st) {
    return st;
  }
  return complete;
}

}  // namespace loopscope::core::study
