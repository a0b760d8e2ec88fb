#include "loopscope/core/dataset/Dataset.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "base/JsonUtil.hpp"
#include "dataset/VerdictJson.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/base/Sha256.hpp"
#include "loopscope/core/io/CloudIO.hpp"

namespace loopscope::core {
namespace fs = std::filesystem;
using json_util::json;

namespace {

const std::set<std::string> kSubmapKeys = {
    "id", "file", "frame", "timestamp", "T_world_submap_est", "T_world_submap_true"};
const std::set<std::string> kLoopKeys = {"id",
                                         "section",
                                         "source",
                                         "target",
                                         "T_target_source_prior",
                                         "T_target_source_true",
                                         "category",
                                         "reference_category",
                                         "notes",
                                         "verdict"};
const std::set<std::string> kTopKeys = {"schema_version", "name", "submaps", "loop_closures"};

json extraFields(const json& obj, const std::set<std::string>& known) {
  json extra = json::object();
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!known.count(it.key())) extra[it.key()] = it.value();
  }
  return extra;
}

void mergeExtra(json& obj, const std::string& extraText) {
  if (extraText.empty()) return;
  const json extra = json::parse(extraText, nullptr, false);
  if (!extra.is_object()) return;
  for (auto it = extra.begin(); it != extra.end(); ++it) {
    if (!obj.contains(it.key())) obj[it.key()] = it.value();
  }
}

Status fieldError(const std::string& origin, const std::string& where, const std::string& what) {
  return makeError(ErrorCode::InvalidInput, origin + ": " + where + ": " + what);
}

}  // namespace

const SubmapEntry* Manifest::findSubmap(const std::string& id) const {
  auto it = std::find_if(submaps.begin(), submaps.end(), [&](const auto& s) { return s.id == id; });
  return it == submaps.end() ? nullptr : &*it;
}
const LoopClosure* Manifest::findLoopClosure(const std::string& id) const {
  auto it = std::find_if(loopClosures.begin(), loopClosures.end(), [&](const auto& l) { return l.id == id; });
  return it == loopClosures.end() ? nullptr : &*it;
}
LoopClosure* Manifest::findLoopClosure(const std::string& id) {
  auto it = std::find_if(loopClosures.begin(), loopClosures.end(), [&](const auto& l) { return l.id == id; });
  return it == loopClosures.end() ? nullptr : &*it;
}

void setNavigationAiding(Manifest& m, double sigma, double tau) {
  json extra = json::parse(m.extraJson, nullptr, false);
  if (!extra.is_object()) extra = json::object();
  extra["navigation"] = {{"aided_sigma_m", sigma}, {"aided_tau_s", tau}};
  m.extraJson = extra.dump();
}

std::optional<std::pair<double, double>> navigationAiding(const Manifest& m) {
  const json extra = json::parse(m.extraJson, nullptr, false);
  if (!extra.is_object() || !extra.contains("navigation") || !extra["navigation"].is_object()) return std::nullopt;
  const json& n = extra["navigation"];
  const json s = n.value("aided_sigma_m", json()), t = n.value("aided_tau_s", json());
  if (!s.is_number() || !t.is_number()) return std::nullopt;
  const double sigma = s.get<double>(), tau = t.get<double>();
  if (!std::isfinite(sigma) || !std::isfinite(tau) || sigma <= 0.0 || tau <= 0.0) return std::nullopt;
  return std::pair{sigma, tau};
}

