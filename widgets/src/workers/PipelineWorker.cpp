#include "loopscope/widgets/workers/PipelineWorker.hpp"

#include <chrono>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/dataset/DatasetEditor.hpp"
#include "loopscope/core/io/CloudIO.hpp"

namespace loopscope::widgets {
namespace {
double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
QString q(const std::string& s) {
  return QString::fromStdString(s);
}
const char* sideName(int k) {
  return k == 0 ? "source" : "target";
}
}  // namespace

QString stageName(Stage stage) {
  switch (stage) {
    case Stage::Load:
      return "Load";
    case Stage::Detect:
      return "Detect";
    case Stage::Describe:
      return "Describe";
    case Stage::Match:
      return "Match";
    case Stage::Coarse:
      return "Coarse";
    case Stage::Fine:
      return "Fine";
    case Stage::Done:
      return "Done";
  }
  return "?";
}

void registerPipelineMetaTypes() {
  qRegisterMetaType<Stage>("loopscope::widgets::Stage");
  qRegisterMetaType<PoseKind>("loopscope::widgets::PoseKind");
  qRegisterMetaType<core::Manifest>("loopscope::core::Manifest");
  qRegisterMetaType<PipelineInputs>("loopscope::widgets::PipelineInputs");
  qRegisterMetaType<KeypointPair>("loopscope::widgets::KeypointPair");
  qRegisterMetaType<core::PipelineSettings>("loopscope::core::PipelineSettings");
  qRegisterMetaType<std::vector<core::Correspondence>>("std::vector<loopscope::core::Correspondence>");
  qRegisterMetaType<core::CoarseResult>("loopscope::core::CoarseResult");
  qRegisterMetaType<core::FineResult>("loopscope::core::FineResult");
  qRegisterMetaType<core::FineCovariance>("loopscope::core::FineCovariance");
  qRegisterMetaType<core::SelfConsistencyResult>("loopscope::core::SelfConsistencyResult");
  qRegisterMetaType<std::optional<core::PoseError>>("std::optional<loopscope::core::PoseError>");
  qRegisterMetaType<Eigen::Isometry3d>("Eigen::Isometry3d");
}

PipelineWorker::PipelineWorker(QObject* parent) : QObject(parent) {}

void PipelineWorker::invalidateFrom(Stage stage) {
  if (stage <= Stage::Detect) keypoints_.reset();
  if (stage <= Stage::Describe) descriptors_[0].reset(), descriptors_[1].reset();
  if (stage <= Stage::Match) matches_.reset();
  if (stage <= Stage::Coarse) coarse_.reset();
}

void PipelineWorker::finishLoad(core::Cloud source, core::Cloud target, const Eigen::Isometry3d& prior,
                                const Eigen::Vector3d& sourceOffset, const Eigen::Vector3d& targetOffset,
                                const std::optional<Eigen::Isometry3d>& truth, const QString& label) {
  PipelineInputs in;
  in.sourceOffset = sourceOffset;
  in.targetOffset = targetOffset;
  // Non-finite points are dropped once here, so every index the GUI shows refers to these clouds.
  in.source = core::removeNonFinite(source);
  in.target = core::removeNonFinite(target);
  for (const auto* c : {&in.source, &in.target}) {
    if (c->empty()) {
      emit stageFailed(Stage::Load,
                       QString("%1: the %2 cloud has no valid points").arg(label, sideName(c == &in.target)));
      emit idle(Stage::Load, false);
      return;
    }
  }
  in.T_target_source_prior = prior;
  in.T_target_source_true = truth;
  in.resolutionM = core::estimateResolution(in.source, 5000);
  in.label = label;
  inputs_ = in;
  invalidateFrom(Stage::Detect);
  next_ = Stage::Detect;
  emit inputsLoaded(in);
  // The error map at the prior belongs to the loaded pair: it needs no run.
  core::PipelineSettings defaults;
  core::applyResolutionDefaults(defaults, in.resolutionM);
  emitConsistency(PoseKind::Initial, prior, defaults);
  emit idle(next_, cancel_.cancelled());
}

void PipelineWorker::emitConsistency(PoseKind pose, const Eigen::Isometry3d& T, const core::PipelineSettings& s) {
  if (cancel_.cancelled()) return;
  emit consistencyReady(pose, core::selfConsistencyError(inputs_->target, inputs_->source, T, s.consistency),
                        s.consistency.cellSizeM);
}

void PipelineWorker::openDataset(const QString& path) {
  emit busy(Stage::Load);
  emit progress("reading " + path, -1.0);
  auto ds = core::Dataset::open(path.toStdString());
  if (!ds) return emit stageFailed(Stage::Load, q(ds.status().message())), emit idle(next_, false);
  emit datasetOpened(q(ds->dir()), ds->manifest());
  emit idle(next_, cancel_.cancelled());
}

void PipelineWorker::loadLoopClosure(const QString& datasetDir, const QString& lcId) {
  emit busy(Stage::Load);
  auto stop = [this](const QString& why) {
    emit stageFailed(Stage::Load, why), emit idle(Stage::Load, cancel_.cancelled());
  };
  emit progress("reading the manifest", 0.0);
  auto ds = core::Dataset::open(datasetDir.toStdString());
  if (!ds) return stop(q(ds.status().message()));
  const core::LoopClosure* lc = ds->manifest().findLoopClosure(lcId.toStdString());
  if (!lc) return stop("no loop closure " + lcId);
  if (cancel_.cancelled()) return stop("cancelled");
  emit progress(lcId + ": loading " + q(lc->sourceSubmap), 0.2);
  auto src = ds->loadSubmap(lc->sourceSubmap);
  if (!src) return stop(q(src.status().message()));
  if (cancel_.cancelled()) return stop("cancelled");
  emit progress(lcId + ": loading " + q(lc->targetSubmap), 0.5);
  auto tgt = ds->loadSubmap(lc->targetSubmap);
  if (!tgt) return stop(q(tgt.status().message()));
  if (cancel_.cancelled()) return stop("cancelled");
  emit progress(lcId + ": preparing", 0.8);
  finishLoad(std::move(*src), std::move(*tgt), lc->T_target_source_prior,
             core::submapPointOffset(*ds->manifest().findSubmap(lc->sourceSubmap)),
             core::submapPointOffset(*ds->manifest().findSubmap(lc->targetSubmap)), lc->T_target_source_true,
             QString("%1 (%2)").arg(lcId, q(lc->section)));
}

void PipelineWorker::loadFiles(const QString& source, const QString& target) {
  emit busy(Stage::Load);
  auto stop = [this](const QString& why) {
    emit stageFailed(Stage::Load, why), emit idle(Stage::Load, cancel_.cancelled());
  };
  // Survey-scale files are read again shifted by their rounded centre, in double precision, as
  // the batch's SOURCE TARGET form does (docs/import.md).
  auto load = [](const QString& path, Eigen::Vector3d& offset) -> core::Result<core::Cloud> {
    auto c = core::loadCloud(path.toStdString());
    if (!c) return c;
    offset = core::farCloudOffset(*c);
    if (offset.isZero()) return c;
    core::LoadOptions o;
    o.offset = offset;
    return core::loadCloud(path.toStdString(), o);
  };
  Eigen::Vector3d da = Eigen::Vector3d::Zero(), db = Eigen::Vector3d::Zero();
  emit progress("loading " + source, 0.0);
  auto a = load(source, da);
  if (!a) return stop(q(a.status().message()));
  if (cancel_.cancelled()) return stop("cancelled");
  emit progress("loading " + target, 0.4);
  auto b = load(target, db);
  if (!b) return stop(q(b.status().message()));
  if (cancel_.cancelled()) return stop("cancelled");
  emit progress("preparing", 0.8);
  // The prior is identity in the files' frames: S(-db) S(da) in the shifted ones.
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  prior.translation() = da - db;
  finishLoad(std::move(*a), std::move(*b), prior, da, db, std::nullopt,
             QString("%1 -> %2").arg(source.section('/', -1), target.section('/', -1)));
}

void PipelineWorker::runStage(Stage stage, const core::PipelineSettings& settings) {
  run(stage, settings);
  emit idle(next_, cancel_.cancelled());
}

void PipelineWorker::runFrom(Stage first, const core::PipelineSettings& settings) {
  const Stage last = settings.runFine ? Stage::Fine : Stage::Coarse;
  for (int s = static_cast<int>(first); s <= static_cast<int>(last); ++s) {
    if (!run(static_cast<Stage>(s), settings) || paused_ || cancel_.cancelled()) break;
  }
  emit idle(next_, cancel_.cancelled());
}

bool PipelineWorker::run(Stage stage, const core::PipelineSettings& s) {
  auto failed = [&](const QString& why) {
    emit stageFailed(stage, why);
    return false;
  };
  if (!inputs_) return failed("open a loop closure or two clouds first");
  if (stage == Stage::Load || stage == Stage::Done) return failed("nothing to run");
  emit busy(stage);
  const auto t0 = std::chrono::steady_clock::now();
  invalidateFrom(stage);
  const core::Cloud* clouds[2] = {&inputs_->source, &inputs_->target};
  if (stage == Stage::Detect) {
    // Normals once per cloud, shared by detector and descriptor (as core::matchFeatures does).
    KeypointPair kp;
    for (int k = 0; k < 2; ++k) {
      withNormals_[k] = *clouds[k];
      withNormals_[k].normals.clear();
      if (auto st = core::estimateNormals(withNormals_[k], s.features.normals.radiusM); !st)
        return failed(q(st.message()));
      if (cancel_.cancelled()) return failed("cancelled");
      auto r = core::detectKeypoints(withNormals_[k], s.detector, s.features);
      if (!r) return failed(q(r.status().message()));
      (k == 0 ? kp.source : kp.target) = std::move(*r);
      if (cancel_.cancelled()) return failed("cancelled");
    }
    kp.ms = msSince(t0);
    keypoints_ = kp;
    next_ = Stage::Describe;
    emit keypointsReady(kp);
    for (int k = 0; k < 2; ++k) {
      if ((k == 0 ? kp.source : kp.target).size() == 0) {
        return failed(QString("%1 found 0 keypoints on the %2 cloud (try larger radii or the 'scaled' profile)")
                          .arg(q(s.detector), sideName(k)));
      }
    }
    return true;
  }
  if (stage == Stage::Describe) {
    if (!keypoints_) return failed("run Detect first");
    for (int k = 0; k < 2; ++k) {
      const auto& idx = (k == 0 ? keypoints_->source : keypoints_->target).indices;
      auto r = core::computeDescriptors(withNormals_[k], idx, s.descriptor, s.features, core::ExecutionMode::Parallel,
                                        cancel_);
      if (!r) return failed(q(r.status().message()));
      descriptors_[k] = std::move(*r);
      if (cancel_.cancelled()) return failed("cancelled");
    }
    next_ = Stage::Match;
    emit descriptorsReady(static_cast<int>(descriptors_[0]->size()), static_cast<int>(descriptors_[1]->size()),
                          msSince(t0));
    for (int k = 0; k < 2; ++k) {
      if (descriptors_[k]->size() == 0)
        return failed(QString("%1: 0 valid descriptors on the %2 cloud").arg(q(s.descriptor), sideName(k)));
    }
    return true;
  }
  if (stage == Stage::Match) {
    if (!descriptors_[0] || !descriptors_[1]) return failed("run Describe first");
    core::FeatureMatchResult m;
    m.detector = s.detector;
    m.descriptor = s.descriptor;
    m.correspondences = core::matchDescriptors(*descriptors_[0], *descriptors_[1], s.features.matching);
    matches_ = m;
    next_ = Stage::Coarse;
    emit matchesReady(m.correspondences, msSince(t0));
    if (m.correspondences.empty()) return failed("no descriptor matches survived");
    return true;
  }
  if (stage == Stage::Coarse) {
    if (!matches_) return failed("run Match first");
    core::CoarseSettings solver = s.coarse;
    solver.minInliers = s.success.minInliers;  // until the worker runs core's stepwise pipeline (issue 16)
    core::CoarseResult c =
        core::alignCoarse(core::toPointCorrespondences(*matches_, *clouds[0], *clouds[1]), solver, cancel_);
    if (cancel_.cancelled()) return failed("cancelled");
    coarse_ = c;
    next_ = Stage::Fine;
    std::optional<core::PoseError> vsPrior, vsTruth;
    if (c.valid) {
      vsPrior = core::poseError(c.T_target_source, inputs_->T_target_source_prior);
      if (inputs_->T_target_source_true) vsTruth = core::poseError(c.T_target_source, *inputs_->T_target_source_true);
    }
    emit coarseReady(c, core::modifiedRecall(c.finalInliers.size(), matches_->correspondences.size()), vsPrior,
                     vsTruth);
    if (s.computeConsistency && c.valid && !c.matchingFailed) emitConsistency(PoseKind::Coarse, c.T_target_source, s);
    // A failed match is a result, not the end: Fine still runs from the prior, as in the study.
    if (c.matchingFailed)
      emit stageFailed(stage, c.reason.empty() ? "feature matching failed: too few inliers" : q(c.reason));
    return true;
  }
  // Fine: from the coarse estimate when it succeeded, else from the prior.
  const bool coarseOk = coarse_ && coarse_->valid && !coarse_->matchingFailed;
  const Eigen::Isometry3d T_init_target_source = coarseOk ? coarse_->T_target_source : inputs_->T_target_source_prior;
  auto onIteration = [this](int i, double rms, std::size_t inliers, const Eigen::Isometry3d& T) {
    emit icpIteration(i, rms, static_cast<int>(inliers), T);
  };
  core::FineResult f = core::alignFine(*clouds[0], *clouds[1], T_init_target_source,
                                       core::fineSettingsFor(s.fine, *clouds[1]), onIteration, cancel_);
  if (f.cancelled) return failed("cancelled");
  next_ = Stage::Done;
  std::optional<core::PoseError> vsPrior, vsTruth;
  if (f.valid) {
    vsPrior = core::poseError(f.T_target_source, inputs_->T_target_source_prior);
    if (inputs_->T_target_source_true) vsTruth = core::poseError(f.T_target_source, *inputs_->T_target_source_true);
  }
  emit fineReady(f, vsPrior, vsTruth);
  if (f.valid) {
    // What an accepted verdict stores; one more pass over the pairs, as the batch's align does.
    const core::FineSettings used = core::fineSettingsFor(s.fine, *clouds[1]);
    core::FineCovarianceSettings cs;
    cs.maxCorrespondenceDistanceM = used.maxCorrespondenceDistanceM;
    cs.kernelScaleM = used.kernelScaleMinM;
    cs.normalRadiusM = used.normalRadiusM;
    emit covarianceReady(core::estimateFineCovariance(*clouds[0], *clouds[1], f.T_target_source, cs));
  }
  if (s.computeConsistency) emitConsistency(PoseKind::Fine, f.valid ? f.T_target_source : T_init_target_source, s);
  if (!f.valid) return failed("ICP invalid: " + q(f.reason));
  return true;
}

}  // namespace loopscope::widgets
