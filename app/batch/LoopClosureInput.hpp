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
  std::string dataset, lc, detector, descriptor, profile = "scaled", settingsFile;
  double voxel = 0.0;
  int threads = -1;     ///< -1: keep the settings' value
  double ratio = -1.0;  ///< -1: keep the settings' value
  std::vector<std::string> sets;
};

/// Adds dataset, --lc, --detector, --descriptor, --profile, --voxel, --settings, --set,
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
};

/// Loads everything the options name; on failure prints one clear line and returns the exit
/// code (0 on success). `--set coarse.*` / `fine.*` go to in.alignment when `allowAlignment`
/// (align), else they are usage errors (match runs no alignment).
int loadLoopClosureInput(const FeatureCliOptions& o, LoopClosureInput& in, bool allowAlignment = false);

std::string join(const std::vector<std::string>& v);
int fail(const core::Status& st);

}  // namespace loopscope::app
