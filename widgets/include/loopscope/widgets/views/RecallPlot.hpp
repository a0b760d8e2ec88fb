#pragma once
// The study's modified recall (#inliers / #features) through the pipeline, as bars: after each
// coarse sub-stage (max clique, rotation, translation, final) over the descriptor matches, and
// for ICP its inliers over the source points, updated at every ICP iteration.
#include <QWidget>
#include <cstddef>

class QCustomPlot;

namespace loopscope::widgets {

class RecallPlot : public QWidget {
  Q_OBJECT
 public:
  /// Bar order, left to right.
  enum Bar { Clique = 0, Rotation, Translation, Final, Icp, BarCount };
  explicit RecallPlot(QWidget* parent = nullptr);

  void clear();
  /// Coarse inlier counts of each sub-stage and the number of matches they came from.
  void setCoarse(std::size_t clique, std::size_t rotation, std::size_t translation, std::size_t final,
                 std::size_t matches);
  void clearIcp();  ///< the ICP bar goes, the coarse ones stay
  /// One ICP iteration: `inliers` of `sourcePoints` points (replaces the previous ICP bar).
  void setIcp(std::size_t inliers, std::size_t sourcePoints);
  /// The recall shown for `bar` (NaN when not known yet).
  double value(Bar bar) const { return values_[bar]; }
  QCustomPlot* plot() const { return plot_; }

 private:
  void replot();
  QCustomPlot* plot_ = nullptr;
  double values_[BarCount];
};

}  // namespace loopscope::widgets
