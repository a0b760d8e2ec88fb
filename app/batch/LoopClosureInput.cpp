#include "LoopClosureInput.hpp"

#include <algorithm>
#include <iostream>

#include "Commands.hpp"
#include "Validators.hpp"
#include "loopscope/core/base/AtomicFile.hpp"
#include "loopscope/core/cloud/CloudOps.hpp"
#include "loopscope/core/dataset/DatasetEditor.hpp"
#include "loopscope/core/features/FeatureMatching.hpp"
#include "loopscope/core/io/CloudIO.hpp"
#include "loopscope/core/io/PoseIO.hpp"

namespace loopscope::app {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

int fail(const core::Status& st) {
  std::cerr << "error: " << st.message() << "\n";
  if (st.code() == core::ErrorCode::Cancelled) return kExitCancelled;
  return kExitInputError;
}

namespace {
/// "GROUP.NAME=VALUE" (VALUE: number, true/false); GROUP coarse / fine goes to `alignment`
/// when it is given.
core::Status applySet(core::FeatureSettings& s, core::AlignmentOverrides* alignment, const std::string& text) {
  const auto dot = text.find('.'), eq = text.find('=');
  if (dot == std::string::npos || eq == std::string::npos || eq < dot) {
    return core::makeError(core::ErrorCode::InvalidInput, "--set '" + text + "': expected GROUP.NAME=VALUE");
  }
  const std::string v = text.substr(eq + 1);
  double value = 0.0;
  if (v == "true" || v == "on")
    value = 1.0;
  else if (v == "false" || v == "off")
    value = 0.0;
  else {
    try {
      std::size_t used = 0;
      value = std::stod(v, &used);
      if (used != v.size()) throw std::invalid_argument(v);
    } catch (const std::exception&) {
      return core::makeError(core::ErrorCode::InvalidInput, "--set '" + text + "': '" + v + "' is not a number");
    }
  }
  const std::string group = text.substr(0, dot), name = text.substr(dot + 1, eq - dot - 1);
  if (group == "coarse" || group == "fine") {
    if (!alignment)
      return core::makeError(core::ErrorCode::InvalidInput, "--set '" + text + "': match runs no alignment");
    return alignment->set(group, name, value);
  }
  return s.setParameter(group, name, value);
}
}  // namespace

namespace {
using core::Status;

Eigen::Isometry3d translation(const Eigen::Vector3d& v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = v;
  return T;
}

/// SOURCE TARGET: both clouds (far ones shifted by their rounded centre, in double precision),
/// and a one-pair dataset in memory, its loop closure "pair".
Status loadTwoFiles(const FeatureCliOptions& o, LoopClosureInput& in) {
  core::Cloud* clouds[2] = {&in.source, &in.target};
  Eigen::Vector3d* offsets[2] = {&in.sourceOffset, &in.targetOffset};
  for (int k = 0; k < 2; ++k) {
    core::LoadOptions load;
    load.columns = o.columns;
    auto plain = core::loadCloud(o.inputs[static_cast<std::size_t>(k)], load);
    if (!plain) return plain.status();
    if (const Eigen::Vector3d offset = core::farCloudOffset(*plain); !offset.isZero()) {
      load.offset = offset;
      auto again = core::loadCloud(o.inputs[static_cast<std::size_t>(k)], load);
      if (!again) return again.status();
      *plain = std::move(*again);
      *offsets[k] = offset;
    }
    *clouds[k] = std::move(*plain);
  }
  core::LoopClosure& lc = in.lc;
  lc.id = "pair";
  lc.sourceSubmap = o.inputs[0];
  lc.targetSubmap = o.inputs[1];
  // The user's poses are in the files' frames; the clouds are stored shifted.
  const auto fromOriginal = [&](const Eigen::Isometry3d& T) {
    return translation(-in.targetOffset) * T * translation(in.sourceOffset);
  };
  if (!o.prior.empty()) {
    auto T = core::parsePoseOrFile(o.prior, core::PoseForm::Auto, "--prior");
    if (!T) return T.status();
    lc.T_target_source_prior = fromOriginal(*T);
  } else {
    lc.T_target_source_prior = fromOriginal(Eigen::Isometry3d::Identity());
  }
  if (!o.truth.empty()) {
    auto T = core::parsePoseOrFile(o.truth, core::PoseForm::Auto, "--truth");
    if (!T) return T.status();
    lc.T_target_source_true = fromOriginal(*T);
  }
  in.twoFiles = true;
  return Status::ok();
}
}  // namespace

Eigen::Isometry3d LoopClosureInput::toOriginal(const Eigen::Isometry3d& T) const {
  return translation(targetOffset) * T * translation(-sourceOffset);
}

void addFeatureOptions(CLI::App* cmd, FeatureCliOptions& o, bool requireMethods) {
  cmd->add_option("inputs", o.inputs,
                  "DATASET (a folder or its manifest.json), or SOURCE TARGET: two cloud files (.pcd .ply .xyz .txt "
                  ".csv .asc .pts), aligned without a dataset")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--lc", o.lc, "Loop closure id (a dataset with one loop closure needs none)");
  cmd->add_option("--prior", o.prior,
                  "SOURCE TARGET: the prior T_target_source, 16 / 12 / 7 / 6 numbers or a file (docs/import.md); "
                  "default identity");
  cmd->add_option("--truth", o.truth, "SOURCE TARGET: the true T_target_source, as --prior");
  cmd->add_option("--columns", o.columns, "SOURCE TARGET: ASCII columns, e.g. x,y,z,skip,r,g,b");
  auto* det = cmd->add_option("--detector", o.detector, "Detector: " + join(core::detectorNames()));
  auto* desc = cmd->add_option("--descriptor", o.descriptor, "Descriptor: " + join(core::descriptorNames()));
  if (requireMethods) {
    det->required();
    desc->required();
  }
  cmd->add_option("--profile", o.profile,
                  "Parameter profile: scaled (radii from the clouds' resolution) or pcl-defaults (PCL's own "
                  "values: most detectors find nothing on 0.05 m voxels)")
      ->capture_default_str();
  cmd->add_option("--voxel", o.voxel, "Voxel-downsample both submaps first (metres); also the scaled profile's base")
      ->check(kFinitePositive);
  cmd->add_option(
         "--max-points", o.maxPoints,
         "Without --voxel, submaps with more points than this are voxel-downsampled first (both at one "
         "leaf, close to the smallest that fits, printed); the feature stages take time and memory in proportion "
         "(docs/reliability.md). 0 keeps every point")
      ->capture_default_str()
      ->check(wholeIn(0, 2147483647, "a whole number 0..2147483647"));
  cmd->add_option("--settings", o.settingsFile, "Feature settings JSON (FeatureSettings::toJson format)");
  cmd->add_option("--set", o.sets,
                  "Override a parameter: GROUP.NAME=VALUE, e.g. ISS.salientRadiusM=0.3 or (align) coarse.minInliers=5");
  cmd->add_option("--ratio", o.ratio, "Lowe ratio test threshold (1 = off)")
      ->check(finiteIn(0.0, 1.0, "a number 0..1"));
  cmd->add_option("--threads", o.threads, "Worker threads (0 = all cores)")->check(kThreads);
}

int loadLoopClosureInput(const FeatureCliOptions& o, LoopClosureInput& in, bool allowAlignment) {
  auto det = core::canonicalDetectorName(o.detector);
  if (!det) return std::cerr << "error: " << det.status().message() << "\n", kExitUsage;
  auto desc = core::canonicalDescriptorName(o.descriptor);
  if (!desc) return std::cerr << "error: " << desc.status().message() << "\n", kExitUsage;
  auto profile = core::featureProfileFromString(o.profile);
  if (!profile) return std::cerr << "error: " << profile.status().message() << "\n", kExitUsage;

  if (o.inputs.size() == 2) {
    if (!o.lc.empty()) {
      std::cerr << "error: --lc names a loop closure of a dataset; SOURCE TARGET is the pair itself\n";
      return kExitUsage;
    }
    if (Status st = loadTwoFiles(o, in); !st) return fail(st);
  } else {
    if (!o.prior.empty() || !o.truth.empty() || !o.columns.empty()) {
      std::cerr << "error: --prior, --truth and --columns are for SOURCE TARGET; a dataset's manifest holds them\n";
      return kExitUsage;
    }
    auto ds = core::Dataset::open(o.inputs.front());
    if (!ds) return fail(ds.status());
    const auto& lcs = ds->manifest().loopClosures;
    const core::LoopClosure* lc = o.lc.empty() && lcs.size() == 1 ? &lcs.front() : ds->manifest().findLoopClosure(o.lc);
    if (!lc) {
      std::vector<std::string> ids;
      for (const auto& l : lcs) ids.push_back(l.id);
      if (o.lc.empty())
        std::cerr << "error: " << ds->manifestPath() << " has " << lcs.size()
                  << " loop closures; choose one with --lc (" << join(ids) << ")\n";
      else
        std::cerr << "error: no loop closure '" << o.lc << "' in " << ds->manifestPath() << " (valid: " << join(ids)
                  << ")\n";
      return kExitInputError;
    }
    auto src = ds->loadSubmap(lc->sourceSubmap);
    if (!src) return fail(src.status());
    auto tgt = ds->loadSubmap(lc->targetSubmap);
    if (!tgt) return fail(tgt.status());
    in.source = std::move(*src);
    in.target = std::move(*tgt);
    in.sourceOffset = core::submapPointOffset(*ds->manifest().findSubmap(lc->sourceSubmap));
    in.targetOffset = core::submapPointOffset(*ds->manifest().findSubmap(lc->targetSubmap));
    in.lc = *lc;  // before the dataset moves
    in.dataset = std::move(*ds);
  }
  core::Cloud& source = in.source;
  core::Cloud& target = in.target;
  double voxel = o.voxel;
  if (voxel <= 0.0 && o.maxPoints > 0 && std::max(source.size(), target.size()) > o.maxPoints) {
    // A huge submap: detectors and descriptors would take hours and tens of GB (docs/reliability.md).
    const bool sourceLarger = source.size() >= target.size();
    const core::Cloud& big = sourceLarger ? source : target;
    std::cerr << "note: the " << (sourceLarger ? "source" : "target") << " has " << big.size()
              << " points, more than --max-points " << o.maxPoints << "; choosing a voxel size..." << std::endl;
    auto leaf = core::voxelForMaxPoints(big, o.maxPoints);
    if (!leaf) return fail(leaf.status());
    voxel = *leaf;
  }
  if (voxel > 0.0) {
    const std::size_t before[2] = {source.size(), target.size()};
    auto a = core::voxelDownsample(source, voxel);
    if (!a) return fail(a.status());
    auto b = core::voxelDownsample(target, voxel);
    if (!b) return fail(b.status());
    source = std::move(*a);
    target = std::move(*b);
    if (o.voxel <= 0.0)
      std::cerr << "note: both submaps voxel-downsampled at " << voxel << " m (as --voxel " << voxel << "): source "
                << before[0] << " -> " << source.size() << ", target " << before[1] << " -> " << target.size()
                << " points; --voxel V chooses the size, --max-points 0 keeps every point" << std::endl;
  }
  // The scaled profile uses the voxel when given, else the source's measured resolution.
  const double resolution = voxel > 0.0 ? voxel : core::estimateResolution(source, 5000);
  core::FeatureSettings& settings = in.settings;
  settings = core::FeatureSettings::forProfile(*profile, resolution);
  if (!o.settingsFile.empty()) {
    auto text = core::readWholeFile(o.settingsFile);
    if (!text) return fail(text.status());
    auto parsed = core::FeatureSettings::fromJson(*text);
    if (!parsed) return fail(parsed.status());
    settings = *parsed;
  }
  if (o.threads >= 0) settings.threads = o.threads;
  if (o.ratio >= 0.0) settings.matching.ratio = o.ratio;
  for (const auto& s : o.sets) {
    if (core::Status st = applySet(settings, allowAlignment ? &in.alignment : nullptr, s); !st)
      return std::cerr << "error: " << st.message() << "\n", kExitUsage;
  }

  in.resolution = resolution;
  in.detector = *det;
  in.descriptor = *desc;
  // Before minutes go into a radius that cannot work (docs/features.md, "Profiles").
  if (!o.detector.empty() && !o.descriptor.empty()) {
    for (const auto& w : core::featureCostWarnings(settings, *det, *desc, core::estimateResolution(source, 5000),
                                                   std::max(source.size(), target.size())))
      std::cerr << "warning: " << w << "\n";
  }
  return kExitOk;
}

}  // namespace loopscope::app
