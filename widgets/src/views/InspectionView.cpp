#include "loopscope/widgets/views/InspectionView.hpp"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkPointPicker.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QStandardItemModel>
#include <QVBoxLayout>
#include <algorithm>

#include "loopscope/widgets/views/CloudView.hpp"
#include "loopscope/widgets/views/CorrespondenceOverlay.hpp"
#include "loopscope/widgets/views/PointInfo.hpp"

namespace loopscope::widgets {
namespace {
// Keypoints in colours no other overlay uses (lines: green inliers, red outliers, grey others).
constexpr std::array<unsigned char, 3> kTargetKeypoint{0, 190, 255}, kSourceKeypoint{255, 60, 220};
QComboBox* combo(QWidget* parent, const char* name, const QStringList& items, int current) {
  auto* c = new QComboBox(parent);
  c->setObjectName(name);
  c->addItems(items);
  c->setCurrentIndex(current);
  return c;
}
}  // namespace

InspectionView::InspectionView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* bar = new QHBoxLayout;
  layoutBox_ = combo(this, "layout", {"Side by side", "Overlaid", "Vertically separated", "Split, linked cameras"}, 2);
  colorBox_ = combo(this, "colorBy", {"RGB", "Elevation", "Uniform"}, 1);
  linesBox_ = combo(this, "lines",
                    {"No lines", "All matches", "Inliers + outliers", "Coarse inliers", "Outliers", "Max clique",
                     "Rotation inliers", "Translation inliers"},
                    2);
  bar->addWidget(new QLabel("Layout", this));
  bar->addWidget(layoutBox_);
  bar->addWidget(new QLabel("Colour", this));
  bar->addWidget(colorBox_);
  bar->addWidget(new QLabel("Lines", this));
  bar->addWidget(linesBox_);
  bar->addStretch(1);
  layout->addLayout(bar);
  bar = new QHBoxLayout;  // second row: camera and overlays, so the view's minimum width stays small
  for (auto [name, preset] : {std::pair{"Top", CameraPreset::Top}, std::pair{"Along track", CameraPreset::AlongTrack},
                              std::pair{"Iso", CameraPreset::Iso}}) {
    auto* b = new QPushButton(name, this);
    connect(b, &QPushButton::clicked, this, [this, p = preset] { setCamera(p); });
    bar->addWidget(b);
  }
  errorMapBox_ =
      combo(this, "errorMap", {"No error map", "Error map: prior", "Error map: coarse", "Error map: fine"}, 0);
  errorMapBox_->setToolTip("Per-cell self-consistency error at the prior (once loaded), after Coarse or after Fine");
  connect(errorMapBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    errorMap_ = i <= 0 ? std::nullopt : std::optional<PoseKind>(static_cast<PoseKind>(i - 1));
    rebuild(false);
  });
  bar->addWidget(errorMapBox_);
  auto* reset = new QPushButton("Reset", this);
  connect(reset, &QPushButton::clicked, this, &InspectionView::resetCamera);
  bar->addWidget(reset);
  bar->addStretch(1);
  layout->addLayout(bar);
  view_ = new CloudView(this);
  view2_ = new CloudView(this);
  view2_->setVisible(false);
  view2_->renderer()->SetActiveCamera(view_->renderer()->GetActiveCamera());
  auto* viewsBox = new QWidget(this);
  auto* views = new QHBoxLayout(viewsBox);
  views->setContentsMargins(0, 0, 0, 0);
  views->addWidget(view_, 1);
  views->addWidget(view2_, 1);
  layout->addWidget(viewsBox, 1);
  // Lines between the two views of the split layout are drawn in 2D on top of both.
  overlay_ = new CorrespondenceOverlay(view_, view2_, viewsBox);
  // Linked cameras: interacting with either view re-renders the other with the shared camera.
  for (auto* from : {view_, view2_}) {
    auto cb = vtkSmartPointer<vtkCallbackCommand>::New();
    cb->SetClientData(this);
    cb->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      auto* me = static_cast<InspectionView*>(self);
      if (me->split_) me->view_->render(), me->view2_->render();
      me->overlay_->update();  // the lines follow the camera
    });
    from->vtkWidget()->interactor()->AddObserver(vtkCommand::InteractionEvent, cb);
  }
  pickLabel_ = new QLabel("Double-click a point to inspect it", this);
  pickLabel_->setObjectName("pickInfo");
  pickLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(pickLabel_);
  view_->vtkWidget()->installEventFilter(this);
  connect(layoutBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    // Split: target left, source (mapped by the estimate) right, one shared camera.
    split_ = i == 3;
    layout_ = split_ ? Layout::Overlaid : static_cast<Layout>(i);
    view2_->setVisible(split_);
    rebuild(true);
  });
  connect(colorBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    colorMode_ = static_cast<ColorMode>(i);
    rebuild(false);
  });
  connect(linesBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int i) {
    lines_ = static_cast<Lines>(i);
    rebuild(false);
  });
}

