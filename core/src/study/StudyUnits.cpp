#include "study/StudyUnits.hpp"

#include <chrono>
#include <cstdio>
#include <set>

#include "base/Csv.hpp"
#include "loopscope/core/features/FeatureCache.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/pipeline/AlignmentPipeline.hpp"
#include "loopscope/core/study/Repeatability.hpp"
#include "study/TruthDiagnostics.hpp"

namespace loopscope::core::study {

using nlohmann::json;

const char* const kFeaturesHeader =
    "lc_id,section,category,reference_category,detector,descriptor,profile,resolution_m,status,message,success,"
    "source_points,target_points,source_keypoints,target_keypoints,source_descriptors,target_descriptors,"
    "correspondences,inliers,recall,coarse_rot_vs_prior_deg,coarse_trans_vs_prior_m,coarse_rot_vs_truth_deg,"
    "coarse_trans_vs_truth_m,fine_rot_vs_prior_deg,fine_trans_vs_prior_m,fine_rot_vs_truth_deg,"
    "fine_trans_vs_truth_m,prior_rot_vs_truth_deg,prior_trans_vs_truth_m,extraction_ms,matching_ms,coarse_ms,"
    "fine_ms,total_ms,normals_ms,detection_ms,description_ms,detection_shared,coarse_estimated,overlap_true,"
    "source_keypoints_in_overlap,keypoint_repeatability_true,true_matches,true_matches_2r,true_inliers";
const char* const kPipelineHeader =
    "lc_id,section,category,reference_category,detector,descriptor,status,message,success,initial_mean_m,"
    "initial_rms_m,initial_max_m,initial_cells,coarse_mean_m,coarse_rms_m,coarse_max_m,coarse_cells,fine_mean_m,"
    "fine_rms_m,fine_max_m,fine_cells,prior_trans_vs_truth_m,coarse_trans_vs_truth_m,fine_trans_vs_truth_m,"
    "total_ms";
const char* const kCellsHeader = "stage,x_m,y_m,error_m";
const char* const kRepeatabilityHeader =
    "submap,detector,perturbation,rotation_deg,noise_sigma_m,k1,k2,repeatable,r,reference_detect_ms,detect_ms,"
    "status,message";

namespace {

std::string categoryOf(const LoopClosure& lc) {
  if (lc.category != SceneCategory::Uncategorised) return toString(lc.category);
  return lc.referenceCategory ? toString(*lc.referenceCategory) : toString(lc.category);
}

std::vector<std::string> lcCells(const LoopClosure& lc) {
  return {lc.id, lc.section, categoryOf(lc), lc.referenceCategory ? toString(*lc.referenceCategory) : ""};
}

void add(json& stage, const char* key, double ms) {
  stage[key] = stage[key].get<double>() + ms;
}

std::string statusOf(const Status& st) {
  return st.code() == ErrorCode::Unsupported ? "unsupported" : "error";
}

void addPose(std::vector<std::string>& c, const std::optional<PoseError>& e) {
  c.push_back(e ? csv::num(e->rotationDeg) : "");
  c.push_back(e ? csv::num(e->translationM) : "");
}

constexpr std::size_t kFeatureColumns = 46;

/// One features.csv row. The coarse errors are those of the solver's estimate whenever it made
/// one (coarse_estimated), accepted by the success criterion or not, so the report can judge
/// other criteria; `truth` adds the ground-truth diagnostics when the loop closure has a truth.
std::string featureRow(const LoopClosure& lc, const std::string& det, const std::string& desc,
                       const FeatureSettings& fs, const std::string& status, const std::string& message,
                       const PipelineResult* r, const TruthOverlap* truth = nullptr, double noiseBoundM = 0.0) {
  std::vector<std::string> c = lcCells(lc);
  c.insert(c.end(), {det, desc, toString(fs.profile), csv::num(fs.resolutionM), status, message});
  if (!r) {
    c.resize(kFeatureColumns);
    c[10] = "0";
    return csv::row(c);
  }
  const bool coarseOk = r->coarse.valid;
  const bool fineOk = r->fine && r->fine->valid;
  c.push_back(r->matchingFailed ? "0" : "1");
  const auto& f = r->features;
  for (std::size_t v : {f.source.points, f.target.points, f.source.keypoints.size(), f.target.keypoints.size(),
                        f.source.validDescriptors, f.target.validDescriptors, f.correspondences.size(),
                        r->coarse.finalInliers.size()}) {
    c.push_back(csv::num(v));
  }
  c.push_back(csv::num(r->recall));
  addPose(c, coarseOk ? std::optional<PoseError>(r->coarseVsPrior) : std::nullopt);
  addPose(c, coarseOk ? r->coarseVsTruth : std::nullopt);
  addPose(c, fineOk ? std::optional<PoseError>(r->fineVsPrior) : std::nullopt);
  addPose(c, fineOk ? r->fineVsTruth : std::nullopt);
  addPose(c, r->priorVsTruth);
  const auto& t = r->timings;
  for (double v : {t.extractionMs, t.matchingMs, t.coarseMs, t.fineMs, t.totalMs}) c.push_back(csv::num(v));
  const auto& ft = f.timings;
  for (double v : {ft.normalsMs, ft.detectionMs, ft.descriptionMs}) c.push_back(csv::num(v));
  c.push_back(ft.detectionShared ? "1" : "0");
  c.push_back(r->coarse.valid ? "1" : "0");
  if (truth) {
    const TruthCounts tc = truth->count(*r, noiseBoundM);
    c.insert(c.end(),
             {csv::num(truth->fraction()), csv::num(tc.sourceKeypointsInOverlap), csv::num(tc.keypointRepeatability),
              csv::num(tc.trueMatches), csv::num(tc.trueMatchesTight), csv::num(tc.trueInliers)});
  }
  c.resize(kFeatureColumns);
  return csv::row(c);
}

void addConsistency(std::vector<std::string>& c, const SelfConsistencyResult& r) {
  if (!r.valid) {
    c.insert(c.end(), {"", "", "", "0"});
    return;
  }
  c.insert(c.end(), {csv::num(r.meanM), csv::num(r.rmsM), csv::num(r.maxM), csv::num(r.cells.size())});
}

std::string cellsCsv(const PipelineResult& r) {
  std::string text = std::string(kCellsHeader) + "\n";
  const std::pair<const char*, const SelfConsistencyResult*> stages[] = {
      {"initial", &r.consistencyInitial}, {"coarse", &r.consistencyCoarse}, {"fine", &r.consistencyFine}};
  for (const auto& [name, res] : stages) {
    if (!res->valid) continue;
    for (const auto& cell : res->cells) {
      text += csv::row({name, csv::num(cell.center.x()), csv::num(cell.center.y()), csv::num(cell.errorM)}) + "\n";
    }
  }
  return text;
}

/// Every k-th point of both submaps (about 2000 each) in the target frame, the source moved by
/// the pipeline's final estimate: the report's top-down picture of an aligned loop closure.
std::string topDownCsv(const Cloud& source, const Cloud& target, const Eigen::Isometry3d& T_target_source) {
  std::string text = "cloud,x_m,y_m,z_m\n";
  auto add = [&](const Cloud& c, const char* name, const Eigen::Isometry3d& T) {
    const std::size_t stride = std::max<std::size_t>(1, c.size() / 2000);
    for (std::size_t i = 0; i < c.size(); i += stride) {
      if (!c.points[i].allFinite()) continue;
      const Eigen::Vector3d p = T * c.points[i].cast<double>();
      text += csv::row({name, csv::num(p.x()), csv::num(p.y()), csv::num(p.z())}) + "\n";
    }
  };
  add(target, "target", Eigen::Isometry3d::Identity());
  add(source, "source", T_target_source);
  return text;
}

}  // namespace

PipelineSettings studyPipelineSettings(const UnitContext& ctx, const std::string& det, const std::string& desc) {
  PipelineSettings ps;
  ps.detector = det;
  ps.descriptor = desc;
  ps.features = ctx.features;
  const StudyConfig& c = ctx.config;
  applyResolutionDefaults(ps, ctx.resolutionM);
  c.alignment.applyTo(ps);
  ps.consistency.cellSizeM = c.consistencyCellM;
  return ps;
}

std::string partFileName(const std::string& kind, std::size_t index, const std::string& id) {
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "%s-%04zu-", kind.c_str(), index);
  std::string safe;
  for (char ch : id) safe += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '.') ? ch : '_';
  return prefix + safe + ".json";
}

