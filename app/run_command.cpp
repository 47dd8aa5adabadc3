#include "run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <optional>
#include <string_view>

#include "exit_status.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/io/checkpoint.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"
#include "output_folder.hpp"
#include "progress.hpp"
#include "python_runner.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

// The paper's piles run by `granpile reproduce`: scenario file stem = run folder name.
const std::vector<std::string> kPaperRuns = {"linear", "hertz", "polygon"};

// Where and how often a run writes checkpoints.
struct CheckpointPolicy {
  fs::path file;               ///< the checkpoint file; empty: checkpoint.gpck in the run folder
  double everySeconds = -1.0;  ///< wall-clock interval; negative: only when a run is cut short
};

// What the checkpoint of a run that did not end static is good for: an interrupted run continues
// as it is, one at its step limit with a higher limit; any other (aborted, or Newton no longer
// getting closer) would end the same way again.
std::string howToContinue(RelaxEnding ending, long step, const fs::path& checkpoint,
                          const RunPlan& plan) {
  if (ending == RelaxEnding::Stopped) {
    return fmt::format("continue with 'granpile run --resume {} --out DIR'", checkpoint.string());
  }
  if (ending == RelaxEnding::StepLimit && step >= plan.settings.maxSteps) {
    return fmt::format(
        "continue with 'granpile run --resume {} --set relax.max_steps={} --out DIR'",
        checkpoint.string(), 2 * plan.settings.maxSteps);
  }
  return "the state where the run ended, to inspect; resumed, it would end the same way: change "
         "the scenario as the reason says and run it anew";
}

// Relaxes one planned scenario into `folder` (continuing from `resume` if given) and commits it;
// returns the exit status. A run that does not end static writes a checkpoint and its outputs so
// far, marked not converged. The plan's particles go to the simulation (run_scenario.hpp).
int runAndWrite(RunPlan run, OutputFolder& folder, const CheckpointPolicy& policy,
                const RelaxState* resume = nullptr, double progressEvery = -1.0) {
  const RunPlan plan = withoutParticles(run);  // what the hooks and messages read
  ProgressReporter progress(plan.settings, stderr, progressEvery, resume ? resume->step : 0);
  progress.phase(fmt::format(
      "{}: {} law, {}, {} particles, dt = {:.3g} s, gamma = {:.3g} 1/s{}", plan.spec.name,
      nameOf(plan.world.law),
      plan.spec.pile.builder == PileBuilder::File ? "grains of " + plan.spec.pile.file
                                                  : fmt::format("L = {}", plan.pile.bottomCount),
      run.world.particles.size(), plan.settings.dt, plan.settings.md.globalDamping,
      resume ? fmt::format(", resuming at step {}", resume->step) : ""));
  progress.phase(fmt::format("writing into {}, moved to {} when the run ends",
                             folder.staging().string(), folder.path().string()));
  const std::uint64_t pile = pileFingerprint(run.world.particles);
  const fs::path checkpointFile =
      policy.file.empty() ? folder.staging() / "checkpoint.gpck" : policy.file;
  const auto checkpoint = [&](const RelaxState& state) {
    writeCheckpoint(checkpointFile,
                    {plan.spec.source, plan.spec.text, plan.spec.overrides, state, pile});
  };
  auto lastCheckpoint = std::chrono::steady_clock::now();
  const auto hook = [&](const StateCheck& c, const Simulation& sim) {
    progress.onCheck(c);
    if (stopSignal() != 0) return false;
    const auto now = std::chrono::steady_clock::now();
    if (policy.everySeconds >= 0.0 &&
        std::chrono::duration<double>(now - lastCheckpoint).count() >= policy.everySeconds) {
      checkpoint(sim.state());
      lastCheckpoint = now;
    }
    return true;
  };
  int coarsePile = 0;
  const auto coarseHook = [&](int bottomCount, const StateCheck& c) {
    if (bottomCount != coarsePile) {
      progress.phase(fmt::format("Newton's start: the static pile with L = {}", bottomCount));
      coarsePile = bottomCount;
    }
    progress.onCheck(c, bottomCount);
    return stopSignal() == 0;
  };
  RunOutcome outcome = runPlan(std::move(run), hook, resume, coarseHook);
  const StateCheck& last = outcome.relax.last;
  int status = 0;
  switch (outcome.relax.ending) {
    case RelaxEnding::Static:
    case RelaxEnding::TimeLimit:
      break;
    case RelaxEnding::StepLimit:
      status = kExitNotConverged;
      break;
    case RelaxEnding::Aborted:
      status = kExitSimulation;
      break;
    case RelaxEnding::Stopped:
      status = kExitSignalBase + stopSignal();
      outcome.relax.reason = fmt::format("interrupted by {} at step {}",
                                         stopSignal() == SIGINT ? "SIGINT" : "SIGTERM", last.step);
      break;
  }
  const bool timed = outcome.relax.ending == RelaxEnding::TimeLimit;
  progress.phase(fmt::format(
      "{} after {} {} ({:.2f} s): KE/PE = {:.2e}, residual = {:.2e}",
      timed                         ? "ran to relax.max_time"
      : status == 0                 ? "static"
      : status == kExitNotConverged ? "step limit reached, NOT static"
                                    : "run cut short, NOT static",
      last.step, plan.settings.method == RelaxMethod::Newton ? "Newton iterations" : "steps",
      outcome.wallSeconds, last.keOverPe, last.maxResidual));
  if (!outcome.relax.reason.empty()) progress.phase(outcome.relax.reason);
  if (outcome.relax.minimumVerified == false) {
    progress.phase(
        "the static state is NOT a minimum of the energy: its Hessian is not positive definite "
        "(a saddle; relax.method = \"newton\" leaves it for a minimum)");
  }
  if (status != 0) {
    checkpoint(outcome.finalState);
    const fs::path shown =
        policy.file.empty() ? folder.path() / "checkpoint.gpck" : policy.file;  // once committed
    progress.phase(fmt::format("wrote the checkpoint {}: {}", shown.string(),
                               howToContinue(outcome.relax.ending, last.step, shown, plan)));
  }
  writeRunOutputs(folder.staging(), outcome);
  folder.commit();
  progress.phase(fmt::format("wrote {}/{{particles,contacts,rows{}}}.csv, *.vtu{} and summary.json",
                             folder.path().string(), plan.spec.fields.width ? ",fields" : "",
                             plan.spec.fields.width ? ", fields.vti" : ""));
  return status;
}

