#include "loopscope/widgets/views/RecallPlot.hpp"

#include <qcustomplot.h>

#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "loopscope/core/alignment/CoarseAligner.hpp"

namespace loopscope::widgets {
namespace {
const QStringList kBars = {"clique", "rotation", "translation", "final", "ICP"};
}  // namespace

RecallPlot::RecallPlot(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  plot_ = new QCustomPlot(this);
  plot_->setObjectName("recallPlot");
  plot_->setMinimumHeight(120);
  auto* bars = new QCPBars(plot_->xAxis, plot_->yAxis);
  bars->setBrush(QColor(150, 90, 200));
  bars->setWidth(0.6);
  auto ticker = QSharedPointer<QCPAxisTickerText>::create();
  for (int i = 0; i < kBars.size(); ++i) ticker->addTick(i + 1, kBars[i]);
  plot_->xAxis->setTicker(ticker);
  plot_->xAxis->setRange(0.4, kBars.size() + 0.6);
  plot_->xAxis->setTickLabelRotation(35);
  plot_->yAxis->setLabel("recall");
  layout->addWidget(plot_);
  clear();
}

void RecallPlot::clear() {
  for (double& v : values_) v = std::numeric_limits<double>::quiet_NaN();
  replot();
}

void RecallPlot::setCoarse(std::size_t clique, std::size_t rotation, std::size_t translation, std::size_t final,
                           std::size_t matches) {
  const std::size_t counts[] = {clique, rotation, translation, final};
  for (int i = Clique; i <= Final; ++i) values_[i] = core::modifiedRecall(counts[i], matches);
  values_[Icp] = std::numeric_limits<double>::quiet_NaN();
  replot();
}

void RecallPlot::clearIcp() {
  values_[Icp] = std::numeric_limits<double>::quiet_NaN();
  replot();
}

void RecallPlot::setIcp(std::size_t inliers, std::size_t sourcePoints) {
  values_[Icp] = core::modifiedRecall(inliers, sourcePoints);
  replot();
}

void RecallPlot::replot() {
  QVector<double> keys, values;
  double top = 0.05;
  for (int i = 0; i < BarCount; ++i) {
    if (!std::isfinite(values_[i])) continue;
    keys << i + 1;
    values << values_[i];
    top = std::max(top, values_[i]);
  }
  qobject_cast<QCPBars*>(plot_->plottable(0))->setData(keys, values);
  plot_->yAxis->setRange(0, std::min(1.05, top * 1.15));
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

}  // namespace loopscope::widgets
