#include "loopscope/widgets/categorise/SetVerdictCommand.hpp"

#include "loopscope/widgets/categorise/CategorisationController.hpp"

namespace loopscope::widgets {

SetVerdictCommand::SetVerdictCommand(CategorisationController* controller, QString lcId,
                                     std::optional<core::LoopVerdict> before, std::optional<core::LoopVerdict> after)
    : controller_(controller), lcId_(std::move(lcId)), before_(std::move(before)), after_(std::move(after)) {
  setText(after_
              ? QString("%1 %2").arg(after_->decision == core::VerdictDecision::Accepted ? "accept" : "reject", lcId_)
              : "clear verdict of " + lcId_);
}

void SetVerdictCommand::undo() {
  controller_->applyVerdict(lcId_, before_);
}
void SetVerdictCommand::redo() {
  controller_->applyVerdict(lcId_, after_);
}

}  // namespace loopscope::widgets
