#include "loopscope/widgets/workers/PipelineWorker.hpp"

#include <algorithm>

#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/dataset/DatasetEditor.hpp"
#include "loopscope/core/io/CloudIO.hpp"

namespace loopscope::widgets {
namespace {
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
  qRegisterMetaType<QVector<int>>("QVector<int>");
  qRegisterMetaType<ReportData>("loopscope::widgets::ReportData");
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

core::SessionStage sessionStage(Stage stage) {
  return static_cast<core::SessionStage>(static_cast<int>(stage) - static_cast<int>(Stage::Detect));
}
Stage widgetStage(core::SessionStage stage) {
  return static_cast<Stage>(static_cast<int>(stage) + static_cast<int>(Stage::Detect));
}

Stage PipelineWorker::nextStage() const {
  if (!session_.hasInputs()) return Stage::Detect;
  const auto n = session_.nextStage();
  return n ? widgetStage(*n) : Stage::Done;
}

void PipelineWorker::emitStates() {
  QVector<int> states;
  for (int k = 0; k < core::kSessionStageCount; ++k)
    states << static_cast<int>(session_.state(static_cast<core::SessionStage>(k)));
  emit stagesChanged(states, nextStage());
}

void PipelineWorker::updateSettings(const core::PipelineSettings& settings) {
  session_.setSettings(settings);
  emitStates();
}

bool PipelineWorker::finishLoad(core::Cloud source, core::Cloud target, const Eigen::Isometry3d& prior,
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
      emit idle(nextStage(), false);
      return false;
    }
  }
  in.T_target_source_prior = prior;
  in.T_target_source_true = truth;
  in.resolutionM = core::estimateResolution(in.source, 5000);
  in.label = label;
  if (auto st = session_.setInputs(in.source, in.target, prior, truth); !st) {
    emit stageFailed(Stage::Load, label + ": " + q(st.message()));
    emit idle(nextStage(), false);
    return false;
  }
  emit inputsLoaded(in);
  emitStates();
  // The error map at the prior belongs to the loaded pair: it needs no run.
  core::PipelineSettings defaults;
  core::applyResolutionDefaults(defaults, in.resolutionM);
  emit consistencyReady(PoseKind::Initial,
                        core::selfConsistencyError(in.target, in.source, prior, defaults.consistency),
                        defaults.consistency.cellSizeM);
  emit idle(nextStage(), cancel_.cancelled());
  return true;
}

void PipelineWorker::openDataset(const QString& path) {
  emit busy(Stage::Load);
  emit progress("reading " + path, -1.0);
  auto ds = core::Dataset::open(path.toStdString());
  if (!ds) return emit stageFailed(Stage::Load, q(ds.status().message())), emit idle(nextStage(), false);
  emit datasetOpened(q(ds->dir()), ds->manifest());
  emit idle(nextStage(), cancel_.cancelled());
}

