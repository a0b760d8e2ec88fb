#pragma once
// A dataset: a folder with `manifest.json` listing submaps and loop closures
// (docs/dataset-format.md). Unknown JSON fields survive a load-and-save; saves are atomic.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "loopscope/core/base/SceneCategory.hpp"
#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/cloud/Cloud.hpp"
#include "loopscope/core/dataset/LoopVerdict.hpp"

namespace loopscope::core {

struct SubmapEntry {
  std::string id;
  std::string file;        ///< relative to the dataset folder
  std::string frame;       ///< frame the points are expressed in, e.g. "body@t=812.40"
  double timestamp = 0.0;  ///< seconds, the submap's reference time t_tau
  Eigen::Isometry3d T_world_submap_est = Eigen::Isometry3d::Identity();  ///< navigation estimate
  std::optional<Eigen::Isometry3d> T_world_submap_true;                  ///< when known
  std::string extraJson = "{}";                                          ///< unknown fields, kept verbatim
};

struct LoopClosure {
  std::string id;
  std::string section;  ///< e.g. "Shipwreck B"
  std::string sourceSubmap;
  std::string targetSubmap;
  /// Prior from the navigation solution: maps source-submap points into the target submap.
  Eigen::Isometry3d T_target_source_prior = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> T_target_source_true;
  SceneCategory category = SceneCategory::Uncategorised;  ///< assigned by the user
  std::optional<SceneCategory> referenceCategory;         ///< e.g. the simulator's label
  std::string notes;
  std::optional<LoopVerdict> verdict;  ///< the engineer's (or a rule's) verdict on an alignment
  std::string extraJson = "{}";
};

struct Manifest {
  static constexpr int kSchemaVersion = 1;
  int schemaVersion = kSchemaVersion;
  std::string name;
  std::vector<SubmapEntry> submaps;
  std::vector<LoopClosure> loopClosures;
  std::string extraJson = "{}";

  const SubmapEntry* findSubmap(const std::string& id) const;
  const LoopClosure* findLoopClosure(const std::string& id) const;
  LoopClosure* findLoopClosure(const std::string& id);
};

/// Records the navigation's aiding in the manifest's top-level "navigation" object (kept with
/// the unknown fields); sigma per horizontal axis (m), time constant (s).
void setNavigationAiding(Manifest& manifest, double aidedSigmaM, double aidedTauS);
/// That record, when the manifest has one: {sigma, tau}.
std::optional<std::pair<double, double>> navigationAiding(const Manifest& manifest);

/// Parses manifest JSON text. `origin` names the file in error messages.
Result<Manifest> parseManifest(const std::string& text, const std::string& origin);
std::string serializeManifest(const Manifest& manifest);

class Dataset {
 public:
  static constexpr const char* kManifestName = "manifest.json";

  /// Opens a dataset folder (or its manifest.json). Checks the schema, that every loop closure
  /// names known submaps and that every submap file exists.
  static Result<Dataset> open(const std::string& path);
  /// A new, empty dataset rooted at `dir` (not written until save()).
  static Dataset create(const std::string& dir, const std::string& name);

  const std::string& dir() const { return dir_; }
  std::string manifestPath() const;
  std::string submapPath(const SubmapEntry& entry) const;
  const Manifest& manifest() const { return manifest_; }
  Manifest& manifest() { return manifest_; }

  Result<Cloud> loadSubmap(const std::string& submapId) const;
  /// Atomic save of the manifest.
  Status save() const;
  /// SHA-256 of the manifest and every submap file, for reproducible study summaries.
  Result<std::string> checksum() const;

 private:
  std::string dir_;
  Manifest manifest_;
};

}  // namespace loopscope::core