Result<Manifest> parseManifest(const std::string& text, const std::string& origin) {
  return json_util::guardJson(origin, [&]() -> Result<Manifest> {
    if (Status st = json_util::checkJsonDepth(text, origin); !st) return st;
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) return makeError(ErrorCode::InvalidInput, origin + ": not valid JSON");
    if (!j.is_object()) return makeError(ErrorCode::InvalidInput, origin + ": top level must be an object");
    if (!j.contains("schema_version") || !j["schema_version"].is_number_integer()) {
      return fieldError(origin, "schema_version", "missing; is this a loopscope manifest?");
    }
    Manifest m;
    const long long version = j["schema_version"].get<long long>();  // read wide: 2^32 + 1 is not 1
    if (version != Manifest::kSchemaVersion) {
      return fieldError(origin, "schema_version",
                        "is " + std::to_string(version) + ", this loopscope reads version " +
                            std::to_string(Manifest::kSchemaVersion));
    }
    m.schemaVersion = static_cast<int>(version);
    m.name = j.value("name", "");
    m.extraJson = extraFields(j, kTopKeys).dump();
    std::string why;
    const json submaps = j.value("submaps", json::array());
    if (!submaps.is_array()) return fieldError(origin, "submaps", "must be an array");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < submaps.size(); ++i) {
      const json& s = submaps[i];
      const std::string where = "submaps[" + std::to_string(i) + "]";
      if (!s.is_object() || !s.contains("id") || !s["id"].is_string() || !s.contains("file") ||
          !s["file"].is_string()) {
        return fieldError(origin, where, "needs string fields 'id' and 'file'");
      }
      SubmapEntry e;
      e.id = s["id"].get<std::string>();
      if (!ids.insert(e.id).second) return fieldError(origin, where, "duplicate submap id '" + e.id + "'");
      e.file = s["file"].get<std::string>();
      e.frame = s.value("frame", "");
      e.timestamp = s.value("timestamp", 0.0);
      if (s.contains("T_world_submap_est")) {
        auto T = json_util::poseFromJson(s["T_world_submap_est"], why);
        if (!T) return fieldError(origin, where + ".T_world_submap_est", why);
        e.T_world_submap_est = *T;
      }
      if (s.contains("T_world_submap_true")) {
        auto T = json_util::poseFromJson(s["T_world_submap_true"], why);
        if (!T) return fieldError(origin, where + ".T_world_submap_true", why);
        e.T_world_submap_true = *T;
      }
      e.extraJson = extraFields(s, kSubmapKeys).dump();
      m.submaps.push_back(std::move(e));
    }
    const json loops = j.value("loop_closures", json::array());
    if (!loops.is_array()) return fieldError(origin, "loop_closures", "must be an array");
    std::set<std::string> loopIds;
    for (std::size_t i = 0; i < loops.size(); ++i) {
      const json& l = loops[i];
      const std::string where = "loop_closures[" + std::to_string(i) + "]";
      if (!l.is_object()) return fieldError(origin, where, "must be an object");
      for (const char* key : {"id", "source", "target"}) {
        if (!l.contains(key) || !l[key].is_string()) {
          return fieldError(origin, where, std::string("needs a string field '") + key + "'");
        }
      }
      LoopClosure lc;
      lc.id = l["id"].get<std::string>();
      if (!loopIds.insert(lc.id).second) return fieldError(origin, where, "duplicate loop closure id '" + lc.id + "'");
      lc.section = l.value("section", "");
      lc.sourceSubmap = l["source"].get<std::string>();
      lc.targetSubmap = l["target"].get<std::string>();
      for (const auto* ref : {&lc.sourceSubmap, &lc.targetSubmap}) {
        if (!ids.count(*ref)) {
          return fieldError(origin, where, "refers to submap '" + *ref + "', which the manifest does not list");
        }
      }
      if (l.contains("T_target_source_prior")) {
        auto T = json_util::poseFromJson(l["T_target_source_prior"], why);
        if (!T) return fieldError(origin, where + ".T_target_source_prior", why);
        lc.T_target_source_prior = *T;
      }
      if (l.contains("T_target_source_true")) {
        auto T = json_util::poseFromJson(l["T_target_source_true"], why);
        if (!T) return fieldError(origin, where + ".T_target_source_true", why);
        lc.T_target_source_true = *T;
      }
      const std::string cat = l.value("category", "uncategorised");
      auto parsed = sceneCategoryFromString(cat);
      if (!parsed) {
        return fieldError(origin, where + ".category",
                          "'" + cat + "' is not one of structured, semi-structured, unstructured, uncategorised");
      }
      lc.category = *parsed;
      if (l.contains("reference_category") && l["reference_category"].is_string()) {
        lc.referenceCategory = sceneCategoryFromString(l["reference_category"].get<std::string>());
      }
      lc.notes = l.value("notes", "");
      if (l.contains("verdict") && !l["verdict"].is_null()) {
        auto v = verdictFromJson(l["verdict"], why);
        if (!v) return fieldError(origin, where + ".verdict", why);
        lc.verdict = std::move(v);
      }
      lc.extraJson = extraFields(l, kLoopKeys).dump();
      m.loopClosures.push_back(std::move(lc));
    }
    return m;
  });
}

