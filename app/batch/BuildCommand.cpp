// `loopscope-batch build --raw RAW_DIR --out DATASET_DIR`
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "Validators.hpp"
#include "loopscope/core/base/FileLock.hpp"
#include "loopscope/core/submaps/DatasetBuilder.hpp"

namespace loopscope::app {
namespace fs = std::filesystem;

namespace {
struct BuildOptions {
  std::string raw, out;
  bool force = false;
  std::string levelling = "none";
  std::string navigation = "estimated";
  bool noColor = false;
  core::submaps::BuildSettings settings;
};

int runBuild(BuildOptions o) {
  auto levelling = core::submaps::colorLevellingFromString(o.levelling);
  if (!levelling) {
    std::cerr << "error: " << levelling.status().message() << "\n";
    return kExitUsage;
  }
  o.settings.color.levelling = *levelling;
  o.settings.colorize = !o.noColor;
  if (o.navigation == "truth")
    o.settings.navigation = core::submaps::NavigationSource::Truth;
  else if (o.navigation != "estimated") {
    std::cerr << "error: --navigation must be 'estimated' or 'truth'\n";
    return kExitUsage;
  }
  std::error_code ec;
  const bool occupied = fs::exists(o.out, ec) && !(fs::is_directory(o.out, ec) && fs::is_empty(o.out, ec));
  if (occupied) {
    if (!o.force) {
      std::cerr << "error: " << o.out << ": exists and is not empty (use --force to replace it)\n";
      return kExitInputError;
    }
    if (!fs::exists(fs::path(o.out) / "manifest.json", ec)) {
      std::cerr << "error: " << o.out
                << ": is not a loopscope dataset (no manifest.json); refusing to delete it even with --force. If it is "
                   "what an interrupted build left, delete it yourself\n";
      return kExitInputError;
    }
  }
  // A window that has the dataset open holds its lock shared: it is not swapped out from under it.
  core::FileLock inUse;
  if (occupied) {
    auto lock = core::FileLock::acquire(core::datasetLockPath(o.out),
                                        "dataset " + o.out + " (open in a loopscope window, or being built)");
    if (!lock) {
      std::cerr << "error: " << lock.status().message() << "; close it there and run the build again\n";
      return kExitInputError;
    }
    inUse = std::move(*lock);
  }
  // An existing dataset is replaced only by a complete one: build beside it, then swap.
  const std::string target = occupied ? o.out + ".new" : o.out;
  if (occupied) fs::remove_all(target, ec);
  const auto cancel = installInterruptHandler();
  auto result = core::submaps::buildDataset(o.raw, target, o.settings, terminalProgress("build"), cancel);
  if (!result) {
    std::cerr << "\nerror: " << result.status().message() << "\n";
    const auto code = result.status().code();
    return code == core::ErrorCode::Cancelled ? kExitCancelled : kExitInputError;
  }
  if (occupied) {
    fs::remove_all(o.out, ec);
    if (!ec) fs::rename(target, o.out, ec);
    if (ec) {
      std::cerr << "error: cannot replace " << o.out << " (" << ec.message() << "); the new dataset is in " << target
                << "\n";
      return kExitInputError;
    }
  }
  const auto& s = *result;
  double reg = 0, col = 0;
  std::size_t raw = 0, colored = 0, uncolored = 0;
  for (const auto& l : s.loops) {
    reg += l.registrationS;
    col += l.colorS;
    raw += l.rawPoints;
    colored += l.coloredPoints;
    uncolored += l.uncoloredPoints;
  }
  std::cout << "wrote dataset " << o.out << ": " << s.built << " loop closures built, " << s.failed << " skipped, in "
            << std::fixed << std::setprecision(1) << s.seconds << " s\n"
            << "  registration " << std::setprecision(2) << (reg > 0 ? raw / reg / 1e6 : 0.0)
            << " M points/s per thread"
            << ", colour "
            << (o.settings.colorize
                    ? std::to_string(colored) + " points coloured, " + std::to_string(uncolored) + " seen by no camera"
                    : std::string("off"))
            << "\n";
  for (const auto& l : s.loops) {
    if (!l.ok) std::cout << "  skipped " << l.id << ": " << l.message << "\n";
  }
  return s.failed == 0 ? kExitOk : kExitPartial;
}
}  // namespace

CommandRunner addBuildCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("build",
                                 "Build a dataset of coloured submaps from a raw survey (registration, voxel "
                                 "filter, visibility, colour)");
  auto o = std::make_shared<BuildOptions>();
  cmd->add_option("--raw", o->raw, "Raw survey folder (docs/raw-format.md)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "Dataset folder to write")->required();
  cmd->add_flag("--force", o->force, "Replace an existing dataset folder");
  cmd->add_option("--submap-size", o->settings.submapSizeM, "Side of the submap square, metres")
      ->capture_default_str()
      ->check(kFinitePositive);
  cmd->add_option("--voxel", o->settings.voxelM, "Voxel filter leaf, metres")
      ->capture_default_str()
      ->check(kFinitePositive);
  cmd->add_option("--window", o->settings.windowS, "Laser profiles within +- this of the event, seconds")
      ->capture_default_str()
      ->check(kFinitePositive);
  cmd->add_option("--hpr-radius", o->settings.color.hprRadiusFactor,
                  "Hidden point removal radius, as a multiple of the farthest point (<= 0: off)")
      ->capture_default_str()
      ->check(finiteIn(-kHuge, kHuge, "a finite number"));
  cmd->add_option("--levelling", o->levelling, "Colour levelling per image: none, gray-world, stretch")
      ->capture_default_str();
  cmd->add_option("--navigation", o->navigation, "estimated (default) or truth (simulated data; validation only)");
  cmd->add_flag("--no-color", o->noColor, "Skip colourisation");
  cmd->add_option("--jobs", o->settings.jobs, "Loop closures built in parallel (0 = all cores)")->check(kThreads);
  return [o]() { return runBuild(*o); };
}

}  // namespace loopscope::app
