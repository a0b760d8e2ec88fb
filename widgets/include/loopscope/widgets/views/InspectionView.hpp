#pragma once
// The 3D inspection view: source and target with keypoints and correspondence lines, in one
// of three layouts, with colour modes, line filters and camera presets. Actors come from the
// plain-VTK builders in SceneBuilder / FeatureScene.
#include <vtkSmartPointer.h>

#include <QWidget>
#include <optional>

#include "loopscope/core/alignment/CoarseAligner.hpp"
#include "loopscope/widgets/scene/FeatureScene.hpp"
#include "loopscope/widgets/scene/SceneBuilder.hpp"
#include "loopscope/widgets/workers/PipelineWorker.hpp"

class QLabel;
class QComboBox;
class vtkActor;

namespace loopscope::widgets {

class CloudView;
class CorrespondenceOverlay;

class InspectionView : public QWidget {
  Q_OBJECT
 public:
  enum class Lines { None, All, InliersAndOutliers, Inliers, Outliers, Clique, RotationInliers, TranslationInliers };
  enum class CameraPreset { Top, AlongTrack, Iso };
  explicit InspectionView(QWidget* parent = nullptr);

  void setInputs(const PipelineInputs& inputs);
  void setKeypoints(const KeypointPair& keypoints);
  void setMatches(const std::vector<core::Correspondence>& matches);
  void setCoarse(const core::CoarseResult& coarse);
  /// The current estimate: moves the source (overlaid / vertically separated layouts).
  void setEstimate(const Eigen::Isometry3d& T_target_source);
  void clearResults();
  /// Drops what `stage` and later stages showed (keypoints from Detect, lines from Match, the
  /// estimate and error maps from Coarse / Fine); the source goes back to the last estimate left.
  void clearFrom(Stage stage);
  /// Per-cell self-consistency error at one estimate, drawn above the target with a scale bar
  /// when that estimate's map is the one selected.
  void setConsistency(PoseKind pose, const core::SelfConsistencyResult& result, double cellSizeM);
  /// On: the latest map there is (fine, else coarse, else initial); off: none.
  void setShowConsistency(bool show);
  /// Selects the map to draw (nullopt: none). Maps not computed yet draw nothing.
  void setErrorMap(std::optional<PoseKind> pose);
  std::optional<PoseKind> errorMap() const { return errorMap_; }
  /// True when a map is selected, computed and valid (so it is drawn).
  bool showsConsistency() const;
  bool hasConsistency(PoseKind pose) const { return consistency_[static_cast<int>(pose)].has_value(); }
  /// The scale bar's top (metres): the largest cell error over all computed maps, so colours compare.
  double errorScaleM() const;

  void setLayout(Layout layout);
  void setColorMode(ColorMode mode);
  void setLines(Lines lines);
  void setCamera(CameraPreset preset);
  void resetCamera();
  CloudView* cloudView() const { return view_; }
  /// The source's view in the split layout (shares cloudView()'s camera).
  CloudView* sourceView() const { return view2_; }
  bool isSplit() const { return split_; }
  /// 0..2: the Layout values; 3: split into two views with linked cameras.
  void setLayoutIndex(int index);
  /// What is known about one point: coordinates (its own frame), keypoint response, and the
  /// descriptor distance of its correspondence. Double-clicking a point shows this.
  QString describePoint(bool source, int index) const;
  /// Picks the cloud point under widget position (x, y); false when nothing is there.
  bool pickAt(int x, int y);
  QString lastPick() const { return lastPick_; }
  /// The point the last pick marked (a yellow dot drawn over it), if any: {source?, index}.
  std::optional<std::pair<bool, int>> pickedPoint() const { return picked_; }
  /// Number of line segments currently drawn (for tests); in the split layout, the overlay's.
  int drawnLines() const { return drawnLines_; }
  CorrespondenceOverlay* overlay() const { return overlay_; }
  /// Ends (source, target) of drawn line `i` in display coordinates, metres: of the line actors,
  /// or in the split layout of the overlay's segments (each in its own view's world).
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> drawnLine(int i) const;
  /// Where the source cloud is drawn: p_display = T * p_source (the source actor's matrix).
  Eigen::Isometry3d displayedSourcePose() const;

 signals:
  void pointPicked(const QString& description);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void rebuild(bool resetCamera);
  void updateSourcePose();
  void updateErrorMapChoices();

  CloudView* view_ = nullptr;
  CloudView* view2_ = nullptr;
  bool split_ = false;
  QComboBox *layoutBox_, *colorBox_, *linesBox_;
  std::optional<PipelineInputs> inputs_;
  std::optional<KeypointPair> keypoints_;
  std::vector<core::Correspondence> matches_;
  std::optional<core::CoarseResult> coarse_;
  std::optional<core::SelfConsistencyResult> consistency_[3];  ///< per PoseKind
  double cellSizeM_ = 1.0;
  std::optional<PoseKind> errorMap_;
  QComboBox* errorMapBox_ = nullptr;
  CorrespondenceOverlay* overlay_ = nullptr;
  Eigen::Isometry3d T_target_source_estimate_ = Eigen::Isometry3d::Identity();
  Layout layout_ = Layout::VerticallySeparated;
  ColorMode colorMode_ = ColorMode::Elevation;
  Lines lines_ = Lines::InliersAndOutliers;
  vtkSmartPointer<vtkActor> sourceActor_, targetActor_, sourceKeys_, pickMarker_;
  std::optional<std::pair<bool, int>> picked_;  ///< {source?, point index} of the last pick
  std::vector<vtkSmartPointer<vtkActor>> lineActors_;
  int drawnLines_ = 0;
  QString lastPick_;
  QLabel* pickLabel_ = nullptr;
};

}  // namespace loopscope::widgets
