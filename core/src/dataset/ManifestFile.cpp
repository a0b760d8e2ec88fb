#include "loopscope/core/dataset/ManifestFile.hpp"

#include <sys/stat.h>

#include <ctime>
#include <filesystem>
#include <map>

#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/base/Sha256.hpp"

namespace loopscope::core {

FileFingerprint fingerprintOf(const std::string& path) {
  FileFingerprint f;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return f;
  auto bytes = readWholeFile(path);
  if (!bytes) return f;
  f.exists = true;
  f.mtimeNs = std::int64_t(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  f.size = bytes->size();
  Sha256 sha;
  sha.update(*bytes);
  f.sha256 = sha.hexDigest();
  return f;
}

Result<ManifestFile> ManifestFile::open(const std::string& path) {
  auto ds = Dataset::open(path);
  if (!ds) return ds.status();
  ManifestFile mf;
  mf.dataset_ = std::move(*ds);
  mf.known_ = fingerprintOf(mf.path());
  return mf;
}

Status ManifestFile::setLabel(const std::string& lcId, const CategoryLabel& label) {
  Status st = applyLabel(dataset_.manifest(), lcId, label);
  if (!st) return makeError(st.code(), path() + ": " + st.message());
  unsaved_.insert(lcId);
  unsavedLabels_.insert(lcId);
  return Status::ok();
}

Status ManifestFile::setVerdict(const std::string& lcId, const std::optional<LoopVerdict>& verdict) {
  Status st = applyVerdict(dataset_.manifest(), lcId, verdict);
  if (!st) return makeError(st.code(), path() + ": " + st.message());
  unsaved_.insert(lcId);
  unsavedVerdicts_.insert(lcId);
  return Status::ok();
}

bool ManifestFile::changedOnDisk() const {
  // The hash, not the mtime alone: a touch is no conflict, and coarse mtimes miss fast edits.
  return !fingerprintOf(path()).sameContent(known_);
}

Result<SaveOutcome> ManifestFile::save() {
  if (changedOnDisk()) return SaveOutcome::Conflict;
  Status st = write();
  if (!st) return st;
  return SaveOutcome::Saved;
}

Status ManifestFile::write() {
  removeStaleTempFiles(std::filesystem::path(path()).parent_path().string());  // a write a kill cut short
  Status st = dataset_.save();
  if (!st) return st;
  known_ = fingerprintOf(path());
  unsaved_.clear();
  unsavedLabels_.clear();
  unsavedVerdicts_.clear();
  return Status::ok();
}

Status ManifestFile::reload() {
  auto ds = Dataset::open(dataset_.dir());
  if (!ds) {
    return makeError(ds.status().code(), ds.status().message() +
                                             " (the file changed on disk and cannot be read back; "
                                             "fix it or choose Overwrite)");
  }
  dataset_ = std::move(*ds);
  known_ = fingerprintOf(path());
  return Status::ok();
}

Status ManifestFile::resolve(ConflictChoice choice) {
  switch (choice) {
    case ConflictChoice::Cancel:
      return Status::ok();
    case ConflictChoice::Overwrite:
      return write();
    case ConflictChoice::Reload: {
      Status st = reload();
      if (st) unsaved_.clear(), unsavedLabels_.clear(), unsavedVerdicts_.clear();
      return st;
    }
    case ConflictChoice::Merge: {
      std::map<std::string, CategoryLabel> mine;
      for (const auto& id : unsavedLabels_) {
        auto label = labelOf(dataset_.manifest(), id);
        if (label) mine[id] = *label;
      }
      std::map<std::string, std::optional<LoopVerdict>> myVerdicts;
      for (const auto& id : unsavedVerdicts_) {
        auto verdict = verdictOf(dataset_.manifest(), id);
        if (verdict) myVerdicts[id] = *verdict;
      }
      Status st = reload();
      if (!st) return st;
      // A loop closure the other writer removed cannot take the edit; the rest still merge.
      for (const auto& [id, label] : mine) (void)applyLabel(dataset_.manifest(), id, label);
      for (const auto& [id, verdict] : myVerdicts) (void)applyVerdict(dataset_.manifest(), id, verdict);
      return write();
    }
  }
  return Status::ok();
}

std::string ManifestFile::conflictMessage() const {
  const FileFingerprint now = fingerprintOf(path());
  if (!now.exists) return path() + " was deleted or moved since loopscope last saved it.";
  const std::time_t t = static_cast<std::time_t>(now.mtimeNs / 1000000000LL);
  char when[32] = "?";
  std::tm tm{};
  if (localtime_r(&t, &tm)) std::strftime(when, sizeof when, "%H:%M:%S", &tm);
  return path() + " was changed by another program at " + when +
         " (another loopscope window?) since loopscope last saved it; " + std::to_string(unsaved_.size()) +
         " loop closure edit(s) here are not saved yet.";
}

}  // namespace loopscope::core
