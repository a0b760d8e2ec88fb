#include "loopscope/widgets/panels/ResultsPanel.hpp"

#include <qcustomplot.h>

#include <QFormLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "loopscope/widgets/views/RecallPlot.hpp"

namespace loopscope::widgets {
namespace {
const QStringList kRows = {"keypoints", "descriptors", "matches",     "inliers", "recall",
                           "coarse",    "fine",        "consistency", "timings"};
const QStringList kErrorTicks = {"coarse\nprior", "coarse\ntruth", "fine\nprior", "fine\ntruth"};  // error vs
const QStringList kStages = {"Detect", "Describe", "Match", "Coarse", "Fine"};
/// The stage each row belongs to ("consistency" and "timings" span stages: see clearFrom).
Stage rowStage(const QString& row) {
  if (row == "keypoints") return Stage::Detect;
  if (row == "descriptors") return Stage::Describe;
  if (row == "matches") return Stage::Match;
  if (row == "fine") return Stage::Fine;
  if (row == "inliers" || row == "recall" || row == "coarse" || row == "consistency") return Stage::Coarse;
  return Stage::Done;  // timings: every stage's own entry
}
QString pose(const char* label, const std::optional<core::PoseError>& e) {
  if (!e) return QString("%1 -").arg(label);
  return QString("%1 %2 deg / %3 m").arg(label).arg(e->rotationDeg, 0, 'f', 3).arg(e->translationM, 0, 'f', 4);
}
}  // namespace

ResultsPanel::ResultsPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  for (const auto& row : kRows) {
    auto* label = new QLabel("-", this);
    label->setObjectName("result_" + row);
    label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    label->setWordWrap(true);
    rows_[row] = label;
    form->addRow(row, label);
  }
  layout->addLayout(form);

  icpPlot_ = new QCustomPlot(this);
  icpPlot_->setObjectName("icpPlot");
  icpPlot_->setMinimumHeight(160);
  icpPlot_->addGraph(icpPlot_->xAxis, icpPlot_->yAxis);
  icpPlot_->addGraph(icpPlot_->xAxis, icpPlot_->yAxis2);
  icpPlot_->graph(0)->setName("RMS (m)");
  icpPlot_->graph(0)->setPen(QPen(QColor(30, 110, 220), 2));
  icpPlot_->graph(0)->setScatterStyle(QCPScatterStyle::ssDisc);
  icpPlot_->graph(1)->setName("inliers");
  icpPlot_->graph(1)->setPen(QPen(QColor(220, 120, 30), 2));
  icpPlot_->xAxis->setLabel("ICP iteration");
  // The axis titles and ticks in their curves' colours are the legend (a legend box covered the
  // curves); few, short ticks keep the two value axes from crowding the narrow dock.
  const auto colourAxis = [&](QCPAxis* axis, const QString& label, const QColor& c, int decimals) {
    axis->setLabel(label);
    axis->setLabelColor(c);
    axis->setTickLabelColor(c);
    axis->setTickLabelFont(QFont(font().family(), 7));
    axis->ticker()->setTickCount(4);
    axis->setNumberFormat(decimals > 0 ? "gb" : "f");
    axis->setNumberPrecision(decimals);
  };
  colourAxis(icpPlot_->yAxis, "RMS (m)", QColor(30, 110, 220), 3);
  colourAxis(icpPlot_->yAxis2, "inliers", QColor(220, 120, 30), 0);
  icpPlot_->xAxis->setTickLabelFont(QFont(font().family(), 7));
  icpPlot_->yAxis2->setVisible(true);
  layout->addWidget(icpPlot_, 1);

  timingPlot_ = new QCustomPlot(this);
  timingPlot_->setObjectName("timingPlot");
  timingPlot_->setMinimumHeight(130);
  auto* bars = new QCPBars(timingPlot_->xAxis, timingPlot_->yAxis);
  bars->setBrush(QColor(60, 160, 120));
  auto ticker = QSharedPointer<QCPAxisTickerText>::create();
  for (int i = 0; i < kStages.size(); ++i) ticker->addTick(i + 1, kStages[i]);
  timingPlot_->xAxis->setTicker(ticker);
  timingPlot_->xAxis->setRange(0.3, kStages.size() + 0.7);
  timingPlot_->yAxis->setLabel("ms");
  timingPlot_->xAxis->setTickLabelRotation(35);
  layout->addWidget(timingPlot_, 1);