void PipelineWorker::loadLoopClosure(const QString& datasetDir, const QString& lcId) {
  emit busy(Stage::Load);
  auto stop = [this](const QString& why) {
    emit stageFailed(Stage::Load, why), emit idle(nextStage(), cancel_.cancelled());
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
  const core::LoopClosure chosen = *lc;
  const QString name = QString::fromStdString(ds->manifest().name);
  if (!finishLoad(std::move(*src), std::move(*tgt), lc->T_target_source_prior,
                  core::submapPointOffset(*ds->manifest().findSubmap(lc->sourceSubmap)),
                  core::submapPointOffset(*ds->manifest().findSubmap(lc->targetSubmap)), lc->T_target_source_true,
                  QString("%1 (%2)").arg(lcId, q(lc->section))))
    return;
  loopClosure_ = chosen;
  datasetDir_ = datasetDir;
  datasetName_ = name.toStdString();
}

void PipelineWorker::loadFiles(const QString& source, const QString& target) {
  emit busy(Stage::Load);
  auto stop = [this](const QString& why) {
    emit stageFailed(Stage::Load, why), emit idle(nextStage(), cancel_.cancelled());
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
  if (finishLoad(std::move(*a), std::move(*b), prior, da, db, std::nullopt,
                 QString("%1 -> %2").arg(source.section('/', -1), target.section('/', -1)))) {
    loopClosure_.reset();
    datasetDir_.clear();
    datasetName_.clear();
  }
}

void PipelineWorker::runStage(Stage stage, const core::PipelineSettings& settings) {
  session_.setSettings(settings);
  run(stage);
  emitStates();
  emit idle(nextStage(), cancel_.cancelled());
}

void PipelineWorker::runNext(const core::PipelineSettings& settings) {
  session_.setSettings(settings);
  if (nextStage() != Stage::Done) run(nextStage());
  emitStates();
  emit idle(nextStage(), cancel_.cancelled());
}

void PipelineWorker::runFrom(Stage first, const core::PipelineSettings& settings) {
  session_.setSettings(settings);
  const Stage last = settings.runFine ? Stage::Fine : Stage::Coarse;
  // From the first stage that is not current (or `first`, if that is earlier).
  Stage from = std::min(first, nextStage());
  if (from == Stage::Done) from = Stage::Detect;  // all current: Run all runs again
  for (int s = static_cast<int>(from); s <= static_cast<int>(last); ++s) {
    if (!run(static_cast<Stage>(s)) || paused_ || cancel_.cancelled()) break;
  }
  emitStates();
  emit idle(nextStage(), cancel_.cancelled());
}

void PipelineWorker::collectReport(const core::PipelineSettings& settings) {
  session_.setSettings(settings);
  QString why;
  if (!loopClosure_) why = "reports are of a dataset's loop closures: open one (or save the pair as a dataset)";
  // Whatever is not current is computed now, through the same stages the window shows.
  while (why.isEmpty() && nextStage() != Stage::Done) {
    const Stage s = nextStage();
    if (!run(s) && session_.state(sessionStage(s)) != core::StageState::Done)
      why = cancel_.cancelled() ? "cancelled" : stageName(s) + " failed";
    if (cancel_.cancelled()) why = "cancelled";
  }
  if (why.isEmpty()) {
    ReportData d;
    d.datasetDir = datasetDir_;
    d.datasetName = datasetName_;
    d.loopClosure = *loopClosure_;
    d.source = session_.source();  // the session's own copy: the worker keeps no second one
    d.target = session_.target();
    d.settings = session_.settings();
    d.result = session_.result();
    emit reportReady(d);
  } else {
    emit reportFailed(why);
  }
  emitStates();
  emit idle(nextStage(), cancel_.cancelled());
}

bool PipelineWorker::run(Stage stage) {
  auto failed = [&](const QString& why) {
    emit stageFailed(stage, why);
    return false;
  };
  if (!session_.hasInputs()) return failed("open a loop closure or two clouds first");
  if (stage == Stage::Load || stage == Stage::Done) return failed("nothing to run");
  emit busy(stage);
  core::StageCallbacks cb;
  cb.cancel = cancel_;
  cb.progress = [this](double f, const std::string& m) { emit progress(q(m), f); };
  if (stage == Stage::Fine) {
    cb.onIcpIteration = [this](int i, double rms, std::size_t inliers, const Eigen::Isometry3d& T) {
      emit icpIteration(i, rms, static_cast<int>(inliers), T);
    };
  }
  const core::SessionStage ss = sessionStage(stage);
  if (auto st = session_.run(ss, cb); !st) return failed(q(st.message()));
  emitResult(stage);
  const QString why = q(session_.stageMessage(ss));
  // A failed match is a result, not the end: Fine still runs from the prior, as in the study.
  if (stage == Stage::Coarse) {
    if (!why.isEmpty()) emit stageFailed(stage, why);
    return true;
  }
  if (!why.isEmpty()) return failed(why);
  return true;
}

void PipelineWorker::emitResult(Stage stage) {
  const core::PipelineResult& r = session_.result();
  const core::PipelineSettings& s = session_.settings();
  const double ms = session_.stageMs(sessionStage(stage));
  switch (stage) {
    case Stage::Detect: {
      KeypointPair kp;
      kp.source = r.features.source.keypoints;
      kp.target = r.features.target.keypoints;
      kp.ms = ms;
      emit keypointsReady(kp);
      break;
    }
    case Stage::Describe:
      emit descriptorsReady(static_cast<int>(r.features.source.validDescriptors),
                            static_cast<int>(r.features.target.validDescriptors), ms);
      break;
    case Stage::Match:
      emit matchesReady(r.features.correspondences, ms);
      break;
    case Stage::Coarse: {
      std::optional<core::PoseError> vsPrior, vsTruth = r.coarseVsTruth;
      if (r.coarse.valid) vsPrior = r.coarseVsPrior;
      emit coarseReady(r.coarse, r.recall, vsPrior, vsTruth);
      if (s.computeConsistency && r.coarse.valid && !r.matchingFailed)
        emit consistencyReady(PoseKind::Coarse, r.consistencyCoarse, s.consistency.cellSizeM);
      break;
    }
    case Stage::Fine: {
      if (!r.fine) break;
      std::optional<core::PoseError> vsPrior, vsTruth = r.fineVsTruth;
      if (r.fine->valid) vsPrior = r.fineVsPrior;
      emit fineReady(*r.fine, vsPrior, vsTruth);
      if (r.fineCovariance) emit covarianceReady(*r.fineCovariance);
      if (s.computeConsistency && r.fine->valid)
        emit consistencyReady(PoseKind::Fine, r.consistencyFine, s.consistency.cellSizeM);
      break;
    }
    default:
      break;
  }
}

}  // namespace loopscope::widgets
