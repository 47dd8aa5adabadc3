// granpile command line: parse arguments, run, and map failures to exit codes.
//   0 static state reached, 2 bad input, 3 step limit before the static state,
//   4 the run was aborted (numerical failure), 130/143 interrupted by SIGINT/SIGTERM.

#include <fmt/format.h>
#include <malloc.h>
#include <omp.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "granpile/core/errors.hpp"
#include "granpile/core/thread_environment.hpp"
#include "granpile/io/checkpoint.hpp"
#include "granpile/linalg/blas_setup.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"
#include "granpile/scenario/scenario_schema.hpp"
#include "output_folder.hpp"
#include "progress.hpp"
#include "python_runner.hpp"

namespace {

constexpr int kExitInput = 2;
constexpr int kExitNotConverged = 3;
constexpr int kExitSimulation = 4;
constexpr int kExitOutput = 5;
constexpr int kExitSignalBase = 128;  // + signal number: 130 for SIGINT, 143 for SIGTERM

std::atomic<int> gSignal{0};
extern "C" void onSignal(int signal) {
  gSignal.store(signal);
}

namespace fs = std::filesystem;
using granpile::InputError;

// The paper's piles run by `granpile reproduce`: scenario file stem = run folder name.
const std::vector<std::string> kPaperRuns = {"linear", "hertz", "polygon"};

// Where and how often a run writes checkpoints.
struct CheckpointPolicy {
  fs::path path;               ///< the checkpoint file
  double everySeconds = -1.0;  ///< wall-clock interval; negative: only when a run is cut short
};

// What the checkpoint of a run that did not end static is good for: an interrupted run continues
// as it is, one at its step limit with a higher limit; any other (aborted, or Newton no longer
// getting closer) would end the same way again.
std::string howToContinue(granpile::RelaxEnding ending, long step, const fs::path& checkpoint,
                          const granpile::RunPlan& plan) {
  using granpile::RelaxEnding;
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

// Relaxes one planned scenario into `out` (continuing from `resume` if given); returns the exit
// status. A run cut short (aborted, or stopped by a signal) writes a checkpoint and its outputs
// so far, marked not converged. The plan's particles go to the simulation (run_scenario.hpp).
int runAndWrite(granpile::RunPlan run, const fs::path& out, const CheckpointPolicy& policy,
                const granpile::RelaxState* resume = nullptr, double progressEvery = -1.0) {
  using namespace granpile;
  const RunPlan plan = withoutParticles(run);  // what the hooks and messages read
  ProgressReporter progress(plan.settings, stderr, progressEvery, resume ? resume->step : 0);
  progress.phase(
      fmt::format("{}: {} law, L = {}, {} particles, dt = {:.3g} s, gamma = {:.3g} 1/s{}",
                  plan.spec.name, nameOf(plan.world.law), plan.pile.bottomCount,
                  run.world.particles.size(), plan.settings.dt, plan.settings.md.globalDamping,
                  resume ? fmt::format(", resuming at step {}", resume->step) : ""));
  const std::uint64_t pile = pileFingerprint(run.world.particles);
  const auto checkpoint = [&](const RelaxState& state) {
    writeCheckpoint(policy.path,
                    {plan.spec.source, plan.spec.text, plan.spec.overrides, state, pile});
  };
  auto lastCheckpoint = std::chrono::steady_clock::now();
  const auto hook = [&](const StateCheck& c, const Simulation& sim) {
    progress.onCheck(c);
    if (gSignal.load() != 0) return false;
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
    return gSignal.load() == 0;
  };
  RunOutcome outcome = runPlan(std::move(run), hook, resume, coarseHook);
  const StateCheck& last = outcome.relax.last;
  int status = 0;
  switch (outcome.relax.ending) {
    case RelaxEnding::Static:
      break;
    case RelaxEnding::StepLimit:
      status = kExitNotConverged;
      break;
    case RelaxEnding::Aborted:
      status = kExitSimulation;
      break;
    case RelaxEnding::Stopped:
      status = kExitSignalBase + gSignal.load();
      outcome.relax.reason =
          fmt::format("interrupted by {} at step {}",
                      gSignal.load() == SIGINT ? "SIGINT" : "SIGTERM", last.step);
      break;
  }
  progress.phase(fmt::format(
      "{} after {} {} ({:.2f} s): KE/PE = {:.2e}, residual = {:.2e}",
      status == 0                   ? "static"
      : status == kExitNotConverged ? "step limit reached, NOT static"
                                    : "run cut short, NOT static",
      last.step, plan.settings.method == RelaxMethod::Newton ? "Newton iterations" : "steps",
      outcome.wallSeconds, last.keOverPe, last.maxResidual));
  if (!outcome.relax.reason.empty()) progress.phase(outcome.relax.reason);
  if (status != 0) {
    checkpoint(outcome.finalState);
    progress.phase(fmt::format("wrote the checkpoint {}: {}", policy.path.string(),
                               howToContinue(outcome.relax.ending, last.step, policy.path, plan)));
  }
  writeRunOutputs(out, outcome);
  progress.phase(fmt::format("wrote {}/{{particles,contacts,rows}}.csv, *.vtu and summary.json",
                             out.string()));
  return status;
}

struct RunOptions {
  std::string scenario;
  std::string resume;
  std::string out;
  std::vector<std::string> overrides;
  std::string checkpoint;
  double checkpointEvery = -1.0;
  double progressEvery = -1.0;  // negative: ProgressReporter's default
  int threads = 0;              // 0: OpenMP's default
  bool force = false;           // replace an earlier run in the output folder
};

// The scenario a resumed run continues: its checkpoint's. `--set` may only raise its step limit,
// which changes nothing of the run so far.
granpile::ScenarioSpec resumedScenario(const granpile::Checkpoint& c,
                                       const std::vector<std::string>& overrides) {
  using granpile::InputError;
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
  granpile::ScenarioSpec spec = granpile::parseScenarioText(c.scenarioText, c.scenarioSource, all);
  if (!overrides.empty() && spec.relax.maxSteps <= c.state.step) {
    throw InputError(fmt::format("--set {}={}: the checkpoint is at step {} already", kChangeable,
                                 spec.relax.maxSteps, c.state.step));
  }
  return spec;
}

int runCommand(const RunOptions& o) {
  using namespace granpile;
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
  const fs::path out = o.out;
  const CheckpointPolicy policy{
      o.checkpoint.empty() ? out / "checkpoint.gpck" : fs::path(o.checkpoint), o.checkpointEvery};
  std::vector<fs::path> inputs = {o.resume.empty() ? fs::path(o.scenario) : fs::path(o.resume)};
  // A resumed run may replace the checkpoint it continues; nothing may replace the scenario.
  if (o.resume.empty()) refuseWritingOnto(policy.path, inputs, "--checkpoint");
  if (!o.checkpoint.empty() &&
      !fs::is_directory(policy.path.parent_path().empty() ? fs::path(".")
                                                          : policy.path.parent_path())) {
    throw InputError(fmt::format("--checkpoint {}: its folder does not exist", o.checkpoint));
  }
  prepareOutputFolder(out, o.force, inputs);
  return runAndWrite(std::move(plan), out, policy, resumed ? &resumed->state : nullptr,
                     o.progressEvery);
}

int reproduceCommand(const fs::path& out, const std::string& scenarioDir) {
  // Plan every run first: a bad scenario stops before anything is written.
  std::vector<granpile::RunPlan> plans;
  for (const auto& name : kPaperRuns) {
    plans.push_back(
        granpile::planRun(granpile::parseScenarioFile(scenarioDir + "/" + name + ".toml")));
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  int worst = 0;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const fs::path dir = out / kPaperRuns[k];
    granpile::prepareOutputFolder(dir, true);  // the paper's runs are made anew each time
    worst = std::max(worst, runAndWrite(std::move(plans[k]), dir, {dir / "checkpoint.gpck"}));
    if (gSignal.load() != 0) return worst;
  }
  fmt::print(stderr, "granpile: drawing the figures and the report\n");
  std::vector<std::string> args = {out.string(), "--runs"};
  args.insert(args.end(), kPaperRuns.begin(), kPaperRuns.end());
  const int plotStatus = granpile::runPythonScript("reproduce_report.py", args);
  if (plotStatus != 0) return plotStatus;
  fmt::print(stderr, "granpile: report in {}\n", (out / "report.html").string());
  return worst;
}

// Process-wide set-up, before anything runs.
void setUpProcess() {
  const std::string threads = granpile::dropInvalidThreadCount();
  if (!threads.empty()) fmt::print(stderr, "granpile: warning: {}\n", threads);
  // Newton's factorisations allocate and free work arrays of megabytes in every iteration: kept
  // in the heap (up to glibc's largest mmap threshold, 32 MiB) rather than mapped and zeroed
  // afresh by the kernel each time.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // One heap for all threads: the halves of a factorisation allocate on their own threads, and
  // memory that one thread's heap freed is then reused by the other's. No thread allocates
  // inside the MD or FIRE steps.
  mallopt(M_ARENA_MAX, 1);
  // So that no BLAS worker thread spins beside granpile's own.
  granpile::setUpBlas();
}

// A number of seconds: CLI11's NonNegativeNumber lets NaN and infinity through.
const CLI::Validator finiteNonNegative(
    [](const std::string& text) {
      double value = 0.0;
      if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value < 0.0) {
        return "must be a finite number of seconds >= 0 (got " + text + ")";
      }
      return std::string();
    },
    "SECONDS >= 0");

CLI::App* addRunCommand(CLI::App& app, RunOptions& options) {
  CLI::App* run = app.add_subcommand("run", "relax a scenario's pile and write its outputs");
  run->add_option("SCENARIO", options.scenario, "scenario file (TOML)");
  run->add_option("--out", options.out, "output folder")->required();
  // One value per --set, so that a --set before the scenario does not take the scenario too.
  run->add_option("--set", options.overrides, "override a scenario key, e.g. --set contact.e=0.5")
      ->allow_extra_args(false);
  run->add_option("--resume", options.resume, "continue the run saved in this checkpoint");
  run->add_flag("--force", options.force,
                "replace an earlier run in the output folder (its files are removed first)");
  run->add_option(
         "--threads", options.threads,
         "OpenMP threads (default: OMP_NUM_THREADS or all cores); results do not depend on it")
      ->check(CLI::Range(1L, granpile::kMaxThreadsPerLevel));
  run->add_option("--checkpoint", options.checkpoint,
                  "checkpoint file (default OUT/checkpoint.gpck)");
  run->add_option("--checkpoint-every", options.checkpointEvery,
                  "write a checkpoint every this many seconds of wall-clock time")
      ->check(finiteNonNegative);
  run->add_option("--progress-every", options.progressEvery,
                  "a progress line at most every this many seconds, 0: at every check (default: "
                  "0.2, redrawn in place, on a terminal; 30 otherwise)")
      ->check(finiteNonNegative);
  run->add_flag_callback(
      "--help-scenario",
      [] {
        fmt::print("Scenario keys (TOML tables [pile], [contact], [gravity], [relax]):\n{}",
                   granpile::scenarioKeysText());
        throw CLI::Success();
      },
      "print every scenario key with its type, unit, range and default, and exit");
  run->add_flag_callback(
      "--help-scenario-markdown",
      [] {
        fmt::print("{}", granpile::scenarioKeysMarkdown());
        throw CLI::Success();
      },
      "the same as a Markdown page (docs/scenario.md)");
  run->footer("Every scenario key: granpile run --help-scenario");
  return run;
}

struct ReproduceOptions {
  std::string out = "results/paper";
  std::string scenarios = GRANPILE_SOURCE_DIR "/scenarios/paper";
};

CLI::App* addReproduceCommand(CLI::App& app, ReproduceOptions& options) {
  CLI::App* reproduce =
      app.add_subcommand("reproduce", "run the paper's piles and draw its figures and a report");
  reproduce->add_option("--out", options.out, "output folder")->capture_default_str();
  reproduce
      ->add_option("--scenarios", options.scenarios,
                   "folder with linear.toml, hertz.toml and polygon.toml")
      ->capture_default_str();
  return reproduce;
}

struct PlotOptions {
  std::string runDir;
  int row = 1;
  std::string field;
  std::string out;
};

CLI::App* addPlotCommand(CLI::App& app, PlotOptions& options) {
  CLI::App* plot = app.add_subcommand("plot", "draw the figures of one run folder");
  plot->add_option("RUN_DIR", options.runDir, "a folder written by 'granpile run'")->required();
  plot->add_option("--row", options.row, "layer of the row profiles")->capture_default_str();
  plot->add_option("--field", options.field, "also draw a stress map of this field")
      ->check(CLI::IsMember({"Szz", "ratio", "phi"}));
  plot->add_option("--out", options.out, "folder for the figures (default: RUN_DIR)");
  return plot;
}

int plotCommand(const PlotOptions& o) {
  std::vector<std::string> args = {o.runDir, "--row", std::to_string(o.row)};
  if (!o.field.empty()) args.insert(args.end(), {"--field", o.field});
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  return granpile::runPythonScript("plot_run.py", args);
}

}  // namespace

int main(int argc, char** argv) {
  setUpProcess();
  CLI::App app{"granpile: static granular piles in 2D by discrete-element simulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", GRANPILE_VERSION);
  RunOptions runOptions;
  ReproduceOptions reproduceOptions;
  PlotOptions plotOptions;
  const CLI::App* run = addRunCommand(app, runOptions);
  const CLI::App* reproduce = addReproduceCommand(app, reproduceOptions);
  addPlotCommand(app, plotOptions);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitInput;
  }

  try {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    if (*run) return runCommand(runOptions);
    if (*reproduce) return reproduceCommand(reproduceOptions.out, reproduceOptions.scenarios);
    return plotCommand(plotOptions);
  } catch (const InputError& e) {
    fmt::print(stderr, "granpile: error: {}\n", granpile::printable(e.what()));
    return kExitInput;
  } catch (const granpile::SimulationError& e) {
    fmt::print(stderr, "granpile: simulation failed: {}\n", granpile::printable(e.what()));
    return kExitSimulation;
  } catch (const granpile::OutputError& e) {
    fmt::print(stderr, "granpile: error: {}\n", granpile::printable(e.what()));
    return kExitOutput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "granpile: error: {}\n", granpile::printable(e.what()));
    return 1;
  }
}