void InspectionView::setInputs(const PipelineInputs& inputs) {
  inputs_ = inputs;
  T_target_source_estimate_ = inputs.T_target_source_prior;
  keypoints_.reset();
  picked_.reset();
  matches_.clear();
  coarse_.reset();
  for (auto& c : consistency_) c.reset();
  updateErrorMapChoices();
  rebuild(true);
}
void InspectionView::setKeypoints(const KeypointPair& k) {
  keypoints_ = k;
  rebuild(false);
}
void InspectionView::setMatches(const std::vector<core::Correspondence>& m) {
  matches_ = m;
  coarse_.reset();
  rebuild(false);
}
void InspectionView::setCoarse(const core::CoarseResult& c) {
  coarse_ = c;
  if (c.valid && !c.matchingFailed) T_target_source_estimate_ = c.T_target_source;
  rebuild(false);
}
void InspectionView::setConsistency(PoseKind pose, const core::SelfConsistencyResult& result, double cellSizeM) {
  consistency_[static_cast<int>(pose)] = result;
  cellSizeM_ = cellSizeM;
  updateErrorMapChoices();
  rebuild(false);
}
void InspectionView::setShowConsistency(bool show) {
  std::optional<PoseKind> pick;
  for (PoseKind p : {PoseKind::Initial, PoseKind::Coarse, PoseKind::Fine}) {
    if (show && hasConsistency(p)) pick = p;
  }
  if (show && !pick) pick = PoseKind::Fine;  // selected now, drawn once Fine computes it
  setErrorMap(pick);
}
void InspectionView::setErrorMap(std::optional<PoseKind> pose) {
  errorMapBox_->setCurrentIndex(pose ? static_cast<int>(*pose) + 1 : 0);
}
bool InspectionView::showsConsistency() const {
  return errorMap_ && consistency_[static_cast<int>(*errorMap_)] && consistency_[static_cast<int>(*errorMap_)]->valid;
}
double InspectionView::errorScaleM() const {
  double top = 1e-6;
  for (const auto& c : consistency_) {
    if (c && c->valid) top = std::max(top, c->maxM);
  }
  return top;
}
void InspectionView::updateErrorMapChoices() {
  // Maps not computed yet cannot be picked (the current choice stays, and draws once computed).
  auto* model = qobject_cast<QStandardItemModel*>(errorMapBox_->model());
  for (int k = 0; k < 3; ++k) {
    if (auto* item = model ? model->item(k + 1) : nullptr) item->setEnabled(consistency_[k] && consistency_[k]->valid);
  }
}
void InspectionView::clearResults() {
  clearFrom(Stage::Detect);
}
void InspectionView::clearFrom(Stage stage) {
  // The prior's error map stays: it belongs to the load.
  if (stage <= Stage::Coarse) consistency_[static_cast<int>(PoseKind::Coarse)].reset();
  consistency_[static_cast<int>(PoseKind::Fine)].reset();
  updateErrorMapChoices();
  if (stage <= Stage::Detect) keypoints_.reset();
  if (stage <= Stage::Match) matches_.clear();
  if (stage <= Stage::Coarse) coarse_.reset();
  if (inputs_) {
    const bool coarseOk = coarse_ && coarse_->valid && !coarse_->matchingFailed;
    T_target_source_estimate_ = coarseOk ? coarse_->T_target_source : inputs_->T_target_source_prior;
  }
  rebuild(false);
}
void InspectionView::setEstimate(const Eigen::Isometry3d& T_target_source) {
  T_target_source_estimate_ = T_target_source;
  updateSourcePose();
}
void InspectionView::setLayoutIndex(int index) {
  layoutBox_->setCurrentIndex(index);
}
void InspectionView::setLayout(Layout l) {
  layoutBox_->setCurrentIndex(static_cast<int>(l));
}
void InspectionView::setColorMode(ColorMode m) {
  colorBox_->setCurrentIndex(static_cast<int>(m));
}
void InspectionView::setLines(Lines l) {
  linesBox_->setCurrentIndex(static_cast<int>(l));
}