  recallPlot_ = new RecallPlot(this);
  layout->addWidget(recallPlot_, 1);

  // Errors: rotation bars (deg, left axis) beside translation bars (m, right axis).
  errorPlot_ = new QCustomPlot(this);
  errorPlot_->setObjectName("errorPlot");
  errorPlot_->setMinimumHeight(150);
  auto* rot = new QCPBars(errorPlot_->xAxis, errorPlot_->yAxis);
  rot->setName("rotation (deg)");
  rot->setBrush(QColor(70, 110, 220));
  rot->setWidth(0.35);
  auto* tr = new QCPBars(errorPlot_->xAxis, errorPlot_->yAxis2);
  tr->setName("translation (m)");
  tr->setBrush(QColor(220, 130, 40));
  tr->setWidth(0.35);
  auto eticker = QSharedPointer<QCPAxisTickerText>::create();
  for (int i = 0; i < kErrorTicks.size(); ++i) eticker->addTick(i + 1, kErrorTicks[i]);
  errorPlot_->xAxis->setTicker(eticker);
  errorPlot_->xAxis->setRange(0.4, kErrorTicks.size() + 0.6);
  errorPlot_->xAxis->setTickLabelFont(QFont(font().family(), 7));  // four two-line labels in a narrow dock
  // The axis titles, in their bars' colours, are the legend (a legend box would hide bars).
  errorPlot_->yAxis->setLabel("rot. (deg)");  // short: the plot is short
  errorPlot_->yAxis->setLabelColor(QColor(70, 110, 220));
  errorPlot_->yAxis2->setLabel("transl. (m)");
  errorPlot_->yAxis2->setLabelColor(QColor(220, 130, 40));
  errorPlot_->yAxis2->setVisible(true);
  layout->addWidget(errorPlot_, 1);
  for (int i = 0; i < 4; ++i) rotDeg_[i] = transM_[i] = std::numeric_limits<double>::quiet_NaN();
}

void ResultsPanel::clear() {
  for (auto* l : rows_) l->setText("-");
  consistency_[1].clear();
  consistency_[2].clear();
  if (!consistency_[0].isEmpty()) setRow("consistency", consistency_[0]);
  recallPlot_->clear();
  matches_ = 0;
  timings_.clear();
  icpPlot_->graph(0)->data()->clear();
  icpPlot_->graph(1)->data()->clear();
  resetIcpAxes();
  replotTimings();
  for (int i = 0; i < 4; ++i) rotDeg_[i] = transM_[i] = std::numeric_limits<double>::quiet_NaN();
  replotErrors();
}

void ResultsPanel::clearFrom(Stage stage) {
  if (stage <= Stage::Detect) return clear();
  for (auto it = rows_.begin(); it != rows_.end(); ++it)
    if (rowStage(it.key()) >= stage && it.key() != "timings" && it.key() != "consistency") it.value()->setText("-");
  for (int k = static_cast<int>(stage); k <= static_cast<int>(Stage::Fine); ++k)
    timings_.remove(kStages[k - static_cast<int>(Stage::Detect)]);
  if (stage <= Stage::Match) matches_ = 0;
  if (stage <= Stage::Coarse) {
    consistency_[1].clear();
    recallPlot_->clear();
    for (int i : {0, 1}) rotDeg_[i] = transM_[i] = std::numeric_limits<double>::quiet_NaN();
  }
  consistency_[2].clear();
  recallPlot_->clearIcp();
  for (int i : {2, 3}) rotDeg_[i] = transM_[i] = std::numeric_limits<double>::quiet_NaN();
  icpPlot_->graph(0)->data()->clear();
  icpPlot_->graph(1)->data()->clear();
  resetIcpAxes();
  QStringList parts;
  for (const auto& t : consistency_)
    if (!t.isEmpty()) parts << t;
  setRow("consistency", parts.isEmpty() ? "-" : parts.join("; "));
  replotTimings();
  replotErrors();
}

