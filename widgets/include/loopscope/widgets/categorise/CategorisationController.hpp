#pragma once
// Scene-category edits on an open dataset: every change goes through a QUndoStack and is saved
// at once (atomic write), so a crash or kill loses at most the change being made. A save that
// finds manifest.json changed on disk (another window) asks the conflict resolver - a dialog by
// default, injectable for tests - instead of overwriting. A change on disk while this window has
// nothing unsaved (another window's save) is read in at once, so both windows show the same.
#include <QObject>
#include <QString>
#include <functional>
#include <optional>

#include "loopscope/core/dataset/ManifestFile.hpp"

class QFileSystemWatcher;
class QUndoStack;

namespace loopscope::widgets {

class CategorisationController : public QObject {
  Q_OBJECT
 public:
  using ConflictResolver = std::function<core::ConflictChoice(const QString& message)>;
  explicit CategorisationController(QObject* parent = nullptr);

  /// Opens the dataset's manifest for editing; false (and lastError()) when it cannot be read.
  bool open(const QString& datasetDir);
  void close();
  bool isOpen() const { return file_.has_value(); }
  QString datasetDir() const { return file_ ? QString::fromStdString(file_->dataset().dir()) : QString(); }
  const core::Manifest* manifest() const { return file_ ? &file_->manifest() : nullptr; }
  std::optional<core::CategoryLabel> label(const QString& lcId) const;

  /// Sets a label as one undoable step (no step when nothing changes). False when no such
  /// loop closure.
  bool setLabel(const QString& lcId, const core::CategoryLabel& label);
  bool setCategory(const QString& lcId, core::SceneCategory category);
  bool setNotes(const QString& lcId, const QString& notes);
  QUndoStack* undoStack() const { return undo_; }

  /// The verdict of `lcId` (nullopt: none, or no such loop closure).
  std::optional<core::LoopVerdict> verdict(const QString& lcId) const;
  /// Accepts or rejects `alignment` for `lcId` as one undoable step, saved at once; the
  /// engineer's verdict (reviewed). False when no such loop closure.
  bool decide(const QString& lcId, core::VerdictDecision decision, const core::AlignmentRecord& alignment);
  /// Marks a rule's verdict as reviewed without changing it; clears with nullopt.
  bool setVerdict(const QString& lcId, const std::optional<core::LoopVerdict>& verdict);
  /// Applies a verdict and saves (the undo commands call this).
  void applyVerdict(const QString& lcId, const std::optional<core::LoopVerdict>& verdict);

  /// Applies a label and saves (the undo commands call this; use setLabel otherwise).
  void apply(const QString& lcId, const core::CategoryLabel& label);
  /// Saves now; on a change on disk, asks the resolver. False when the edit is not on disk.
  bool save();
  bool hasUnsaved() const { return file_ && !file_->unsaved().empty(); }
  void setConflictResolver(ConflictResolver resolver) { resolver_ = std::move(resolver); }
  QString lastError() const { return lastError_; }

 signals:
  /// A label changed (edit, undo, redo).
  void labelChanged(const QString& lcId);
  /// A verdict changed (accept, reject, undo, redo).
  void verdictChanged(const QString& lcId);
  /// The manifest was re-read from disk (after Reload or Merge): every label may have changed.
  void reloaded();
  void saveFailed(const QString& message);
  /// Another program changed manifest.json and this window had nothing unsaved: re-read.
  void reloadedFromDisk(const QString& message);

 private:
  core::ConflictChoice askUser(const QString& message);
  void onDirectoryChanged();

  std::optional<core::ManifestFile> file_;
  QUndoStack* undo_ = nullptr;
  QFileSystemWatcher* watcher_ = nullptr;  ///< the dataset folder (saves replace the file by rename)
  ConflictResolver resolver_;
  QString lastError_;
};

}  // namespace loopscope::widgets