Result<json> evaluateLoopClosure(const UnitContext& ctx, std::size_t index, const CancelToken& cancel,
                                 const std::function<void(double)>& step) {
  const LoopClosure& lc = ctx.dataset->manifest().loopClosures[index];
  json part = {{"kind", "lc"}, {"index", index}, {"id", lc.id}, {"status", "ok"}, {"message", ""}};
  json stage = {{"normals", 0.0},  {"detection", 0.0}, {"description", 0.0}, {"extraction", 0.0},
                {"matching", 0.0}, {"coarse", 0.0},    {"fine", 0.0},        {"total", 0.0}};
  json rows = json::array();
  auto src = ctx.dataset->loadSubmap(lc.sourceSubmap);
  auto tgt = src ? ctx.dataset->loadSubmap(lc.targetSubmap) : Result<Cloud>(src.status());
  if (!src || !tgt) {
    const std::string why = !src ? src.status().message() : tgt.status().message();
    part["status"] = "load_failed";
    part["message"] = why;
    for (const auto& det : ctx.config.detectors)
      for (const auto& desc : ctx.config.descriptors)
        rows.push_back(featureRow(lc, det, desc, ctx.features, "load_failed", why, nullptr));
    part["features"] = rows;
    part["stageMs"] = stage;
    return part;
  }
  const double runs =
      double(ctx.config.detectors.size() * ctx.config.descriptors.size() + (ctx.config.pipelineEnabled ? 3 : 0));
  double finished = 0.0;
  // Normals once per submap and keypoints once per detector, reused by all its descriptors.
  FeatureCache cache(*src, *tgt, ctx.features);
  cache.shareNeighbours(ctx.config.detectors);  // the detectors' searches of one side, once
  // Ground truth diagnostics within two resolutions (about one voxel on either side).
  std::optional<TruthOverlap> truth;
  if (lc.T_target_source_true) truth.emplace(*src, *tgt, *lc.T_target_source_true, 2.0 * ctx.resolutionM);
  // The full-pipeline pair's features, when the feature evaluation already computed them.
  const auto pipelineDet = canonicalDetectorName(ctx.config.pipelineDetector);
  const auto pipelineDesc = canonicalDescriptorName(ctx.config.pipelineDescriptor);
  std::optional<FeatureMatchResult> pipelineFeatures;
  for (const auto& det : ctx.config.detectors) {
    for (const auto& desc : ctx.config.descriptors) {
      if (cancel.cancelled()) return makeError(ErrorCode::Cancelled, "cancelled");
      if (step) step(finished++ / runs);  // the pipeline run counts as 3 pairs (fine + consistency)
      PipelineSettings ps = studyPipelineSettings(ctx, det, desc);
      ps.runFine = ctx.config.featuresRunFine;
      ps.computeConsistency = false;
      auto f = cache.match(det, desc, {}, cancel);
      if (f && pipelineDet && pipelineDesc && f->detector == *pipelineDet && f->descriptor == *pipelineDesc) {
        pipelineFeatures = *f;
      }
      auto r = f ? alignMatchedFeatures(*src, *tgt, std::move(f).value(), lc.T_target_source_prior,
                                        lc.T_target_source_true, ps, {}, cancel)
                 : Result<PipelineResult>(f.status());
      if (!r) {
        if (r.status().code() == ErrorCode::Cancelled) return r.status();
        rows.push_back(featureRow(lc, det, desc, ctx.features, statusOf(r.status()), r.status().message(), nullptr));
        continue;
      }
      rows.push_back(featureRow(lc, det, desc, ctx.features, r->matchingFailed ? "matching_failed" : "ok",
                                r->matchingFailed ? r->failure : "", &*r, truth ? &*truth : nullptr,
                                ps.coarse.noiseBoundM));
      // Stage sums count shared work once: normals on the first pair, keypoints on the
      // detector's first pair, each descriptor where it was computed (the per-pair rows report
      // what the pair would cost on its own).
      const auto& ft = r->features.timings;
      const double own =
          ft.descriptionWorkMs + (ft.normalsShared ? 0.0 : ft.normalsMs) + (ft.detectionShared ? 0.0 : ft.detectionMs);
      add(stage, "normals", ft.normalsShared ? 0.0 : ft.normalsMs);
      add(stage, "detection", ft.detectionShared ? 0.0 : ft.detectionMs);
      add(stage, "description", ft.descriptionWorkMs);
      stage["extraction"] = stage["extraction"].get<double>() + own;
      stage["matching"] = stage["matching"].get<double>() + r->timings.matchingMs;
      stage["coarse"] = stage["coarse"].get<double>() + r->timings.coarseMs;
      stage["fine"] = stage["fine"].get<double>() + r->timings.fineMs;
      stage["total"] =
          stage["total"].get<double>() + own + r->timings.matchingMs + r->timings.coarseMs + r->timings.fineMs;
    }
  }
  part["features"] = rows;
  stage["pipeline"] = 0.0;
  part["stageMs"] = stage;
  if (ctx.config.pipelineEnabled) {
    if (step) step(finished / runs);
    PipelineSettings ps = studyPipelineSettings(ctx, ctx.config.pipelineDetector, ctx.config.pipelineDescriptor);
    ps.runFine = true;
    ps.computeConsistency = true;
    auto f = pipelineFeatures ? Result<FeatureMatchResult>(*pipelineFeatures)
                              : cache.match(ps.detector, ps.descriptor, {}, cancel);
    auto r = f ? alignMatchedFeatures(*src, *tgt, std::move(f).value(), lc.T_target_source_prior,
                                      lc.T_target_source_true, ps, {}, cancel)
               : Result<PipelineResult>(f.status());
    std::vector<std::string> c = lcCells(lc);
    c.insert(c.end(), {ps.detector, ps.descriptor});
    if (!r) {
      if (r.status().code() == ErrorCode::Cancelled) return r.status();
      c.insert(c.end(), {statusOf(r.status()), r.status().message(), "0"});
      c.resize(25);
    } else {
      c.insert(c.end(), {r->matchingFailed ? "matching_failed" : "ok", r->matchingFailed ? r->failure : "",
                         r->matchingFailed ? "0" : "1"});
      addConsistency(c, r->consistencyInitial);
      addConsistency(c, r->consistencyCoarse);
      addConsistency(c, r->consistencyFine);
      c.push_back(r->priorVsTruth ? csv::num(r->priorVsTruth->translationM) : "");
      c.push_back(r->coarseVsTruth && !r->matchingFailed ? csv::num(r->coarseVsTruth->translationM) : "");
      c.push_back(r->fineVsTruth && r->fine && r->fine->valid ? csv::num(r->fineVsTruth->translationM) : "");
      c.push_back(csv::num(r->timings.totalMs));
      part["cells"] = cellsCsv(*r);
      part["topdown"] = topDownCsv(*src, *tgt, r->T_target_source);
      part["stageMs"]["pipeline"] = r->timings.totalMs;
    }
    part["pipeline"] = csv::row(c);
  }
  return part;
}

