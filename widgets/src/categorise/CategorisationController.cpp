#include "loopscope/widgets/categorise/CategorisationController.hpp"

#include <QFileSystemWatcher>
#include <QMessageBox>
#include <QPushButton>
#include <QUndoStack>

#include "loopscope/widgets/categorise/SetLabelCommand.hpp"
#include "loopscope/widgets/categorise/SetVerdictCommand.hpp"

namespace loopscope::widgets {

CategorisationController::CategorisationController(QObject* parent)
    : QObject(parent), undo_(new QUndoStack(this)), watcher_(new QFileSystemWatcher(this)) {
  connect(watcher_, &QFileSystemWatcher::directoryChanged, this, &CategorisationController::onDirectoryChanged);
}

void CategorisationController::onDirectoryChanged() {
  // Our own saves land here too; they leave the file as this session knows it.
  if (!file_ || !file_->changedOnDisk()) return;
  if (!file_->unsaved().empty()) return;  // the next save asks the user
  const core::Status st = file_->resolve(core::ConflictChoice::Reload);
  if (!st) {
    lastError_ = QString::fromStdString(st.message());
    emit saveFailed(lastError_);
    return;
  }
  undo_->clear();  // its steps were taken against the old file
  emit reloaded();
  emit reloadedFromDisk(QString::fromStdString(file_->path()) + " was changed by another program; labels re-read");
}

bool CategorisationController::open(const QString& datasetDir) {
  close();
  auto mf = core::ManifestFile::open(datasetDir.toStdString());
  if (!mf) {
    lastError_ = QString::fromStdString(mf.status().message());
    return false;
  }
  file_ = std::move(*mf);
  watcher_->addPath(QString::fromStdString(file_->dataset().dir()));
  lastError_.clear();
  emit reloaded();
  return true;
}

void CategorisationController::close() {
  if (!watcher_->directories().isEmpty()) watcher_->removePaths(watcher_->directories());
  file_.reset();
  undo_->clear();
}

std::optional<core::CategoryLabel> CategorisationController::label(const QString& lcId) const {
  if (!file_) return std::nullopt;
  auto l = core::labelOf(file_->manifest(), lcId.toStdString());
  if (!l) return std::nullopt;
  return *l;
}

bool CategorisationController::setLabel(const QString& lcId, const core::CategoryLabel& after) {
  const auto before = label(lcId);
  if (!before) return false;
  if (*before != after) undo_->push(new SetLabelCommand(this, lcId, *before, after));
  return true;
}

bool CategorisationController::setCategory(const QString& lcId, core::SceneCategory category) {
  auto l = label(lcId);
  if (!l) return false;
  l->category = category;
  return setLabel(lcId, *l);
}

bool CategorisationController::setNotes(const QString& lcId, const QString& notes) {
  auto l = label(lcId);
  if (!l) return false;
  l->notes = notes.toStdString();
  return setLabel(lcId, *l);
}

void CategorisationController::apply(const QString& lcId, const core::CategoryLabel& label) {
  if (!file_) return;
  const core::Status st = file_->setLabel(lcId.toStdString(), label);
  if (!st) {
    lastError_ = QString::fromStdString(st.message());
    emit saveFailed(lastError_);
    return;
  }
  emit labelChanged(lcId);
  save();
}

std::optional<core::LoopVerdict> CategorisationController::verdict(const QString& lcId) const {
  if (!file_) return std::nullopt;
  auto v = core::verdictOf(file_->manifest(), lcId.toStdString());
  return v ? *v : std::nullopt;
}

bool CategorisationController::decide(const QString& lcId, core::VerdictDecision decision,
                                      const core::AlignmentRecord& alignment) {
  core::LoopVerdict v;
  v.decision = decision;
  v.decidedBy = "engineer";
  v.reviewed = true;
  v.decidedAt = core::utcTimestamp();
  v.alignment = alignment;
  return setVerdict(lcId, v);
}

bool CategorisationController::setVerdict(const QString& lcId, const std::optional<core::LoopVerdict>& after) {
  if (!file_ || !file_->manifest().findLoopClosure(lcId.toStdString())) return false;
  const auto before = verdict(lcId);
  if (before != after) undo_->push(new SetVerdictCommand(this, lcId, before, after));
  return true;
}

void CategorisationController::applyVerdict(const QString& lcId, const std::optional<core::LoopVerdict>& v) {
  if (!file_) return;
  const core::Status st = file_->setVerdict(lcId.toStdString(), v);
  if (!st) {
    lastError_ = QString::fromStdString(st.message());
    emit saveFailed(lastError_);
    return;
  }
  emit verdictChanged(lcId);
  save();
}

bool CategorisationController::save() {
  if (!file_) return false;
  auto outcome = file_->save();
  if (!outcome) {
    lastError_ = QString::fromStdString(outcome.status().message());
    emit saveFailed(lastError_);
    return false;
  }
  if (*outcome == core::SaveOutcome::Saved) return true;
  const core::ConflictChoice choice = askUser(QString::fromStdString(file_->conflictMessage()));
  const core::Status st = file_->resolve(choice);
  if (!st) {
    lastError_ = QString::fromStdString(st.message());
    emit saveFailed(lastError_);
    return false;
  }
  if (choice == core::ConflictChoice::Cancel) {
    lastError_ = "Not saved: manifest.json changed on disk; the next change asks again.";
    emit saveFailed(lastError_);
    return false;
  }
  if (choice == core::ConflictChoice::Reload || choice == core::ConflictChoice::Merge) {
    // The steps on the stack were taken against another version of the file. Cleared later, not
    // here: this runs inside a command's redo() / undo(), which the stack still holds.
    QMetaObject::invokeMethod(
        this,
        [this] {
          undo_->clear();
          emit reloaded();
        },
        Qt::QueuedConnection);
  }
  return choice != core::ConflictChoice::Reload;
}

core::ConflictChoice CategorisationController::askUser(const QString& message) {
  if (resolver_) return resolver_(message);
  QMessageBox box(QMessageBox::Warning, "loopscope: manifest changed on disk", message);
  box.setInformativeText(
      "Merge keeps the other program's changes and applies yours on top. "
      "Overwrite replaces the file with this window's labels. "
      "Reload discards this window's unsaved labels.");
  auto* merge = box.addButton("Merge", QMessageBox::AcceptRole);
  auto* overwrite = box.addButton("Overwrite", QMessageBox::DestructiveRole);
  auto* reload = box.addButton("Reload", QMessageBox::ResetRole);
  box.addButton(QMessageBox::Cancel);
  box.setDefaultButton(merge);
  box.exec();
  if (box.clickedButton() == merge) return core::ConflictChoice::Merge;
  if (box.clickedButton() == overwrite) return core::ConflictChoice::Overwrite;
  if (box.clickedButton() == reload) return core::ConflictChoice::Reload;
  return core::ConflictChoice::Cancel;
}

}  // namespace loopscope::widgets
