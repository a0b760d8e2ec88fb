#include "loopscope/widgets/views/TrajectoryView.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <map>

namespace loopscope::widgets {
using core::LoopClosure;

TrajectoryView::TrajectoryView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(240, 200);
  setObjectName("trajectoryView");
}

void TrajectoryView::setManifest(const core::Manifest* m) {
  manifest_.reset();
  correction_.reset();
  summary_.clear();
  if (m && !m->submaps.empty()) {
    manifest_ = *m;
    auto c = core::correctTrajectory(*m, graph_);
    if (c) {
      correction_ = std::move(*c);
      summary_ = QString("%1 accepted loop closures (%2 left out by the gate)")
                     .arg(correction_->loopEdges())
                     .arg(correction_->gatedEdges());
      if (correction_->before)
        summary_ += QString(": mean submap-pose error %1 -> %2 m")
                        .arg(correction_->before->meanTranslationM, 0, 'f', 3)
                        .arg(correction_->after->meanTranslationM, 0, 'f', 3);
    } else {
      summary_ = QString::fromStdString(c.status().message());
    }
  }
  update();
}

void TrajectoryView::focusOn(const QString& lcId) {
  focus_ = lcId;
  update();
}

void TrajectoryView::mouseDoubleClickEvent(QMouseEvent*) {
  showAll();
}

QImage TrajectoryView::render(const QSize& size) const {
  QImage img(size, QImage::Format_RGB32);
  img.fill(Qt::white);
  QPainter p(&img);
  paint(p, QRect(QPoint(0, 0), size));
  return img;
}

void TrajectoryView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::white);
  paint(p, rect());
}

void TrajectoryView::paint(QPainter& p, const QRect& area) const {
  p.setRenderHint(QPainter::Antialiasing);
  if (!manifest_ || !correction_) {
    p.drawText(area, Qt::AlignCenter, manifest_ ? summary_ : "Open a dataset to see its trajectory");
    return;
  }
  const auto& V = correction_->graph.vertices;
  std::map<std::string, std::size_t> index;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto grow = [&](const Eigen::Vector3d& t) {
    x0 = std::min(x0, t.x()), x1 = std::max(x1, t.x()), y0 = std::min(y0, t.y()), y1 = std::max(y1, t.y());
  };
  for (std::size_t i = 0; i < V.size(); ++i) {
    index[V[i].id] = i;
    grow(V[i].T_world.translation());
    grow(correction_->optimised.T_world[i].translation());
    if (V[i].T_world_true) grow(V[i].T_world_true->translation());
  }
  const LoopClosure* focused = nullptr;
  for (const auto& lc : manifest_->loopClosures)
    if (QString::fromStdString(lc.id) == focus_) focused = &lc;
  if (focused && index.count(focused->sourceSubmap) && index.count(focused->targetSubmap)) {
    // Its site: both submaps (navigation and optimised) and 25 m around, or more when they are far apart.
    const auto a = index[focused->sourceSubmap], b = index[focused->targetSubmap];
    const Eigen::Vector3d pa = V[a].T_world.translation(), pb = V[b].T_world.translation();
    const Eigen::Vector3d c = 0.5 * (pa + pb);
    const double half = std::max(25.0, 1.5 * (pa - pb).norm());
    x0 = c.x() - half, x1 = c.x() + half, y0 = c.y() - half, y1 = c.y() + half;
  }
  const QRectF box = QRectF(area).adjusted(16, 44, -16, -16);
  p.save();
  p.setClipRect(box);
  const double s = std::min(box.width() / std::max(x1 - x0, 1e-6), box.height() / std::max(y1 - y0, 1e-6));
  // Centred in the box, north up.
  const double ox = box.left() + 0.5 * (box.width() - (x1 - x0) * s);
  const double oy = box.bottom() - 0.5 * (box.height() - (y1 - y0) * s);
  auto at = [&](const Eigen::Vector3d& t) { return QPointF(ox + (t.x() - x0) * s, oy - (t.y() - y0) * s); };
  auto path = [&](auto pose, const QPen& pen) {
    QPainterPath pp;
    for (std::size_t i = 0; i < V.size(); ++i) {
      const auto* T = pose(i);
      if (!T) return;
      i == 0 ? pp.moveTo(at(T->translation())) : pp.lineTo(at(T->translation()));
    }
    p.strokePath(pp, pen);
  };
  path([&](std::size_t i) { return V[i].T_world_true ? &*V[i].T_world_true : nullptr; },
       QPen(QColor(42, 157, 58), 1.2, Qt::DashLine));
  path([&](std::size_t i) { return &V[i].T_world; }, QPen(QColor(150, 150, 150), 1.2));
  path([&](std::size_t i) { return &correction_->optimised.T_world[i]; }, QPen(QColor(31, 95, 191), 1.4));
  std::map<std::string, bool> gated;
  for (const auto& l : correction_->optimised.loops) gated[l.label] = l.gated;
  for (const auto& lc : manifest_->loopClosures) {
    const auto a = index.find(lc.targetSubmap), b = index.find(lc.sourceSubmap);
    if (a == index.end() || b == index.end()) continue;
    if (&lc == focused) {
      p.setPen(QPen(Qt::black, 6.0));
      p.drawLine(at(correction_->optimised.T_world[a->second].translation()),
                 at(correction_->optimised.T_world[b->second].translation()));
    }
    QPen pen(QColor(200, 200, 200), 1.5);
    if (lc.verdict) {
      const bool ok = lc.verdict->decision == core::VerdictDecision::Accepted;
      pen.setColor(!lc.verdict->reviewed ? QColor(255, 159, 28) : ok ? QColor(20, 160, 60) : QColor(214, 39, 40));
      pen.setWidthF(2.5);
      if (ok && gated[lc.id]) pen.setColor(QColor(214, 39, 40)), pen.setStyle(Qt::DashLine);
    }
    p.setPen(pen);
    p.drawLine(at(correction_->optimised.T_world[a->second].translation()),
               at(correction_->optimised.T_world[b->second].translation()));
  }
  p.restore();
  p.setPen(Qt::black);
  p.drawText(QRectF(area).adjusted(8, 4, -8, 0), Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap,
             "grey navigation, blue optimised, green dashed truth. " + summary_ +
                 (focused ? "\nShowing " + focus_ + "'s site (double-click: the whole survey)" : QString()));
}

}  // namespace loopscope::widgets
