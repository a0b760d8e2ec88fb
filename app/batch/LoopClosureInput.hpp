#pragma once
// Shared by `match`, `align` (and the GUI's command line): the options naming a dataset, a loop
// closure, a detector / descriptor pair and their settings, and loading all of that.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "loopscope/core/base/Status.hpp"
#include "loopscope/core/dataset/Dataset.hpp"
#include "loopscope/core/features/FeatureSettings.hpp"
#include "loopscope/core/pipeline/AlignmentOverrides.hpp"

namespace loopscope::app {

struct FeatureCliOptions {
  /// DATASET, or SOURCE TARGET (two cloud files: no dataset needed).
  std::vector<std::string> inputs;
  std::string lc, detector, descriptor, profile = "scaled", settingsFile;
  std::string prior, truth;  ///< two-file form: T_target_source, as a pose or a pose file
  std::string columns;       ///< two-file form: ASCII point files' columns
  double voxel = 0.0;
  /// Submaps with more points are voxel-downsampled (both, one leaf) unless --voxel is given; 0: never.
  std::size_t maxPoints = kDefaultMaxPoints;
  static constexpr std::size_t kDefaultMaxPoints = 5'000'000;
  int threads = -1;     ///< -1: keep the settings' value
  double ratio = -1.0;  ///< -1: keep the settings' value
  std::vector<std::string> sets;
};

/// Adds DATASET | SOURCE TARGET, --lc, --prior, --truth, --columns, --detector, --descriptor, --profile, --voxel,
/// --settings, --set,
/// --ratio and --threads to `cmd`.
void addFeatureOptions(CLI::App* cmd, FeatureCliOptions& o, bool requireMethods = true);

struct LoopClosureInput {
  core::Dataset dataset;
  core::LoopClosure lc;
  core::Cloud source, target;
  core::FeatureSettings settings;
  core::AlignmentOverrides alignment;  ///< --set coarse.NAME=VALUE / fine.NAME=VALUE
  double resolution = 0.0;             ///< what the scaled profile was derived from
  std::string detector, descriptor;    ///< canonical names
  bool twoFiles = false;               ///< SOURCE TARGET rather than a dataset
  /// Original point = stored point + offset (far clouds are solved shifted; zero otherwise).
  Eigen::Vector3d sourceOffset = Eigen::Vector3d::Zero(), targetOffset = Eigen::Vector3d::Zero();
  bool shifted() const { return !sourceOffset.isZero() || !targetOffset.isZero(); }
  /// A relative pose of the stored clouds in the files' (or the user's original) frames.
  Eigen::Isometry3d toOriginal(const Eigen::Isometry3d& T) const;
};

/// Loads everything the options name; on failure prints one clear line and returns the exit
/// code (0 on success). `--set coarse.*` / `fine.*` go to in.alignment when `allowAlignment`
/// (align), else they are usage errors (match runs no alignment).
int loadLoopClosureInput(const FeatureCliOptions& o, LoopClosureInput& in, bool allowAlignment = false);

std::string join(const std::vector<std::string>& v);
int fail(const core::Status& st);

}  // namespace loopscope::app
