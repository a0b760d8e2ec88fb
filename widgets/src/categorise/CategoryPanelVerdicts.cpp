// CategoryPanel's verdict keys: A accepts, X rejects, V clears (one undo stack with labels).
#include <QAction>
#include <QLabel>
#include <QMenu>

#include "loopscope/widgets/categorise/CategorisationController.hpp"
#include "loopscope/widgets/categorise/CategoryPanel.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"

namespace loopscope::widgets {

void CategoryPanel::addVerdictActions() {
  menu_->addSeparator();
  connect(addAction("Accept alignment", QKeySequence("A"), "actionAcceptAlignment"), &QAction::triggered, this,
          [this] { decideCurrent(core::VerdictDecision::Accepted); });
  connect(addAction("Reject alignment", QKeySequence("X"), "actionRejectAlignment"), &QAction::triggered, this,
          [this] { decideCurrent(core::VerdictDecision::Rejected); });
  connect(addAction("Clear verdict", QKeySequence("V"), "actionClearVerdict"), &QAction::triggered, this,
          &CategoryPanel::clearCurrentVerdict);
}

bool CategoryPanel::decideCurrent(core::VerdictDecision decision) {
  const QString id = list_->current();
  if (id.isEmpty() || !controller_->manifest()) {
    emit message("Open a dataset and pick a loop closure first.");
    return false;
  }
  std::optional<core::AlignmentRecord> a = alignment_ ? alignment_() : std::nullopt;
  const auto existing = controller_->verdict(id);
  if (!a && existing) a = existing->alignment;  // confirming (or overturning) a rule's proposal
  if (!a) {
    emit message("No alignment of " + id + " to judge yet: run it (F5), then A accepts, X rejects.");
    return false;
  }
  if (!controller_->decide(id, decision, *a)) return false;
  emit message(QString("%1: %2").arg(id, verdictText(id)));
  return true;
}

bool CategoryPanel::clearCurrentVerdict() {
  const QString id = list_->current();
  if (id.isEmpty() || !controller_->verdict(id)) return false;
  return controller_->setVerdict(id, std::nullopt);
}

QString CategoryPanel::verdictText(const QString& lcId) const {
  const auto v = controller_->verdict(lcId);
  if (!v) return "No verdict: run the alignment (F5), then A accepts, X rejects.";
  const auto& a = v->alignment;
  QString detail = QString("%1 + %2, %3 inliers")
                       .arg(QString::fromStdString(a.detector), QString::fromStdString(a.descriptor))
                       .arg(a.coarseInliers);
  if (a.consistencyErrorM >= 0) detail += QString(", consistency %1 m").arg(a.consistencyErrorM, 0, 'f', 4);
  if (a.covariance)
    detail += QString(", sigma %1 m").arg(std::sqrt(a.covariance->bottomRightCorner<3, 3>().trace() / 3.0), 0, 'g', 2);
  const QString what = v->decision == core::VerdictDecision::Accepted ? "<b>accepted</b>" : "<b>rejected</b>";
  if (!v->reviewed)
    return QString("Verdict: %1, proposed by %2 (%3) - A / X to confirm")
        .arg(what, QString::fromStdString(v->decidedBy), detail);
  return QString("Verdict: %1 by the engineer (%2)").arg(what, detail);
}

}  // namespace loopscope::widgets
