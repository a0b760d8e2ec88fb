#pragma once
// Scene categorisation while browsing: keys 1 / 2 / 3 set structured / semi-structured /
// unstructured (0 clears), N / P go to the next / previous loop closure in the list, E edits
// the notes, U shows uncategorised ones only, Ctrl+Z / Ctrl+Shift+Z undo and redo. Shows
// progress (n of N categorised) and, when the dataset has reference labels, the agreement.
// Verdicts: A accepts the alignment on screen (or confirms a rule's proposal), X rejects it,
// V clears it; undone with Ctrl+Z like labels (CategoryPanelVerdicts.cpp).
// Every change is saved at once through the CategorisationController.
#include <QList>
#include <QWidget>
#include <functional>
#include <optional>

#include "loopscope/core/dataset/Dataset.hpp"

class QAction;
class QButtonGroup;
class QCheckBox;
class QLabel;
class QLineEdit;
class QMenu;
class QProgressBar;
class QPushButton;

namespace loopscope::widgets {

class AgreementView;
class CategorisationController;
class LoopClosurePanel;

class CategoryPanel : public QWidget {
  Q_OBJECT
 public:
  /// `list` is the window's loop-closure list: the panel labels its current row and moves it.
  CategoryPanel(LoopClosurePanel* list, QWidget* parent = nullptr);

  /// Opens the dataset's manifest for categorising; false when it cannot be read.
  bool openDataset(const QString& datasetDir);
  void closeDataset();
  CategorisationController* controller() const { return controller_; }
  /// The "Categorise" menu: every action with its key (add it to the window's menu bar).
  QMenu* menu() const { return menu_; }

  /// Category of the current loop closure (keys 1/2/3/0 call this).
  bool categoriseCurrent(core::SceneCategory category);
  /// Where the alignment on screen comes from (the window's AlignmentTracker).
  void setAlignmentProvider(std::function<std::optional<core::AlignmentRecord>()> provider) {
    alignment_ = std::move(provider);
  }
  /// Accepts / rejects the current loop closure's alignment (keys A / X): the one on screen,
  /// else the one a rule's verdict refers to. False (and a message) when there is none.
  bool decideCurrent(core::VerdictDecision decision);
  bool clearCurrentVerdict();
  /// "Verdict: accepted by the engineer (27 inliers, 0.012 m)".
  QString verdictText(const QString& lcId) const;
  /// Moves to the next / previous visible loop closure; false at the end. While the window is
  /// busy (loading, running) the move is queued and made when it is idle again.
  bool next();
  bool previous();
  void setUncategorisedOnly(bool on);
  /// "7 of 12 categorised".
  QString progressText() const;
  AgreementView* agreement() const { return agreement_; }
  void setAgreementVisible(bool on);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 signals:
  /// A message for the status bar.
  void message(const QString& text);

 private:
  bool move(int step);
  void raiseDock();
  void refreshCurrent();
  void refreshAll();
  void commitNotes();
  QAction* addAction(const QString& text, const QKeySequence& key, const char* name);
  void addVerdictActions();

  LoopClosurePanel* list_;
  CategorisationController* controller_;
  QMenu* menu_;
  QLabel* current_;
  QLabel* verdict_;
  std::function<std::optional<core::AlignmentRecord>()> alignment_;
  QButtonGroup* buttons_;
  QLineEdit* notes_;
  QProgressBar* progress_;
  QCheckBox* uncategorisedOnly_;
  QPushButton* showAgreement_;
  AgreementView* agreement_;
  int pendingStep_ = 0;  ///< moves asked for while busy
};

}  // namespace loopscope::widgets
