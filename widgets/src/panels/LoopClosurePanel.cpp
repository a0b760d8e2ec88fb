#include "loopscope/widgets/panels/LoopClosurePanel.hpp"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cstdlib>

namespace loopscope::widgets {
namespace {
constexpr int kId = 0, kSection = 1, kCategory = 2, kStatus = 3;
const char* kAll = "(all)";
QString statusText(LoopClosurePanel::Status s) {
  switch (s) {
    case LoopClosurePanel::Status::Success:
      return "success";
    case LoopClosurePanel::Status::Failure:
      return "failure";
    default:
      return "not run";
  }
}
}  // namespace

LoopClosurePanel::LoopClosurePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* filters = new QHBoxLayout;
  section_ = new QComboBox(this);
  category_ = new QComboBox(this);
  statusFilter_ = new QComboBox(this);
  section_->setObjectName("sectionFilter");
  category_->setObjectName("categoryFilter");
  statusFilter_->setObjectName("statusFilter");
  statusFilter_->addItems({kAll, "not run", "success", "failure"});
  for (auto* c : {section_, category_, statusFilter_}) {
    filters->addWidget(c);
    connect(c, &QComboBox::currentTextChanged, this, &LoopClosurePanel::applyFilters);
  }
  layout->addLayout(filters);
  table_ = new QTableWidget(0, 4, this);
  table_->setObjectName("loopClosures");
  table_->setHorizontalHeaderLabels({"Loop closure", "Section", "Category", "Last result"});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  // Columns as wide as their text (a narrow dock scrolls sideways rather than cutting words).
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table_);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (!current().isEmpty()) emit selected(current());
  });
}

void LoopClosurePanel::clear() {
  table_->setRowCount(0);
  status_.clear();
}

void LoopClosurePanel::setManifest(const core::Manifest& manifest) {
  const QSignalBlocker block(table_);
  clear();
  QStringList sections, categories;
  for (const auto& lc : manifest.loopClosures) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    const QString section = QString::fromStdString(lc.section),
                  category = QString::fromStdString(toString(lc.category));
    table_->setItem(row, kId, new QTableWidgetItem(QString::fromStdString(lc.id)));
    table_->setItem(row, kSection, new QTableWidgetItem(section));
    table_->setItem(row, kCategory, new QTableWidgetItem(category));
    table_->setItem(row, kStatus, new QTableWidgetItem(statusText(Status::NotRun)));
    if (!sections.contains(section)) sections << section;
    if (!categories.contains(category)) categories << category;
  }
  for (auto [combo, items] : {std::pair{section_, sections}, std::pair{category_, categories}}) {
    const QSignalBlocker b(combo);
    combo->clear();
    combo->addItem(kAll);
    combo->addItems(items);
  }
  applyFilters();
}

void LoopClosurePanel::setStatus(const QString& lcId, Status status) {
  status_[lcId] = status;
  for (int r = 0; r < table_->rowCount(); ++r) {
    if (table_->item(r, kId)->text() == lcId) table_->item(r, kStatus)->setText(statusText(status));
  }
  applyFilters();
}

bool LoopClosurePanel::select(const QString& lcId) {
  for (int r = 0; r < table_->rowCount(); ++r) {
    if (table_->item(r, kId)->text() != lcId) continue;
    table_->setRowHidden(r, false);
    table_->clearSelection();
    table_->selectRow(r);
    table_->scrollToItem(table_->item(r, kId));
    return true;
  }
  return false;
}

QString LoopClosurePanel::current() const {
  const auto rows = table_->selectionModel()->selectedRows();
  return rows.isEmpty() ? QString() : table_->item(rows.first().row(), kId)->text();
}

int LoopClosurePanel::visibleCount() const {
  int n = 0;
  for (int r = 0; r < table_->rowCount(); ++r) n += table_->isRowHidden(r) ? 0 : 1;
  return n;
}

void LoopClosurePanel::setFilters(const QString& section, const QString& category, const QString& status) {
  section_->setCurrentText(section.isEmpty() ? kAll : section);
  category_->setCurrentText(category.isEmpty() ? kAll : category);
  statusFilter_->setCurrentText(status.isEmpty() ? kAll : status);
  applyFilters();
}

void LoopClosurePanel::applyFilters() {
  auto pass = [](const QComboBox* c, const QString& v) { return c->currentText() == kAll || c->currentText() == v; };
  for (int r = 0; r < table_->rowCount(); ++r) {
    const bool show = pass(section_, table_->item(r, kSection)->text()) &&
                      pass(category_, table_->item(r, kCategory)->text()) &&
                      pass(statusFilter_, table_->item(r, kStatus)->text()) &&
                      (!uncategorisedOnly_ || table_->item(r, kCategory)->text() == "uncategorised");
    table_->setRowHidden(r, !show);
  }
}

void LoopClosurePanel::setCategory(const QString& lcId, const QString& category) {
  for (int r = 0; r < table_->rowCount(); ++r) {
    if (table_->item(r, kId)->text() == lcId) table_->item(r, kCategory)->setText(category);
  }
  if (category_->findText(category) < 0) {
    const QSignalBlocker b(category_);
    category_->addItem(category);
  }
  applyFilters();
}

void LoopClosurePanel::setUncategorisedOnly(bool on) {
  uncategorisedOnly_ = on;
  applyFilters();
}

QString LoopClosurePanel::neighbour(int step) const {
  const auto rows = table_->selectionModel()->selectedRows();
  int r = rows.isEmpty() ? (step > 0 ? -1 : table_->rowCount()) : rows.first().row();
  const int dir = step > 0 ? 1 : -1;
  for (int left = std::abs(step); left > 0;) {
    r += dir;
    if (r < 0 || r >= table_->rowCount()) return {};
    if (!table_->isRowHidden(r)) --left;
  }
  return table_->item(r, kId)->text();
}

}  // namespace loopscope::widgets
