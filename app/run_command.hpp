#pragma once
/// `granpile run` and `granpile reproduce`: plan scenarios, relax them into their run folders,
/// and map how each run ended to an exit status (exit_status.hpp).

#include <filesystem>
#include <string>
#include <vector>

#include "granpile/scenario/run_plan.hpp"

namespace granpile {

/// The options of `granpile run`.
struct RunOptions {
  std::string scenario;
  std::string resume;
  std::string out;
  std::vector<std::string> overrides;
  std::string checkpoint;
  double checkpointEvery = -1.0;
  double progressEvery = -1.0;  ///< negative: ProgressReporter's default
  int threads = 0;              ///< 0: OpenMP's default
  bool force = false;           ///< replace an earlier run in the output folder
};

/// Runs one scenario (or resumes a checkpoint) into `o.out`; returns the exit status.
int runCommand(const RunOptions& o);

/// Runs a planned scenario into `dir`, made anew (a reproduction's runs); returns the exit
/// status.
int runAnew(RunPlan plan, const std::filesystem::path& dir);

/// Runs the paper's piles (`scenarioDir`'s linear, hertz and polygon scenarios) and the
/// frictional piles (every scenario of `frictionDir`, none where it is empty) into `out` and
/// draws their figures and report; returns the worst exit status.
int reproduceCommand(const std::filesystem::path& out, const std::string& scenarioDir,
                     const std::string& frictionDir);

}  // namespace granpile
