#pragma once
// The alignment the window shows now, as a verdict would store it: follows the pipeline
// worker's signals (coarse inliers, fine pose, self-consistency error after Fine, covariance)
// for the loop closure on screen, and forgets it when other clouds load or a stage restarts.
#include <QObject>
#include <functional>
#include <optional>

#include "loopscope/core/dataset/LoopVerdict.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"

namespace loopscope::widgets {

class PipelineWorker;

class AlignmentTracker : public QObject {
  Q_OBJECT
 public:
  /// `settings` gives the settings of the run in progress (the window's last run).
  AlignmentTracker(PipelineWorker* worker, std::function<core::PipelineSettings()> settings, QObject* parent = nullptr);
  /// The current alignment: set once Fine gave a valid pose (or Coarse, when fine is off).
  std::optional<core::AlignmentRecord> current() const;
  void reset();

 private:
  std::function<core::PipelineSettings()> settings_;
  core::AlignmentRecord record_;
  bool coarseOk_ = false, fineOk_ = false, fineRan_ = false;
};

}  // namespace loopscope::widgets
