#pragma once
// One undoable verdict change (accept, reject or clear one loop closure's alignment).
#include <QUndoCommand>
#include <optional>

#include "loopscope/core/dataset/LoopVerdict.hpp"

namespace loopscope::widgets {

class CategorisationController;

class SetVerdictCommand : public QUndoCommand {
 public:
  SetVerdictCommand(CategorisationController* controller, QString lcId, std::optional<core::LoopVerdict> before,
                    std::optional<core::LoopVerdict> after);
  void undo() override;
  void redo() override;

 private:
  CategorisationController* controller_;
  QString lcId_;
  std::optional<core::LoopVerdict> before_, after_;
};

}  // namespace loopscope::widgets