std::string serializeManifest(const Manifest& m) {
  json j = json::object();
  j["schema_version"] = m.schemaVersion;
  j["name"] = m.name;
  json submaps = json::array();
  for (const auto& s : m.submaps) {
    json o = {{"id", s.id},
              {"file", s.file},
              {"frame", s.frame},
              {"timestamp", s.timestamp},
              {"T_world_submap_est", json_util::poseToJson(s.T_world_submap_est)}};
    if (s.T_world_submap_true) o["T_world_submap_true"] = json_util::poseToJson(*s.T_world_submap_true);
    mergeExtra(o, s.extraJson);
    submaps.push_back(o);
  }
  j["submaps"] = submaps;
  json loops = json::array();
  for (const auto& l : m.loopClosures) {
    json o = {{"id", l.id},
              {"section", l.section},
              {"source", l.sourceSubmap},
              {"target", l.targetSubmap},
              {"T_target_source_prior", json_util::poseToJson(l.T_target_source_prior)},
              {"category", toString(l.category)},
              {"notes", l.notes}};
    if (l.T_target_source_true) o["T_target_source_true"] = json_util::poseToJson(*l.T_target_source_true);
    if (l.referenceCategory) o["reference_category"] = toString(*l.referenceCategory);
    if (l.verdict) o["verdict"] = verdictToJson(*l.verdict);
    mergeExtra(o, l.extraJson);
    loops.push_back(o);
  }
  j["loop_closures"] = loops;
  mergeExtra(j, m.extraJson);
  return j.dump(2) + "\n";
}

Result<Dataset> Dataset::open(const std::string& path) {
  std::error_code ec;
  fs::path dir = path;
  if (fs::is_regular_file(dir, ec)) dir = dir.parent_path();
  const fs::path manifestFile = dir / kManifestName;
  if (!fs::exists(dir, ec)) return makeError(ErrorCode::NotFound, path + ": no such dataset folder");
  if (!fs::exists(manifestFile, ec)) {
    return makeError(ErrorCode::NotFound, manifestFile.string() +
                                              ": not found; a dataset folder holds manifest.json "
                                              "(make one with 'loopscope-batch build')");
  }
  auto text = readWholeFile(manifestFile.string());
  if (!text) return text.status();
  auto manifest = parseManifest(*text, manifestFile.string());
  if (!manifest) return manifest.status();
  Dataset ds;
  ds.dir_ = dir.string();
  ds.manifest_ = std::move(manifest).value();
  for (const auto& s : ds.manifest_.submaps) {
    const std::string file = ds.submapPath(s);
    if (!fs::exists(file, ec)) {
      return makeError(ErrorCode::NotFound,
                       manifestFile.string() + ": submap '" + s.id + "' points to " + file + ", which does not exist");
    }
  }
  return ds;
}

Dataset Dataset::create(const std::string& dir, const std::string& name) {
  Dataset ds;
  ds.dir_ = dir;
  ds.manifest_.name = name;
  return ds;
}

std::string Dataset::manifestPath() const {
  return (fs::path(dir_) / kManifestName).string();
}

std::string Dataset::submapPath(const SubmapEntry& entry) const {
  const fs::path p = entry.file;
  return p.is_absolute() ? p.string() : (fs::path(dir_) / p).string();
}

Result<Cloud> Dataset::loadSubmap(const std::string& submapId) const {
  const SubmapEntry* e = manifest_.findSubmap(submapId);
  if (!e) return makeError(ErrorCode::NotFound, manifestPath() + ": no submap with id '" + submapId + "'");
  return loadCloud(submapPath(*e));
}

Status Dataset::save() const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return makeError(ErrorCode::IoError, dir_ + ": cannot create folder (" + ec.message() + ")");
  return writeFileAtomically(manifestPath(), serializeManifest(manifest_));
}

Result<std::string> Dataset::checksum() const {
  Sha256 sha;
  auto text = readWholeFile(manifestPath());
  if (!text) return text.status();
  sha.update(*text);
  for (const auto& s : manifest_.submaps) {
    auto bytes = readWholeFile(submapPath(s));
    if (!bytes) return bytes.status();
    sha.update(*bytes);
  }
  return sha.hexDigest();
}

}  // namespace loopscope::core
