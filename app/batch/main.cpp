// loopscope-batch: the headless command line of loopscope.
#include <iostream>
#include <map>

#include "Commands.hpp"
#include "loopscope/core/base/Version.hpp"

int main(int argc, char** argv) {
  using namespace loopscope;
  try {
    CLI::App app{
        "loopscope-batch: headless loop-closure evaluation for subsea point-cloud submaps.\n"
        "Exit codes: 0 ok, 1 bad input, 2 bad command line, 3 some items failed, "
        "130 interrupted."};
    app.require_subcommand(1);
    app.set_version_flag("--version", [] {
      std::string text = "loopscope-batch " + core::version();
      for (const auto& [name, ver] : core::libraryVersions()) text += "\n  " + name + " " + ver;
      return text;
    });
    std::map<CLI::App*, app::CommandRunner> runners;
    auto add = [&](const char* name, app::CommandRunner runner) {
      runners[app.get_subcommand(name)] = std::move(runner);
    };
    add("info", app::addInfoCommand(app));
    add("simulate", app::addSimulateCommand(app));
    add("build", app::addBuildCommand(app));
    add("dataset", app::addDatasetCommand(app));
    add("align", app::addAlignCommand(app));
    add("match", app::addMatchCommand(app));
    add("coarse", app::addCoarseCommand(app));
    add("study", app::addStudyCommand(app));
    add("merge", app::addMergeCommand(app));
    add("report", app::addReportCommand(app));
    add("status", app::addStatusCommand(app));
    add("verdicts", app::addVerdictsCommand(app));
    add("export-graph", app::addExportGraphCommand(app));
    add("optimise", app::addOptimiseCommand(app));
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      const int rc = app.exit(e);
      return rc == 0 ? app::kExitOk : app::kExitUsage;
    }
    for (auto* sub : app.get_subcommands()) {
      auto it = runners.find(sub);
      if (it != runners.end()) return it->second();
    }
    return app::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "loopscope-batch: error: " << e.what() << "\n";
    return app::kExitInputError;
  } catch (...) {
    std::cerr << "loopscope-batch: unexpected error\n";
    return app::kExitInputError;
  }
}
