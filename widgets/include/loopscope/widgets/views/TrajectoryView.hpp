#pragma once
// The survey top-down: the navigation trajectory (grey), the trajectory optimised with the
// accepted loop closures (blue), the truth when the dataset has it (green, dashed), and every
// loop closure as an edge coloured by its verdict (green accepted, red rejected, orange a rule's
// unreviewed proposal, light grey none; dashed red when the consistency gate left it out).
// Re-optimises (core::correctTrajectory, milliseconds) whenever a verdict changes. Selecting a
// loop closure zooms to its site (its edge drawn bold); a double-click shows the whole survey.
#include <QWidget>
#include <optional>

#include "loopscope/core/graph/TrajectoryCorrection.hpp"

class QLabel;

namespace loopscope::widgets {

class TrajectoryView : public QWidget {
  Q_OBJECT
 public:
  explicit TrajectoryView(QWidget* parent = nullptr);
  /// Shows `manifest` and optimises it; nullptr clears the view.
  void setManifest(const core::Manifest* manifest);
  void setSettings(const core::PoseGraphSettings& graph) { graph_ = graph; }
  const std::optional<core::TrajectoryCorrection>& correction() const { return correction_; }
  /// One line: "22 accepted closures: mean error 0.405 -> 0.359 m".
  QString summary() const { return summary_; }
  /// Zooms to loop closure `lcId`'s site and draws its edge bold; an unknown id shows everything.
  void focusOn(const QString& lcId);
  void showAll() { focusOn(QString()); }
  const QString& focused() const { return focus_; }
  /// The view as an image (for screenshots and tests).
  QImage render(const QSize& size) const;

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  void paint(QPainter& p, const QRect& area) const;

  std::optional<core::Manifest> manifest_;
  std::optional<core::TrajectoryCorrection> correction_;
  core::PoseGraphSettings graph_;
  QString summary_;
  QString focus_;
};

}  // namespace loopscope::widgets
