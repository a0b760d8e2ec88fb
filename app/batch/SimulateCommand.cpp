// `loopscope-batch simulate --preset NAME --seed N --out DIR [--force]`
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "Interrupt.hpp"
#include "Validators.hpp"
#include "loopscope/core/sim/SurveySimulator.hpp"

namespace loopscope::app {
namespace fs = std::filesystem;

namespace {
struct SimulateOptions {
  std::string preset = "demo";
  std::uint64_t seed = 1;
  std::string out;
  bool force = false;
  std::string pictures;
  std::vector<std::string> sets;  ///< NAME=VALUE
};

/// Top-down pictures of each site's scene, for documentation and a first look.
int writePictures(const core::sim::SimulationSettings& settings, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  for (const auto& plan : settings.sites) {
    const auto mesh = core::sim::generateSite(plan.site);
    const core::sim::RayCaster caster(mesh);
    const double half = 0.5 * plan.pattern.lineLengthM + plan.pattern.runInM;
    const auto img =
        core::sim::renderTopDown(caster, plan.site.center.cast<double>(), half, 800, plan.site.seabedZ + 20.0);
    std::string name = core::sim::sectionName(plan.site.kind);
    std::replace(name.begin(), name.end(), ' ', '_');
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    const std::string path = (fs::path(dir) / ("scene_" + name + ".png")).string();
    const auto st = core::writePng(path, img);
    if (!st) {
      std::cerr << "error: " << st.message() << "\n";
      return kExitInputError;
    }
    std::cout << "wrote " << path << "\n";
  }
  return kExitOk;
}

int runSimulate(const SimulateOptions& o) {
  auto settings = core::sim::presetSettings(o.preset, o.seed);
  if (!settings) {
    std::cerr << "error: " << settings.status().message() << "\n";
    return kExitInputError;
  }
  for (const auto& set : o.sets) {
    const auto eq = set.find('=');
    double value = 0.0;
    std::size_t used = 0;
    try {
      if (eq != std::string::npos) value = std::stod(set.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (eq == std::string::npos || used == 0 || used != set.size() - eq - 1) {
      std::cerr << "error: --set '" << set << "': expected NAME=NUMBER, e.g. laser.pointsPerLine=2048\n";
      return kExitUsage;
    }
    if (auto st = core::sim::setSimulationParameter(*settings, set.substr(0, eq), value); !st) {
      std::cerr << "error: --set: " << st.message() << "\n";
      return kExitUsage;
    }
  }
  if (auto st = core::sim::validate(*settings); !st) {
    std::cerr << "error: " << st.message() << "\n";
    return kExitUsage;
  }
  std::error_code ec;
  const bool occupied = fs::exists(o.out, ec) && !(fs::is_directory(o.out, ec) && fs::is_empty(o.out, ec));
  if (occupied && !o.force) {
    std::cerr << "error: " << o.out << ": exists and is not empty (use --force to replace it)\n";
    return kExitInputError;
  }
  // Write beside the target, then swap: an existing survey is replaced only by a complete one.
  const std::string target = occupied ? o.out + ".new" : o.out;
  fs::remove_all(target + ".partial", ec);
  if (occupied) fs::remove_all(target, ec);
  const fs::path parent = fs::absolute(o.out).parent_path();
  if (!fs::exists(parent, ec)) fs::create_directories(parent, ec);
  if (ec || ::access(parent.c_str(), W_OK) != 0) {
    std::cerr << "error: " << parent.string() << ": output folder is not writable\n";
    return kExitInputError;
  }
  const auto cancel = installInterruptHandler();
  auto result = core::sim::simulateSurvey(*settings, target, terminalProgress("simulate"), cancel);
  if (!result) {
    std::cerr << "\nerror: " << result.status().message() << "\n";
    return result.status().code() == core::ErrorCode::Cancelled ? kExitCancelled : kExitInputError;
  }
  if (occupied) {
    fs::remove_all(o.out, ec);
    fs::rename(target, o.out, ec);
    if (ec) {
      std::cerr << "error: cannot replace " << o.out << " (" << ec.message() << "); the new survey is in " << target
                << "\n";
      return kExitInputError;
    }
  }
  if (!o.pictures.empty()) {
    const int rc = writePictures(*settings, o.pictures);
    if (rc != kExitOk) return rc;
  }
  const auto& s = *result;
  std::cout << "wrote raw survey " << o.out << " (preset " << o.preset << ", seed " << o.seed << ") in " << std::fixed
            << std::setprecision(1) << s.seconds << " s\n"
            << "  laser lines " << s.laserLines << ", camera images " << s.images << ", loop closures " << s.loopEvents
            << "\n";
  for (const auto& d : s.dives) {
    std::cout << "  " << std::left << std::setw(12) << d.section << std::right << std::setprecision(0) << " distance "
              << std::setw(5) << d.distanceM << " m, nav drift " << std::setprecision(2) << d.finalErrorM << " m ("
              << std::setprecision(3) << d.driftPercent << " % of distance), revisits " << d.candidates << ", kept";
    for (const auto& [cat, n] : d.kept) std::cout << " " << core::toString(cat) << "=" << n;
    std::cout << "\n";
  }
  for (const auto& w : s.warnings) std::cout << "  warning: " << w << "\n";
  return kExitOk;
}
}  // namespace

CommandRunner addSimulateCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate",
                                 "Simulate a subsea survey: raw laser, navigation and camera data with ground truth");
  auto o = std::make_shared<SimulateOptions>();
  cmd->add_option("--preset", o->preset,
                  "demo (about 12 loop closures), paper (118, the field study's mix) or tiny; the latest simulator "
                  "version (v3: the paper's laser, 1 cm relief, GNSS-aided navigation) unless NAME-v1 / NAME-v2 "
                  "asks for an earlier one (docs/study.md)")
      ->capture_default_str();
  cmd->add_option("--set", o->sets,
                  "Change one simulation parameter, NAME=VALUE: laser.pointsPerLine, laser.lineRateHz, "
                  "laser.fanAngleDeg, laser.rangeNoiseM, laser.rangeNoisePerM, vehicle.speedMps, vehicle.altitudeM, "
                  "roughness.rmsM, roughness.wavelengthM, roughness.octaves, laserWindowS, navigation.gnssSigmaM, "
                  "navigation.gnssAidingTauS");
  cmd->add_option("--seed", o->seed, "Random seed; the same seed gives byte-identical output")
      ->capture_default_str()
      ->check(kSeed);
  cmd->add_option("--out", o->out, "Output folder for the raw survey")->required();
  cmd->add_flag("--force", o->force, "Replace an existing non-empty output folder");
  cmd->add_option("--pictures", o->pictures, "Also write a top-down picture of each site's scene into this folder");
  return [o]() { return runSimulate(*o); };
}

}  // namespace loopscope::app