void InspectionView::rebuild(bool resetCam) {
  auto* r = view_->renderer();
  view_->clear();
  view2_->clear();
  auto* rs = split_ ? view2_->renderer() : r;  // where the source goes
  sourceActor_ = targetActor_ = sourceKeys_ = pickMarker_ = nullptr;
  if (!inputs_) {
    lineActors_.clear();
    drawnLines_ = 0;
    overlay_->clearSegments();
    return view_->render();
  }
  const auto& in = *inputs_;
  // Both clouds share the target's elevation range so equal depths get equal colours; uniform
  // colours tell them apart.
  CloudStyle style;
  style.mode = colorMode_;
  const auto bt = core::computeBounds(in.target);
  style.zMin = bt.min.z();
  style.zMax = bt.max.z();
  style.uniform = {90, 170, 230};
  targetActor_ = makeCloudActor(in.target, style);
  style.uniform = {230, 160, 60};
  sourceActor_ = makeCloudActor(in.source, style);
  r->AddViewProp(targetActor_);
  rs->AddViewProp(sourceActor_);
  if (keypoints_) {
    r->AddViewProp(
        makeKeypointActor(in.target, keypoints_->target.indices, Eigen::Isometry3d::Identity(), kTargetKeypoint, 4.f));
    sourceKeys_ =
        makeKeypointActor(in.source, keypoints_->source.indices, Eigen::Isometry3d::Identity(), kSourceKeypoint, 4.f);
    rs->AddViewProp(sourceKeys_);
  }
  if (picked_) {
    // Where the user double-clicked: a larger dot over the point, in the source's pose if it is one.
    const auto& [onSource, index] = *picked_;
    pickMarker_ = makeKeypointActor(onSource ? in.source : in.target, {index}, Eigen::Isometry3d::Identity(),
                                    {255, 235, 0}, 12.f);
    (onSource ? rs : r)->AddViewProp(pickMarker_);
  }
  if (showsConsistency()) {
    auto lut = makeErrorLookupTable(errorScaleM());
    const auto& map = *consistency_[static_cast<int>(*errorMap_)];
    r->AddViewProp(makeConsistencyActor(map, cellSizeM_, bt.max.z() + 0.05 * (bt.max.z() - bt.min.z() + 1.0), lut));
    r->AddViewProp(makeScaleBar(lut, "error (m)"));
  }
  updateSourcePose();
  if (resetCam) setCamera(CameraPreset::Iso);
  view_->render();
  if (split_) view2_->render();
}