void ResultsPanel::resetIcpAxes() {
  // An empty plot shows no leftover scale of an earlier run.
  icpPlot_->xAxis->setRange(0, 5);
  icpPlot_->yAxis->setRange(0, 1);
  icpPlot_->yAxis2->setRange(0, 1);
  icpPlot_->replot();
}

void ResultsPanel::setStaleFrom(std::optional<Stage> stage) {
  staleFrom_ = stage;
  for (auto it = rows_.begin(); it != rows_.end(); ++it) {
    const bool stale = isStale(it.key());
    it.value()->setStyleSheet(stale ? "color: gray;" : QString());
    it.value()->setToolTip(stale ? "Stale: the settings changed since this was computed; Step or Run recomputes it"
                                 : QString());
  }
  // Plots grey with the first stage they show: ICP with Fine, errors and recall with Coarse.
  const auto grey = [&](QCustomPlot* plot, Stage first) {
    const bool stale = stage && *stage <= first;
    plot->setBackground(stale ? QColor(225, 225, 225) : QColor(Qt::white));
    plot->replot(QCustomPlot::rpQueuedReplot);
  };
  grey(icpPlot_, Stage::Fine);
  grey(errorPlot_, Stage::Fine);  // it shows Fine's bars too
  grey(recallPlot_->plot(), Stage::Coarse);
  grey(timingPlot_, Stage::Fine);
}

bool ResultsPanel::isStale(const QString& row) const {
  if (!staleFrom_ || !rows_.contains(row)) return false;
  const Stage s = rowStage(row);
  return s == Stage::Done ? true : s >= *staleFrom_ || (row == "consistency" && *staleFrom_ <= Stage::Fine);
}

void ResultsPanel::setRow(const QString& row, const QString& text) {
  rows_[row]->setText(text);
}
QString ResultsPanel::text(const QString& row) const {
  return rows_.contains(row) ? rows_[row]->text() : QString();
}
int ResultsPanel::icpPointsPlotted() const {
  return icpPlot_->graph(0)->dataCount();
}

void ResultsPanel::setKeypoints(const KeypointPair& k) {
  setRow("keypoints", QString("%1 / %2").arg(k.source.size()).arg(k.target.size()));
  timings_["Detect"] = k.ms;
  replotTimings();
}
void ResultsPanel::setDescriptors(int s, int t, double ms) {
  setRow("descriptors", QString("%1 / %2 valid").arg(s).arg(t));
  timings_["Describe"] = ms;
  replotTimings();
}
void ResultsPanel::setMatches(int count, double ms) {
  setRow("matches", QString::number(count));
  matches_ = static_cast<std::size_t>(count);
  timings_["Match"] = ms;
  replotTimings();
}
void ResultsPanel::setCoarse(const core::CoarseResult& c, double recall, const std::optional<core::PoseError>& vsPrior,
                             const std::optional<core::PoseError>& vsTruth) {
  setRow("inliers", QString("%1 (clique %2, rotation %3, translation %4)")
                        .arg(c.finalInliers.size())
                        .arg(c.cliqueMembers.size())
                        .arg(c.rotationInliers.size())
                        .arg(c.translationInliers.size()));
  setRow("recall", QString::number(recall, 'f', 4));
  recallPlot_->setCoarse(c.cliqueMembers.size(), c.rotationInliers.size(), c.translationInliers.size(),
                         c.finalInliers.size(), matches_);
  setRow("coarse", c.matchingFailed ? "failed: " + QString::fromStdString(c.reason)
                                    : pose("vs prior", vsPrior) + "; " + pose("vs truth", vsTruth));
  timings_["Coarse"] = c.totalMs;
  for (int i : {0, 1}) {
    const auto& e = i == 0 ? vsPrior : vsTruth;
    rotDeg_[i] = e && !c.matchingFailed ? e->rotationDeg : std::numeric_limits<double>::quiet_NaN();
    transM_[i] = e && !c.matchingFailed ? e->translationM : std::numeric_limits<double>::quiet_NaN();
  }
  replotErrors();
  replotTimings();
  icpPlot_->graph(0)->data()->clear();
  icpPlot_->graph(1)->data()->clear();
  icpPlot_->replot();
}
void ResultsPanel::addIcpIteration(int iteration, double rmsM, int inliers) {
  icpPlot_->graph(0)->addData(iteration, rmsM);
  icpPlot_->graph(1)->addData(iteration, inliers);
  icpPlot_->graph(0)->rescaleAxes();
  icpPlot_->graph(1)->rescaleAxes();
  icpPlot_->replot(QCustomPlot::rpQueuedReplot);
  if (sourcePoints_ > 0) recallPlot_->setIcp(static_cast<std::size_t>(std::max(inliers, 0)), sourcePoints_);
}
void ResultsPanel::setFine(const core::FineResult& f, const std::optional<core::PoseError>& vsPrior,
                           const std::optional<core::PoseError>& vsTruth) {
  setRow("fine", f.valid ? QString("%1 iterations, rms %2 m; %3; %4")
                               .arg(f.iterations)
                               .arg(f.rmsM, 0, 'g', 4)
                               .arg(pose("vs prior", vsPrior), pose("vs truth", vsTruth))
                         : "invalid: " + QString::fromStdString(f.reason));
  timings_["Fine"] = f.elapsedMs;
  for (int i : {2, 3}) {
    const auto& e = i == 2 ? vsPrior : vsTruth;
    rotDeg_[i] = e ? e->rotationDeg : std::numeric_limits<double>::quiet_NaN();
    transM_[i] = e ? e->translationM : std::numeric_limits<double>::quiet_NaN();
  }
  replotErrors();
  replotTimings();
}

