// `loopscope-batch dataset new | add-submap | add-loop | import | check`: a dataset from a
// user's own submaps and poses (docs/import.md). Each command rewrites manifest.json atomically,
// after the cloud files it adds are complete.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "Commands.hpp"
#include "LoopClosureInput.hpp"
#include "Validators.hpp"
#include "loopscope/core/dataset/DatasetEditor.hpp"
#include "loopscope/core/io/PoseIO.hpp"

namespace loopscope::app {
namespace {

struct PoseOptions {
  std::string form = "auto";
  std::string trajectory, trajectoryFormat = "tum", key;
  bool trajectoryIsTruth = false;
};

struct DatasetOptions {
  std::string dir, name, file, id, pose, truePose, columns, pairs;
  std::string source, target, prior, truth, section, category;
  double voxel = 0.0, timestamp = 0.0;
  PoseOptions poses;
};

int usage(const std::string& message) {
  std::cerr << "error: " << message << "\n";
  return kExitUsage;
}

/// A pose option: empty stays unset.
int readPose(const std::string& text, const std::string& form, const char* flag,
             std::optional<Eigen::Isometry3d>& out) {
  if (text.empty()) return kExitOk;
  auto f = core::poseFormFromString(form);
  if (!f) return usage(f.status().message());
  auto T = core::parsePoseOrFile(text, *f, flag);
  if (!T) return fail(T.status());
  out = *T;
  return kExitOk;
}

int runNew(const DatasetOptions& o) {
  auto ds = core::createDataset(o.dir, o.name);
  if (!ds) return fail(ds.status());
  std::cout << "created " << ds->manifestPath() << " (empty: add submaps with 'dataset add-submap', or a table with "
            << "'dataset import')\n";
  return kExitOk;
}

int runAddSubmap(const DatasetOptions& o) {
  auto ds = core::Dataset::open(o.dir);
  if (!ds) return fail(ds.status());
  core::SubmapImport in;
  in.file = o.file;
  in.id = o.id;
  in.columns = o.columns;
  in.voxelM = o.voxel;
  in.timestamp = o.timestamp;
  std::optional<Eigen::Isometry3d> pose, truePose;
  if (int rc = readPose(o.pose, o.poses.form, "--pose", pose); rc) return rc;
  if (int rc = readPose(o.truePose, o.poses.form, "--true-pose", truePose); rc) return rc;
  if (!o.poses.trajectory.empty()) {
    auto format = core::trajectoryFormatFromString(o.poses.trajectoryFormat);
    if (!format) return usage(format.status().message());
    auto traj = core::readTrajectory(o.poses.trajectory, *format);
    if (!traj) return fail(traj.status());
    const std::string key = o.poses.key.empty() ? std::filesystem::path(o.file).filename().string() : o.poses.key;
    auto e = traj->find(key);
    if (!e) return fail(e.status());
    (o.poses.trajectoryIsTruth ? truePose : pose) = e->pose;
    if (*format == core::TrajectoryFormat::Tum && o.timestamp == 0.0) in.timestamp = e->time;
  }
  if (pose) in.pose = *pose;
  in.truePose = truePose;
  auto e = core::addSubmap(*ds, in);
  if (!e) return fail(e.status());
  if (auto st = ds->save(); !st) return fail(st);
  std::cout << "added submap '" << e->id << "' (" << e->file << ") to " << ds->manifestPath() << "\n";
  const Eigen::Vector3d d = core::submapPointOffset(*e);
  if (!d.isZero())
    std::cout << "  stored shifted by (" << d.x() << ", " << d.y() << ", " << d.z()
              << ") m: survey-scale coordinates keep their millimetres as float32\n";
  return kExitOk;
}

int runAddLoop(const DatasetOptions& o) {
  auto ds = core::Dataset::open(o.dir);
  if (!ds) return fail(ds.status());
  core::LoopImport in;
  in.source = o.source;
  in.target = o.target;
  in.id = o.id;
  in.section = o.section;
  if (!o.category.empty()) {
    auto c = core::sceneCategoryFromString(o.category);
    if (!c) return usage("--category '" + o.category + "': structured, semi-structured, unstructured or uncategorised");
    in.category = *c;
  }
  if (int rc = readPose(o.prior, o.poses.form, "--prior", in.prior); rc) return rc;
  if (int rc = readPose(o.truth, o.poses.form, "--truth", in.truth); rc) return rc;
  auto lc = core::addLoop(*ds, in);
  if (!lc) return fail(lc.status());
  if (auto st = ds->save(); !st) return fail(st);
  std::cout << "added loop closure '" << lc->id << "' (" << lc->sourceSubmap << " -> " << lc->targetSubmap << ")"
            << (lc->T_target_source_true ? " with ground truth" : "") << " to " << ds->manifestPath() << "\n";
  return kExitOk;
}

int runImport(const DatasetOptions& o) {
  auto ds = core::Dataset::open(o.dir);
  if (!ds) {
    if (ds.status().code() != core::ErrorCode::NotFound) return fail(ds.status());
    ds = core::createDataset(o.dir, o.name);  // importing into a new folder makes the dataset
    if (!ds) return fail(ds.status());
  }
  core::PairsImport in;
  in.pairsCsv = o.pairs;
  in.columns = o.columns;
  in.voxelM = o.voxel;
  in.trajectory = o.poses.trajectory;
  in.trajectoryFormat = o.poses.trajectoryFormat;
  in.trajectoryIsTruth = o.poses.trajectoryIsTruth;
  auto summary = core::importPairs(*ds, in);
  if (!summary) return fail(summary.status());
  if (auto st = ds->save(); !st) return fail(st);
  for (const auto& n : summary->notes) std::cout << "note: " << n << "\n";
  std::cout << "imported " << summary->loopsAdded << " loop closures and " << summary->submapsAdded << " submaps into "
            << ds->manifestPath() << "; check it with 'loopscope-batch dataset check " << o.dir << "'\n";
  return kExitOk;
}

int runCheck(const DatasetOptions& o) {
  int errors = 0, warnings = 0;
  for (const auto& f : core::checkDataset(o.dir)) {
    const char* tag = f.level == core::CheckFinding::Error     ? "error: "
                      : f.level == core::CheckFinding::Warning ? "warning: "
                                                               : "";
    (f.level == core::CheckFinding::Info ? std::cout : std::cerr) << tag << f.text << "\n";
    errors += f.level == core::CheckFinding::Error;
    warnings += f.level == core::CheckFinding::Warning;
  }
  std::cout << (errors ? "FAILED: " : "ok: ") << errors << " errors, " << warnings << " warnings\n";
  return errors ? kExitInputError : kExitOk;
}

void addPoseForm(CLI::App* cmd, PoseOptions& p) {
  cmd->add_option("--pose-form", p.form,
                  "How pose numbers read: auto (by count: 16/12 matrix, 7 x y z qx qy qz qw, 6 x y z roll pitch yaw "
                  "in degrees), matrix, tum, xyzrpy")
      ->capture_default_str();
}

void addTrajectory(CLI::App* cmd, PoseOptions& p, bool withKey) {
  cmd->add_option("--trajectory", p.trajectory, "Poses from a trajectory file (TUM, KITTI, gt.log or Stanford .conf)");
  cmd->add_option("--trajectory-format", p.trajectoryFormat, "tum, kitti, gt.log or conf")->capture_default_str();
  if (withKey)
    cmd->add_option("--key", p.key,
                    "The trajectory entry: TUM timestamp, KITTI index, conf file name (default: the file's name)");
  cmd->add_flag("--trajectory-is-truth", p.trajectoryIsTruth,
                "The trajectory is ground truth (default: the navigation estimate)");
}

}  // namespace

CommandRunner addDatasetCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("dataset",
                                 "Make a dataset from your own submaps, poses and loop closures "
                                 "(docs/import.md)");
  cmd->require_subcommand(1);
  auto o = std::make_shared<DatasetOptions>();
  auto* mk = cmd->add_subcommand("new", "Create an empty dataset folder");
  mk->add_option("dir", o->dir, "Dataset folder")->required();
  mk->add_option("--name", o->name, "Dataset name (default: the folder's)");