// An explicit --checkpoint FILE: a regular file or none yet (writing it renames a new file onto
// it, which would replace a device or a folder's link), in a folder that exists, outside the run
// folder (which is replaced whole), and never the scenario; a resumed run may replace the
// checkpoint it continues.
void checkCheckpointFile(const fs::path& file, const fs::path& out,
                         const std::vector<fs::path>& inputs, bool fresh) {
  if (fresh) refuseWritingOnto(file, inputs, "--checkpoint");
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(file, ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    throw InputError(fmt::format(
        "--checkpoint {}: exists and is not a regular file; give a file's path", file.string()));
  }
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (!fs::is_directory(folder, ec)) {
    throw InputError(fmt::format("--checkpoint {}: its folder does not exist", file.string()));
  }
  if (fs::equivalent(folder, out, ec)) {
    throw InputError(fmt::format(
        "--checkpoint {}: is in the output folder, which a run replaces whole: leave "
        "--checkpoint out to keep it there as checkpoint.gpck, or give a file elsewhere",
        file.string()));
  }
}

// The scenario a resumed run continues: its checkpoint's. `--set` may only raise its step limit,
// which changes nothing of the run so far.
ScenarioSpec resumedScenario(const Checkpoint& c, const std::vector<std::string>& overrides) {
  constexpr std::string_view kChangeable = "relax.max_steps";
  for (const std::string& o : overrides) {
    std::string key = o.substr(0, o.find('='));
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    if (key != kChangeable) {
      throw InputError(
          fmt::format("--set {}: a resumed run continues its checkpoint's scenario; "
                      "only {} may be changed",
                      o, kChangeable));
    }
  }
  std::vector<std::string> all = c.overrides;
  all.insert(all.end(), overrides.begin(), overrides.end());
  ScenarioSpec spec = parseScenarioText(c.scenarioText, c.scenarioSource, all);
  if (!overrides.empty() && spec.relax.maxSteps <= c.state.step) {
    throw InputError(fmt::format("--set {}={}: the checkpoint is at step {} already", kChangeable,
                                 spec.relax.maxSteps, c.state.step));
  }
  return spec;
}

}  // namespace