void ResultsPanel::setConsistency(PoseKind pose, const core::SelfConsistencyResult& c) {
  static const char* names[] = {"prior", "coarse", "final"};
  const int k = static_cast<int>(pose);
  consistency_[k] = QString(names[k]) + " " +
                    (c.valid ? QString("mean %1 m over %2 cells").arg(c.meanM, 0, 'f', 4).arg(c.cells.size())
                             : "n/a (" + QString::fromStdString(c.reason) + ")");
  QStringList parts;
  for (const auto& t : consistency_)
    if (!t.isEmpty()) parts << t;
  setRow("consistency", parts.join("; "));
}

void ResultsPanel::replotErrors() {
  QVector<double> keys, rot, tr, keys2;
  double topR = 1e-3, topT = 1e-4;
  for (int i = 0; i < 4; ++i) {
    if (std::isfinite(rotDeg_[i])) keys << i + 1 - 0.18, rot << rotDeg_[i], topR = std::max(topR, rotDeg_[i]);
    if (std::isfinite(transM_[i])) keys2 << i + 1 + 0.18, tr << transM_[i], topT = std::max(topT, transM_[i]);
  }
  qobject_cast<QCPBars*>(errorPlot_->plottable(0))->setData(keys, rot);
  qobject_cast<QCPBars*>(errorPlot_->plottable(1))->setData(keys2, tr);
  errorPlot_->yAxis->setRange(0, topR * 1.15);
  errorPlot_->yAxis2->setRange(0, topT * 1.15);
  errorPlot_->replot(QCustomPlot::rpQueuedReplot);
}

void ResultsPanel::replotTimings() {
  auto* bars = qobject_cast<QCPBars*>(timingPlot_->plottable(0));
  QVector<double> keys, values;
  double top = 1.0;
  QStringList parts;
  for (int i = 0; i < kStages.size(); ++i) {
    if (!timings_.contains(kStages[i])) continue;
    keys << i + 1;
    values << timings_[kStages[i]];
    top = std::max(top, timings_[kStages[i]]);
    parts << QString("%1 %2 ms").arg(kStages[i]).arg(timings_[kStages[i]], 0, 'f', 1);
  }
  bars->setData(keys, values);
  timingPlot_->yAxis->setRange(0, top * 1.1);
  timingPlot_->replot(QCustomPlot::rpQueuedReplot);
  rows_["timings"]->setText(parts.isEmpty() ? "-" : parts.join(", "));
}

}  // namespace loopscope::widgets
