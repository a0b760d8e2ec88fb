// InspectionView's camera presets and point picking (double-click: what the point is).
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkPointPicker.h>
#include <vtkRenderer.h>

#include <QLabel>
#include <QMouseEvent>
#include <algorithm>

#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/CorrespondenceOverlay.hpp"
#include "loopscope/widgets/views/InspectionView.hpp"
#include "loopscope/widgets/views/PointInfo.hpp"

namespace loopscope::widgets {

void InspectionView::setCamera(CameraPreset preset) {
  auto* r = view_->renderer();
  auto* cam = r->GetActiveCamera();
  double b[6];
  r->ComputeVisiblePropBounds(b);
  if (b[0] > b[1]) return;
  const Eigen::Vector3d c((b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2);
  Eigen::Vector3d dir(0.35, -0.6, 1.0), up(0, 0, 1);
  if (preset == CameraPreset::Top) dir = {0, 0, 1}, up = {0, 1, 0};
  if (preset == CameraPreset::AlongTrack) dir = {0, -1, 0.15};
  const Eigen::Vector3d p = c + dir.normalized();
  cam->SetFocalPoint(c.data());
  cam->SetPosition(p.data());
  cam->SetViewUp(up.data());
  r->ResetCamera();
  if (split_) {
    // One camera for both views: frame the union of what they show.
    double b2[6];
    view2_->renderer()->ComputeVisiblePropBounds(b2);
    if (b2[0] <= b2[1]) {
      for (int k = 0; k < 3; ++k)
        b2[2 * k] = std::min(b2[2 * k], b[2 * k]), b2[2 * k + 1] = std::max(b2[2 * k + 1], b[2 * k + 1]);
      r->ResetCamera(b2);
    }
    view2_->render();
  }
  view_->render();
  overlay_->update();
}

bool InspectionView::eventFilter(QObject* watched, QEvent* event) {
  if (watched == view_->vtkWidget() && event->type() == QEvent::MouseButtonDblClick) {
    const auto* me = static_cast<QMouseEvent*>(event);
    pickAt(me->pos().x(), me->pos().y());
    return true;
  }
  return QWidget::eventFilter(watched, event);
}

bool InspectionView::pickAt(int x, int y) {
  if (!sourceActor_ || !targetActor_) return false;
  const double dpr = view_->vtkWidget()->devicePixelRatioF();
  auto picker = vtkSmartPointer<vtkPointPicker>::New();
  picker->SetTolerance(0.005);
  picker->PickFromListOn();
  picker->AddPickList(sourceActor_);
  picker->AddPickList(targetActor_);
  const double h = view_->vtkWidget()->height() * dpr;
  if (!picker->Pick(x * dpr, h - y * dpr - 1, 0.0, view_->renderer()) || picker->GetPointId() < 0) return false;
  const bool source = picker->GetActor() == sourceActor_.Get();
  lastPick_ = describePoint(source, static_cast<int>(picker->GetPointId()));
  pickLabel_->setText(lastPick_);
  picked_ = std::make_pair(source, static_cast<int>(picker->GetPointId()));
  rebuild(false);
  emit pointPicked(lastPick_);
  return true;
}

QString InspectionView::describePoint(bool source, int index) const {
  return inputs_ ? widgets::describePoint(*inputs_, keypoints_, matches_, coarse_, source, index) : QString();
}

void InspectionView::resetCamera() {
  setCamera(CameraPreset::Iso);
}

}  // namespace loopscope::widgets