int runCommand(const RunOptions& o) {
  if (o.scenario.empty() == o.resume.empty()) {
    throw InputError("give either a SCENARIO file or --resume CHECKPOINT");
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  std::optional<Checkpoint> resumed;
  if (!o.resume.empty()) resumed = readCheckpoint(o.resume);
  RunPlan plan = planRun(resumed ? resumedScenario(*resumed, o.overrides)
                                 : parseScenarioFile(o.scenario, o.overrides));
  if (resumed && resumed->pile != 0 && resumed->pile != pileFingerprint(plan.world.particles)) {
    throw InputError(fmt::format(
        "{}: the checkpoint's state does not belong to the pile its scenario plans (the scenario "
        "in it was changed after the state was saved)",
        o.resume));
  }
  const CheckpointPolicy policy{o.checkpoint, o.checkpointEvery};
  std::vector<fs::path> inputs = {o.resume.empty() ? fs::path(o.scenario) : fs::path(o.resume)};
  if (!o.checkpoint.empty()) checkCheckpointFile(policy.file, o.out, inputs, o.resume.empty());
  OutputFolder folder(o.out, o.force, inputs);
  return runAndWrite(std::move(plan), folder, policy, resumed ? &resumed->state : nullptr,
                     o.progressEvery);
}

int runAnew(RunPlan plan, const fs::path& dir) {
  OutputFolder folder(dir, true);
  return runAndWrite(std::move(plan), folder, {});
}

// The frictional piles of `dir`: every scenario file in it, by name; none for an empty `dir`.
std::vector<fs::path> frictionScenarios(const std::string& dir) {
  std::vector<fs::path> files;
  if (dir.empty()) return files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  if (ec || files.empty()) {
    throw InputError(fmt::format("{}: no frictional pile scenarios (*.toml) to read{}", dir,
                                 ec ? ": " + ec.message() : ""));
  }
  std::sort(files.begin(), files.end());
  return files;
}

int reproduceCommand(const fs::path& out, const std::string& scenarioDir,
                     const std::string& frictionDir) {
  // Plan every run first: a bad scenario stops before anything is written.
  std::vector<RunPlan> plans;
  std::vector<std::string> names(kPaperRuns.begin(), kPaperRuns.end());
  for (const auto& name : kPaperRuns) {
    plans.push_back(planRun(parseScenarioFile(scenarioDir + "/" + name + ".toml")));
  }
  std::vector<std::string> frictional;
  for (const fs::path& file : frictionScenarios(frictionDir)) {
    plans.push_back(planRun(parseScenarioFile(file.string())));
    frictional.push_back("friction/" + file.stem().string());
    names.push_back(frictional.back());
  }
  std::error_code ec;
  fs::create_directories(out / "friction", ec);
  int worst = 0;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    worst = std::max(worst, runAnew(std::move(plans[k]), out / names[k]));
    if (stopSignal() != 0) return worst;
  }
  fmt::print(stderr, "granpile: drawing the figures and the report\n");
  std::vector<std::string> args = {out.string(), "--runs"};
  args.insert(args.end(), kPaperRuns.begin(), kPaperRuns.end());
  if (!frictional.empty()) {
    args.emplace_back("--friction");
    args.insert(args.end(), frictional.begin(), frictional.end());
  }
  const int plotStatus = runPythonScript("reproduce_report.py", args);
  if (plotStatus != 0) return plotStatus;
  fmt::print(stderr, "granpile: report in {}\n", (out / "report.html").string());
  return worst;
}

}  // namespace granpile