Result<json> evaluateSubmap(const UnitContext& ctx, std::size_t index, const std::string& id,
                            const CancelToken& cancel) {
  const auto& rs = ctx.config.repeatability;
  json part = {{"kind", "submap"}, {"index", index}, {"id", id}, {"status", "ok"}, {"message", ""}};
  json rows = json::array();
  double detectMs = 0.0;
  std::vector<Perturbation> perturbations;
  for (double a : rs.rotationsDeg) perturbations.push_back({a, 0.0});
  for (double s : rs.noiseSigmasM) perturbations.push_back({0.0, s});
  auto cloud = ctx.dataset->loadSubmap(id);
  std::vector<Result<RepeatabilitySweep>> sweeps;
  if (cloud) {
    // One perturbed copy and one normal estimation per perturbation, shared by the detectors.
    sweeps = measureRepeatabilityAll(*cloud, ctx.config.detectors, ctx.features, perturbations, rs.epsilonM,
                                     rs.seed + static_cast<std::uint32_t>(index), cancel);
  }
  for (std::size_t d = 0; d < ctx.config.detectors.size(); ++d) {
    const auto& det = ctx.config.detectors[d];
    if (!cloud) {
      part["status"] = "load_failed";
      part["message"] = cloud.status().message();
      rows.push_back(csv::row({id, det, "", "", "", "", "", "", "", "", "", "load_failed", cloud.status().message()}));
      continue;
    }
    const auto& sweep = sweeps[d];
    if (!sweep) {
      if (sweep.status().code() == ErrorCode::Cancelled) return sweep.status();
      rows.push_back(
          csv::row({id, det, "", "", "", "", "", "", "", "", "", statusOf(sweep.status()), sweep.status().message()}));
      continue;
    }
    detectMs += sweep->referenceDetectMs;
    for (std::size_t i = 0; i < sweep->measures.size(); ++i) {
      const auto& m = sweep->measures[i];
      rows.push_back(
          csv::row({id, det, i < rs.rotationsDeg.size() ? "rotation" : "noise", csv::num(m.perturbation.rotationDeg),
                    csv::num(m.perturbation.noiseSigmaM), csv::num(m.k1), csv::num(m.k2), csv::num(m.repeatable),
                    csv::num(m.r), csv::num(sweep->referenceDetectMs), csv::num(m.detectMs), "ok", ""}));
    }
  }
  part["repeatability"] = rows;
  part["stageMs"] = {{"detection", detectMs}};
  return part;
}

}  // namespace loopscope::core::study
