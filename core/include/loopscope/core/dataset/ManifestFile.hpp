#pragma once
// An editing session on a dataset's manifest.json that never silently overwrites someone
// else's change. It remembers what the file held when it last loaded or saved it (SHA-256 of
// the bytes, plus mtime and size for the message); a save that finds the file changed on disk
// reports a conflict instead of writing, and the caller decides (the GUI asks the user):
// merge this session's unsaved edits onto the file, overwrite it, or reload it.
#include <cstdint>
#include <set>
#include <string>

#include "loopscope/core/dataset/CategoryLabel.hpp"
#include "loopscope/core/dataset/Dataset.hpp"

namespace loopscope::core {

struct FileFingerprint {
  bool exists = false;
  std::int64_t mtimeNs = 0;  ///< nanoseconds since the epoch
  std::uint64_t size = 0;
  std::string sha256;
  bool sameContent(const FileFingerprint& o) const { return exists == o.exists && sha256 == o.sha256; }
};
/// What is on disk at `path` now.
FileFingerprint fingerprintOf(const std::string& path);

enum class ConflictChoice {
  Merge,      ///< reload the file, apply this session's unsaved labels on top, save
  Overwrite,  ///< write this session's manifest over the file
  Reload,     ///< reload the file and drop this session's unsaved labels
  Cancel,     ///< do nothing now; the edits stay in memory and the next save asks again
};

enum class SaveOutcome { Saved, Conflict };

class ManifestFile {
 public:
  /// Opens the dataset folder (or its manifest.json), as Dataset::open does.
  static Result<ManifestFile> open(const std::string& path);

  const Dataset& dataset() const { return dataset_; }
  const Manifest& manifest() const { return dataset_.manifest(); }
  std::string path() const { return dataset_.manifestPath(); }

  /// Sets a label in memory; save() writes it.
  Status setLabel(const std::string& lcId, const CategoryLabel& label);
  /// Sets (or clears) a verdict in memory; save() writes it. Merge carries it onto another
  /// writer's file like a label, and leaves the verdicts this session did not touch alone.
  Status setVerdict(const std::string& lcId, const std::optional<LoopVerdict>& verdict);
  /// Loop closures whose labels or verdicts changed since the file last matched this session.
  const std::set<std::string>& unsaved() const { return unsaved_; }

  /// True when the file's content differs from what this session last loaded or wrote.
  bool changedOnDisk() const;
  /// Writes atomically unless the file changed on disk (then: Conflict, nothing written).
  Result<SaveOutcome> save();
  /// Settles a conflict (or a change on disk noticed otherwise) as `choice` says.
  Status resolve(ConflictChoice choice);
  /// One line for the user: what changed on disk and when.
  std::string conflictMessage() const;

 private:
  Status write();
  Status reload();

  Dataset dataset_;
  FileFingerprint known_;                  ///< the file as this session last saw it
  std::set<std::string> unsaved_;          ///< labels or verdicts
  std::set<std::string> unsavedLabels_;    ///< labels
  std::set<std::string> unsavedVerdicts_;  ///< verdicts
};

}  // namespace loopscope::core
