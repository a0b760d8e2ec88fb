#include "loopscope/widgets/categorise/AgreementView.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QScrollBar>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

namespace loopscope::widgets {
namespace {
QString name(int i) {
  return QString::fromStdString(toString(core::ConfusionTable::category(i)));
}
const char* kShort[] = {"struct.", "semi", "unstruct."};
}  // namespace

AgreementView::AgreementView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  table_ = new QTableWidget(core::ConfusionTable::kClasses, core::ConfusionTable::kClasses, this);
  table_->setObjectName("confusionTable");
  // Short labels keep the table narrow enough for the dock; the tooltips say it in full.
  for (int i = 0; i < core::ConfusionTable::kClasses; ++i) {
    auto* col = new QTableWidgetItem(QString("you: ") + kShort[i]);
    col->setToolTip("your category: " + name(i));
    table_->setHorizontalHeaderItem(i, col);
    auto* row = new QTableWidgetItem(QString("ref: ") + kShort[i]);
    row->setToolTip("reference label: " + name(i));
    table_->setVerticalHeaderItem(i, row);
  }
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setFocusPolicy(Qt::NoFocus);
  // As wide as the headers ("you: semi"): a narrow dock scrolls sideways, never cuts them.
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 8);
  table_->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  table_->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  table_->setFixedHeight(table_->horizontalHeader()->sizeHint().height() +
                         core::ConfusionTable::kClasses * table_->verticalHeader()->defaultSectionSize() +
                         2 * table_->frameWidth() + table_->horizontalScrollBar()->sizeHint().height());
  summary_ = new QLabel(this);
  summary_->setObjectName("agreementSummary");
  summary_->setWordWrap(true);
  layout->addWidget(table_);
  layout->addWidget(summary_);
}

void AgreementView::setTable(const core::ConfusionTable& t) {
  for (int r = 0; r < core::ConfusionTable::kClasses; ++r) {
    for (int c = 0; c < core::ConfusionTable::kClasses; ++c) {
      auto* item = new QTableWidgetItem(QString::number(t.count(r, c)));
      item->setTextAlignment(Qt::AlignCenter);
      if (r == c) item->setBackground(QColor(200, 235, 200));
      table_->setItem(r, c, item);
    }
  }
  if (t.compared() == 0) {
    summary_->setText(
        QString("%1 loop closures carry a reference label; none categorised yet.").arg(t.withReference()));
    return;
  }
  const double kappa = t.cohenKappa();
  summary_->setText(QString("Agreement %1 % over %2 of %3 referenced loop closures; Cohen's kappa %4")
                        .arg(100.0 * t.agreement(), 0, 'f', 0)
                        .arg(t.compared())
                        .arg(t.withReference())
                        .arg(std::isnan(kappa) ? QString("n/a") : QString::number(kappa, 'f', 2)));
}

QString AgreementView::cell(int ref, int user) const {
  const auto* item = table_->item(ref, user);
  return item ? item->text() : QString();
}

QString AgreementView::summary() const {
  return summary_->text();
}

}  // namespace loopscope::widgets