void InspectionView::updateSourcePose() {
  if (!inputs_ || !sourceActor_) return;
  const auto& in = *inputs_;
  auto* r = view_->renderer();
  const auto lt = layoutTransforms(layout_, core::computeBounds(in.source), core::computeBounds(in.target),
                                   T_target_source_estimate_, in.T_target_source_prior);
  setActorTransform(sourceActor_, lt.T_display_source);
  if (sourceKeys_) setActorTransform(sourceKeys_, lt.T_display_source);
  if (pickMarker_ && picked_ && picked_->first) setActorTransform(pickMarker_, lt.T_display_source);
  for (auto& a : lineActors_) r->RemoveViewProp(a);
  lineActors_.clear();
  drawnLines_ = 0;
  std::vector<CorrespondenceOverlay::Segment> segments;
  auto addLines = [&](const std::vector<int>& which, std::array<unsigned char, 3> color, float width = 1.5f,
                      double opacity = 1.0) {
    if (which.empty()) return;
    if (split_) {  // two views: the overlay draws each line from the source view to the target view
      for (int i : which) {
        if (i < 0 || static_cast<std::size_t>(i) >= matches_.size()) continue;
        const auto& m = matches_[static_cast<std::size_t>(i)];
        segments.push_back(
            {lt.T_display_source * in.source.points[static_cast<std::size_t>(m.sourceIndex)].cast<double>(),
             lt.T_display_target * in.target.points[static_cast<std::size_t>(m.targetIndex)].cast<double>(),
             QColor(color[0], color[1], color[2], static_cast<int>(255 * opacity)), width});
      }
      drawnLines_ = static_cast<int>(segments.size());
      return;
    }
    auto a = makeCorrespondenceActor(in.source, in.target, matches_, which, lt, color, width);
    a->GetProperty()->SetOpacity(opacity);
    drawnLines_ += static_cast<int>(vtkPolyData::SafeDownCast(a->GetMapper()->GetInput())->GetNumberOfLines());
    lineActors_.push_back(a);
    r->AddViewProp(a);
  };
  const std::array<unsigned char, 3> green{40, 220, 60}, red{230, 40, 40}, grey{200, 200, 200};
  if (!matches_.empty()) {
    std::vector<int> all(matches_.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    const std::vector<int> inliers = coarse_ ? coarse_->finalInliers : std::vector<int>{};
    const std::vector<int> outliers = coarse_ ? complementOf(inliers, matches_.size()) : all;
    switch (lines_) {
      case Lines::None:
        break;
      case Lines::All:
        addLines(all, grey);
        break;
      case Lines::InliersAndOutliers:
        if (!coarse_)
          addLines(all, grey);
        else
          addLines(outliers, red, 1.f, 0.45), addLines(inliers, green, 3.f);  // the few inliers must stand out
        break;
      case Lines::Inliers:
        addLines(inliers, green, 3.f);
        break;
      case Lines::Outliers:
        addLines(outliers, red);
        break;
      case Lines::Clique:
        if (coarse_) addLines(coarse_->cliqueMembers, green, 3.f);
        break;
      case Lines::RotationInliers:
        if (coarse_) addLines(coarse_->rotationInliers, green, 3.f);
        break;
      case Lines::TranslationInliers:
        if (coarse_) addLines(coarse_->translationInliers, green, 3.f);
        break;
    }
  }
  view_->render();
  if (split_) view2_->render();
  overlay_->setSegments(std::move(segments));
}

std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> InspectionView::drawnLine(int i) const {
  if (i < 0) return std::nullopt;
  if (split_) {
    if (i >= overlay_->segmentCount()) return std::nullopt;
    const auto& s = overlay_->segment(i);
    return std::pair{s.sourceWorld, s.targetWorld};
  }
  for (const auto& a : lineActors_) {
    auto* poly = vtkPolyData::SafeDownCast(a->GetMapper()->GetInput());
    const vtkIdType n = poly->GetNumberOfLines();
    if (i >= n) {
      i -= static_cast<int>(n);
      continue;
    }
    double p[3], q[3];
    poly->GetPoint(2 * i, p);  // makeCorrespondenceActor adds two points per line, source first
    poly->GetPoint(2 * i + 1, q);
    return std::pair{Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector3d(q[0], q[1], q[2])};
  }
  return std::nullopt;
}

Eigen::Isometry3d InspectionView::displayedSourcePose() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!sourceActor_ || !sourceActor_->GetUserMatrix()) return T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = sourceActor_->GetUserMatrix()->GetElement(r, c);
  }
  return T;
}

}  // namespace loopscope::widgets