  auto* sub = cmd->add_subcommand("add-submap", "Add one cloud file as a submap (stored as submaps/ID.pcd)");
  sub->add_option("dir", o->dir, "Dataset folder")->required();
  sub->add_option("file", o->file, "Cloud file: .pcd .ply .xyz .txt .csv .asc .pts")->required();
  sub->add_option("--id", o->id, "Submap id (default: the file's stem)");
  sub->add_option("--pose", o->pose, "T_world_submap from the navigation: numbers or a file (default identity)");
  sub->add_option("--true-pose", o->truePose, "The true T_world_submap, when known");
  sub->add_option("--timestamp", o->timestamp, "The submap's reference time, seconds")
      ->check(finiteIn(-kHuge, kHuge, "a finite number"));
  sub->add_option("--columns", o->columns, "ASCII files: what each column is, e.g. x,y,z,skip,r,g,b");
  sub->add_option("--voxel", o->voxel, "Voxel-downsample on import, metres")->check(kFinitePositive);
  addPoseForm(sub, o->poses);
  addTrajectory(sub, o->poses, true);

  auto* loop = cmd->add_subcommand("add-loop", "Add a loop closure between two submaps");
  loop->add_option("dir", o->dir, "Dataset folder")->required();
  loop->add_option("--source", o->source, "Source submap id")->required();
  loop->add_option("--target", o->target, "Target submap id")->required();
  loop->add_option("--id", o->id, "Loop closure id (default lcNNN)");
  loop->add_option("--prior", o->prior, "T_target_source from the navigation (default: from the submaps' poses)");
  loop->add_option("--truth", o->truth, "The true T_target_source (default: from the submaps' true poses)");
  loop->add_option("--section", o->section, "Survey section, e.g. 'Shipwreck B'");
  loop->add_option("--category", o->category, "structured, semi-structured, unstructured or uncategorised");
  addPoseForm(loop, o->poses);

  auto* imp =
      cmd->add_subcommand("import", "Make or extend a dataset from a table of pairs (one row per loop closure)");
  imp->add_option("dir", o->dir, "Dataset folder (made when it has no manifest)")->required();
  imp->add_option("--pairs", o->pairs, "CSV: source,target[,id,prior,truth,section,category,...] (docs/import.md)")
      ->required();
  imp->add_option("--name", o->name, "Dataset name, for a new dataset");
  imp->add_option("--columns", o->columns, "ASCII point files: what each column is");
  imp->add_option("--voxel", o->voxel, "Voxel-downsample each cloud on import, metres")->check(kFinitePositive);
  addTrajectory(imp, o->poses, false);

  auto* check = cmd->add_subcommand("check", "Validate everything a dataset's manifest refers to");
  check->add_option("dir", o->dir, "Dataset folder")->required();

  return [o, mk, sub, loop, imp, check]() -> int {
    if (mk->parsed()) return runNew(*o);
    if (sub->parsed()) return runAddSubmap(*o);
    if (loop->parsed()) return runAddLoop(*o);
    if (imp->parsed()) return runImport(*o);
    if (check->parsed()) return runCheck(*o);
    return kExitUsage;
  };
}

}  // namespace loopscope::app
