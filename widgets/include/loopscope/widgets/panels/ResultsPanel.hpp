#pragma once
// Numbers and live plots of one run: counts per stage, errors vs prior / truth, recall,
// stage timings (bars) and ICP RMS / inlier count per iteration (QCustomPlot, live).
#include <QMap>
#include <QWidget>
#include <optional>

#include "loopscope/widgets/workers/PipelineWorker.hpp"

class QLabel;
class QCustomPlot;

namespace loopscope::widgets {

class RecallPlot;

class ResultsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ResultsPanel(QWidget* parent = nullptr);

  void clear();
  /// Clears the rows, timings and plots of `stage` and every later stage (a stage about to run
  /// again, or one whose inputs went).
  void clearFrom(Stage stage);
  /// Greys the rows of `stage` and later (their settings changed); nullopt: nothing is stale.
  void setStaleFrom(std::optional<Stage> stage);
  /// Whether a row is shown as stale.
  bool isStale(const QString& row) const;
  void setKeypoints(const KeypointPair& k);
  void setDescriptors(int validSource, int validTarget, double ms);
  void setMatches(int count, double ms);
  void setCoarse(const core::CoarseResult& c, double recall, const std::optional<core::PoseError>& vsPrior,
                 const std::optional<core::PoseError>& vsTruth);
  void addIcpIteration(int iteration, double rmsM, int inliers);
  /// Source points of the loaded pair (ICP recall = inliers / source points).
  void setSourcePoints(std::size_t n) { sourcePoints_ = n; }
  void setFine(const core::FineResult& f, const std::optional<core::PoseError>& vsPrior,
               const std::optional<core::PoseError>& vsTruth);

  /// Self-consistency error at one estimate; clear() keeps the initial one (it belongs to the load).
  void setConsistency(PoseKind pose, const core::SelfConsistencyResult& result);

  /// The text shown for a row ("keypoints", "descriptors", "matches", "inliers", "recall",
  /// "coarse", "fine", "consistency", "timings"), for tests and the status bar.
  QString text(const QString& row) const;
  /// Stage timings shown, ms.
  QMap<QString, double> timingsMs() const { return timings_; }
  int icpPointsPlotted() const;
  RecallPlot* recallPlot() const { return recallPlot_; }

 private:
  void setRow(const QString& row, const QString& text);
  void replotTimings();
  void resetIcpAxes();

  QMap<QString, QLabel*> rows_;
  QMap<QString, double> timings_;
  QCustomPlot* icpPlot_ = nullptr;
  QCustomPlot* timingPlot_ = nullptr;
  QCustomPlot* errorPlot_ = nullptr;
  RecallPlot* recallPlot_ = nullptr;
  std::size_t matches_ = 0, sourcePoints_ = 0;
  QString consistency_[3];  ///< per PoseKind
  std::optional<Stage> staleFrom_;
  /// Rotation (deg) and translation (m) errors: coarse/fine x prior/truth, NaN = not known.
  double rotDeg_[4], transM_[4];
  void replotErrors();
};

}  // namespace loopscope::widgets
