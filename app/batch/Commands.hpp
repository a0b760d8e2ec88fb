#pragma once
// Subcommands of loopscope-batch: each registers its options on the CLI11 app and returns
// the exit code when run.
#include <CLI/CLI.hpp>
#include <functional>

namespace loopscope::app {

/// Exit codes shared by every subcommand (documented in `loopscope-batch --help`).
enum ExitCode : int {
  kExitOk = 0,
  kExitInputError = 1,   ///< a file or value the user gave is wrong
  kExitUsage = 2,        ///< bad command line
  kExitPartial = 3,      ///< finished, but some items failed (they are listed)
  kExitCancelled = 130,  ///< interrupted
};

using CommandRunner = std::function<int()>;

CommandRunner addInfoCommand(CLI::App& app);
CommandRunner addSimulateCommand(CLI::App& app);
CommandRunner addBuildCommand(CLI::App& app);
CommandRunner addAlignCommand(CLI::App& app);
CommandRunner addCoarseCommand(CLI::App& app);
CommandRunner addMatchCommand(CLI::App& app);
CommandRunner addStudyCommand(CLI::App& app);
CommandRunner addMergeCommand(CLI::App& app);
CommandRunner addReportCommand(CLI::App& app);
CommandRunner addStatusCommand(CLI::App& app);
CommandRunner addDatasetCommand(CLI::App& app);
CommandRunner addVerdictsCommand(CLI::App& app);
CommandRunner addExportGraphCommand(CLI::App& app);
CommandRunner addOptimiseCommand(CLI::App& app);

}  // namespace loopscope::app
