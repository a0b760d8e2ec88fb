#include "loopscope/widgets/categorise/CategoryPanel.hpp"

#include <QAction>
#include <QButtonGroup>
#include <QCheckBox>
#include <QDockWidget>
#include <QEvent>
#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cstdlib>

#include "loopscope/core/dataset/CategoryLabel.hpp"
#include "loopscope/core/dataset/ConfusionTable.hpp"
#include "loopscope/widgets/categorise/AgreementView.hpp"
#include "loopscope/widgets/categorise/CategorisationController.hpp"
#include "loopscope/widgets/panels/LoopClosurePanel.hpp"

namespace loopscope::widgets {
namespace {
QString categoryName(core::SceneCategory c) {
  return QString::fromStdString(toString(c));
}
}  // namespace

CategoryPanel::CategoryPanel(LoopClosurePanel* list, QWidget* parent)
    : QWidget(parent),
      list_(list),
      controller_(new CategorisationController(this)),
      menu_(new QMenu("&Categorise", this)) {
  auto* layout = new QVBoxLayout(this);
  current_ = new QLabel("No dataset open", this);
  current_->setObjectName("categoryCurrent");
  layout->addWidget(current_);
  verdict_ = new QLabel(this);
  verdict_->setObjectName("verdictCurrent");
  verdict_->setWordWrap(true);
  layout->addWidget(verdict_);

  auto* grid = new QGridLayout;
  buttons_ = new QButtonGroup(this);
  buttons_->setExclusive(false);  // "uncategorised" is no button: all can be off
  for (int key = 1; key <= 3; ++key) {
    const auto c = *core::categoryForKey(key);
    auto* b = new QToolButton(this);
    b->setText(QString("%1  %2").arg(key).arg(categoryName(c)));
    b->setCheckable(true);
    b->setFocusPolicy(Qt::NoFocus);  // keep the keys for the shortcuts
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    b->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    buttons_->addButton(b, key);
    grid->addWidget(b, (key - 1) / 2, (key - 1) % 2);  // two columns: the dock stays narrow
  }
  connect(buttons_, &QButtonGroup::idClicked, this, [this](int key) {
    const auto l = controller_->label(list_->current());
    const auto c = *core::categoryForKey(key);
    categoriseCurrent(l && l->category == c ? core::SceneCategory::Uncategorised : c);
  });
  layout->addLayout(grid);
  notes_ = new QLineEdit(this);
  notes_->setObjectName("categoryNotes");
  notes_->setPlaceholderText("Notes (E to edit, Enter to save)");
  connect(notes_, &QLineEdit::returnPressed, this, [this] {
    commitNotes();
    list_->setFocus();
  });
  connect(notes_, &QLineEdit::editingFinished, this, &CategoryPanel::commitNotes);
  layout->addWidget(notes_);
  progress_ = new QProgressBar(this);
  progress_->setObjectName("categoryProgress");
  progress_->setFormat("%v of %m categorised");
  layout->addWidget(progress_);
  auto* row = new QHBoxLayout;
  uncategorisedOnly_ = new QCheckBox("Uncategorised only (U)", this);
  uncategorisedOnly_->setFocusPolicy(Qt::NoFocus);
  connect(uncategorisedOnly_, &QCheckBox::toggled, this, [this](bool on) { list_->setUncategorisedOnly(on); });
  row->addWidget(uncategorisedOnly_);
  showAgreement_ = new QPushButton("Agreement", this);
  showAgreement_->setCheckable(true);
  showAgreement_->setFocusPolicy(Qt::NoFocus);
  showAgreement_->setToolTip(
      "Compare with the dataset's reference labels (hidden by default, so it does not bias you)");
  row->addWidget(showAgreement_);
  layout->addLayout(row);
  agreement_ = new AgreementView(this);
  agreement_->hide();
  connect(showAgreement_, &QPushButton::toggled, agreement_, &QWidget::setVisible);
  layout->addWidget(agreement_);
  layout->addStretch(1);

  for (int key = 1; key <= 3; ++key) {
    const auto c = *core::categoryForKey(key);
    auto* a = addAction(categoryName(c), QKeySequence(QString::number(key)), nullptr);
    a->setObjectName(QString("actionCategory%1").arg(key));
    connect(a, &QAction::triggered, this, [this, c] { categoriseCurrent(c); });
  }
  connect(addAction("Clear category", QKeySequence("0"), "actionCategoryClear"), &QAction::triggered, this,
          [this] { categoriseCurrent(core::SceneCategory::Uncategorised); });
  connect(addAction("Edit notes", QKeySequence("E"), "actionEditNotes"), &QAction::triggered, this, [this] {
    raiseDock();
    notes_->setFocus();
    notes_->selectAll();
  });
  menu_->addSeparator();
  connect(addAction("Next loop closure", QKeySequence("N"), "actionNextLoopClosure"), &QAction::triggered, this,
          &CategoryPanel::next);
  connect(addAction("Previous loop closure", QKeySequence("P"), "actionPreviousLoopClosure"), &QAction::triggered, this,
          &CategoryPanel::previous);
  auto* only = addAction("Uncategorised only", QKeySequence("U"), "actionUncategorisedOnly");
  only->setCheckable(true);
  connect(only, &QAction::toggled, uncategorisedOnly_, &QCheckBox::setChecked);
  connect(uncategorisedOnly_, &QCheckBox::toggled, only, &QAction::setChecked);
  addVerdictActions();
  menu_->addSeparator();
  QAction* undo = controller_->undoStack()->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  undo->setObjectName("actionUndoCategory");
  QAction* redo = controller_->undoStack()->createRedoAction(this, "&Redo");
  redo->setShortcuts({QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")});
  redo->setObjectName("actionRedoCategory");
  menu_->addAction(undo);
  menu_->addAction(redo);

  connect(list_, &LoopClosurePanel::selected, this, &CategoryPanel::refreshCurrent);
  list_->installEventFilter(this);
  connect(controller_, &CategorisationController::labelChanged, this, [this](const QString& id) {
    if (const auto l = controller_->label(id)) list_->setCategory(id, categoryName(l->category));
    refreshCurrent();
  });
  connect(controller_, &CategorisationController::verdictChanged, this, [this] { refreshCurrent(); });
  connect(controller_, &CategorisationController::reloaded, this, &CategoryPanel::refreshAll);
  connect(controller_, &CategorisationController::saveFailed, this, &CategoryPanel::message);
  connect(controller_, &CategorisationController::reloadedFromDisk, this, &CategoryPanel::message);
  setEnabled(false);
}

QAction* CategoryPanel::addAction(const QString& text, const QKeySequence& key, const char* name) {
  QAction* a = menu_->addAction(text);
  a->setShortcut(key);
  if (name) a->setObjectName(name);
  return a;
}

bool CategoryPanel::openDataset(const QString& datasetDir) {
  const bool ok = controller_->open(datasetDir);
  if (!ok) emit message(controller_->lastError());
  setEnabled(ok);
  refreshAll();
  return ok;
}

void CategoryPanel::closeDataset() {
  controller_->close();
  setEnabled(false);
  refreshAll();
}

bool CategoryPanel::categoriseCurrent(core::SceneCategory category) {
  const QString id = list_->current();
  if (id.isEmpty() || !controller_->isOpen()) {
    emit message("Pick a loop closure of a dataset first.");
    return false;
  }
  commitNotes();  // notes typed but not yet committed belong to this loop closure
  raiseDock();    // show what the key did
  return controller_->setCategory(id, category);
}

bool CategoryPanel::next() {
  return move(+1);
}
bool CategoryPanel::previous() {
  return move(-1);
}

bool CategoryPanel::move(int step) {
  // The main window disables the list while the worker loads or runs: the view would lag.
  // Queue the move and make it when the list is enabled again: N N N typed quickly moves three
  // rows with one load at the end.
  if (!list_->isEnabled()) {
    pendingStep_ += step;
    emit message(QString("Busy; moving %1 loop closure(s) once this one has loaded.").arg(std::abs(pendingStep_)));
    return true;
  }
  commitNotes();
  const QString id = list_->neighbour(step);
  if (id.isEmpty()) {
    emit message(step > 0 ? "Last loop closure in the list." : "First loop closure in the list.");
    return false;
  }
  return list_->select(id);
}

bool CategoryPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == list_ && event->type() == QEvent::EnabledChange && list_->isEnabled() && pendingStep_ != 0) {
    // After the event: the window finishes its idle handling first.
    QTimer::singleShot(0, this, [this] {
      const int step = pendingStep_;
      pendingStep_ = 0;
      if (step != 0 && list_->isEnabled()) move(step);
    });
  }
  return QWidget::eventFilter(watched, event);
}

void CategoryPanel::setUncategorisedOnly(bool on) {
  uncategorisedOnly_->setChecked(on);
}
void CategoryPanel::setAgreementVisible(bool on) {
  showAgreement_->setChecked(on);
  raiseDock();
}

void CategoryPanel::raiseDock() {
  if (auto* dock = qobject_cast<QDockWidget*>(parentWidget())) dock->raise();  // its tab to the front
}

void CategoryPanel::commitNotes() {
  const QString id = notes_->property("lcId").toString();
  const auto l = controller_->label(id);
  if (l && QString::fromStdString(l->notes) != notes_->text()) controller_->setNotes(id, notes_->text());
}

QString CategoryPanel::progressText() const {
  const auto* m = controller_->manifest();
  if (!m) return {};
  const auto p = core::categoryProgress(*m);
  return QString("%1 of %2 categorised").arg(p.categorised).arg(p.total);
}

void CategoryPanel::refreshCurrent() {
  const auto* m = controller_->manifest();
  const QString id = list_->current();
  const auto l = controller_->label(id);
  notes_->setProperty("lcId", l ? id : QString());
  for (int key = 1; key <= 3; ++key) buttons_->button(key)->setChecked(l && l->category == *core::categoryForKey(key));
  notes_->setEnabled(l.has_value());
  if (!notes_->hasFocus() || !l) notes_->setText(l ? QString::fromStdString(l->notes) : QString());
  current_->setText(l ? QString("<b>%1</b>: %2").arg(id, categoryName(l->category))
                      : (m ? QString("Pick a loop closure") : QString("No dataset open")));
  verdict_->setText(l ? verdictText(id) : QString());
  if (m) {
    const auto p = core::categoryProgress(*m);
    progress_->setRange(0, std::max(p.total, 1));
    progress_->setValue(p.categorised);
    const auto table = core::ConfusionTable::fromManifest(*m);
    showAgreement_->setEnabled(table.withReference() > 0);
    agreement_->setTable(table);
  } else {
    progress_->setRange(0, 1);
    progress_->setValue(0);
    showAgreement_->setEnabled(false);
  }
}

void CategoryPanel::refreshAll() {
  if (const auto* m = controller_->manifest()) {
    for (const auto& lc : m->loopClosures) list_->setCategory(QString::fromStdString(lc.id), categoryName(lc.category));
  }
  refreshCurrent();
}

}  // namespace loopscope::widgets
