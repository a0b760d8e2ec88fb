#include "study/StudyOutputs.hpp"

#include <filesystem>
#include <optional>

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

/// "K/N" with 1 <= K <= N <= 100000, else nullopt.
std::optional<std::pair<int, int>> parseShard(const std::string& s) {
  const auto slash = s.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= s.size() || s.size() > 13) return std::nullopt;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (i != slash && (s[i] < '0' || s[i] > '9')) return std::nullopt;
  const int k = std::stoi(s.substr(0, slash)), n = std::stoi(s.substr(slash + 1));
  if (k < 1 || n < 1 || k > n || n > 100000) return std::nullopt;
  return std::pair{k, n};
}

bool arrayOfStrings(const json& j) {
  if (!j.is_array()) return false;
  for (const auto& v : j)
    if (!v.is_string()) return false;
  return true;
}

/// What assembleOutputs reads of the stamp, checked before any of it is used (a hand-edited or
/// foreign study.json must be an error, not an assertion deep in the JSON library).
Status checkStampImpl(const json& stamp, const std::string& path) {
  const auto bad = [&](const std::string& why) {
    return makeError(ErrorCode::InvalidInput, path + ": not a loopscope study stamp (" + why +
                                                  "); rerun `loopscope-batch study` into this folder");
  };
  if (!stamp.is_object()) return bad("not a JSON object");
  if (stamp.contains("shard") && (!stamp["shard"].is_string() || !parseShard(stamp["shard"].get<std::string>())))
    return bad("\"shard\" must be a string K/N with 1 <= K <= N");
  if (!stamp.contains("units") || !stamp["units"].is_object()) return bad("no \"units\" object");
  for (const char* kind : {"lc", "submap"}) {
    if (!stamp["units"].contains(kind) || !arrayOfStrings(stamp["units"][kind]))
      return bad(std::string("\"units.") + kind + "\" must be an array of ids");
  }
  if (!stamp.contains("config") || !stamp["config"].is_object()) return bad("no \"config\" object");
  if (!stamp.contains("featureSettings") || !stamp["featureSettings"].is_object())
    return bad("no \"featureSettings\" object");
  // The rest of what assembleOutputs reads, with its types (fuzz_results: a stamp without
  // config.detectors or config.repeatability failed an assertion in nlohmann's const operator[]).
  const json& cfg = stamp["config"];
  for (const char* list : {"detectors", "descriptors"}) {
    if (!cfg.contains(list) || !arrayOfStrings(cfg[list]))
      return bad(std::string("\"config.") + list + "\" must be an array of names");
  }
  if (cfg.contains("repeatability") && !cfg["repeatability"].is_object())
    return bad("\"config.repeatability\" must be an object");
  const json& fs = stamp["featureSettings"];
  if (fs.contains("profile") && !fs["profile"].is_string()) return bad("\"featureSettings.profile\" must be a string");
  if (fs.contains("3DSC") && !fs["3DSC"].is_object()) return bad("\"featureSettings.3DSC\" must be an object");
  if (stamp.contains("alignment") && !stamp["alignment"].is_object()) return bad("\"alignment\" must be an object");
  if (stamp.contains("resolutionM") && !stamp["resolutionM"].is_number())
    return bad("\"resolutionM\" must be a number");
  return Status::ok();
}

/// j[key] when j is an object that has it, else null (nlohmann's const operator[] asserts).
const json& fieldOr(const json& j, const char* key) {
  static const json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

std::pair<int, int> shardOf(const json& stamp) {
  return parseShard(stamp.value("shard", std::string("1/1"))).value_or(std::pair{1, 1});
}

/// A part's fields of the types assembleOutputs reads; anything else is a broken part (redone).
bool wellFormedPart(const json& j) {
  const auto stringIf = [&](const char* k) { return !j.contains(k) || j[k].is_string(); };
  const auto linesIf = [&](const char* k) { return !j.contains(k) || arrayOfStrings(j[k]); };
  if (!stringIf("status") || !stringIf("message") || !stringIf("pipeline") || !stringIf("cells") ||
      !stringIf("topdown") || !linesIf("features") || !linesIf("repeatability"))
    return false;
  if (j.contains("stageMs")) {
    if (!j["stageMs"].is_object()) return false;
    for (const auto& [k, v] : j["stageMs"].items())
      if (!v.is_number()) return false;
  }
  return true;
}

}  // namespace

Status checkStamp(const json& stamp, const std::string& path) {
  return checkStampImpl(stamp, path);
}

std::optional<json> readPart(const std::filesystem::path& p) {
  if (!fs::exists(p)) return std::nullopt;
  auto text = readWholeFile(p.string());
  if (!text || !core::json_util::checkJsonDepth(*text, p.string())) return std::nullopt;  // a broken part: redone
  try {
    json j = json::parse(*text);
    if (j.is_object() && j.contains("kind") && wellFormedPart(j)) return j;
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

namespace {
Result<bool> assembleOutputsUnguarded(const std::string& outDir, double wallSeconds, int jobs,
                                      double wallSecondsAllRuns) {
  auto stampText = readWholeFile((fs::path(outDir) / kStampName).string());
  if (!stampText) return stampText.status();
  if (Status st = core::json_util::checkJsonDepth(*stampText, (fs::path(outDir) / kStampName).string()); !st) return st;
  const json stamp = json::parse(*stampText, nullptr, false);
  if (Status st = checkStampImpl(stamp, (fs::path(outDir) / kStampName).string()); !st) return st;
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
    if (part->value("status", std::string()) == "load_failed")
      loadFailed.push_back(id + ": " + part->value("message", std::string()));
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
    if (part->value("status", std::string()) == "load_failed")
      loadFailed.push_back("submap " + id + ": " + part->value("message", std::string()));
    for (const auto& line : (*part)["repeatability"]) repeatability += line.get<std::string>() + "\n";
    stageMs["repeatabilityDetection"] = stageMs["repeatabilityDetection"].get<double>() +
                                        (part->contains("stageMs") ? (*part)["stageMs"].value("detection", 0.0) : 0.0);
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
                   {{"repeatabilityNoise", fieldOr(fieldOr(cfg, "repeatability"), "seed")},
                    {"shapeContext3D", stamp["featureSettings"].value("3DSC", json::object()).value("seed", 0)}}},
                  {"dataset", fieldOr(stamp, "dataset")},
                  {"shard", fieldOr(stamp, "shard")},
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
}  // namespace

Result<bool> assembleOutputs(const std::string& outDir, double wallSeconds, int jobs, double wallSecondsAllRuns) {
  // A field of an unexpected type in a part or the stamp is an error naming the folder, not an exit.
  return json_util::guardJson(outDir,
                              [&] { return assembleOutputsUnguarded(outDir, wallSeconds, jobs, wallSecondsAllRuns); });
}

}  // namespace loopscope::core::study
