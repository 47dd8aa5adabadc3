// granpile command line: parse arguments, run the subcommand, and map failures to exit codes
// (exit_status.hpp).

#include <fmt/format.h>
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "ensemble_command.hpp"
#include "exit_status.hpp"
#include "fields_command.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/core/thread_environment.hpp"
#include "granpile/linalg/blas_setup.hpp"
#include "granpile/scenario/scenario_schema.hpp"
#include "progress.hpp"
#include "python_runner.hpp"
#include "reproduce_disorder.hpp"
#include "run_command.hpp"

namespace {

using namespace granpile;

// Process-wide set-up, before anything runs.
void setUpProcess() {
  const std::string threads = dropInvalidThreadCount();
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
  setUpBlas();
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
                "replace an earlier run in the output folder (whole, when the new run ends)");
  run->add_option(
         "--threads", options.threads,
         "OpenMP threads (default: OMP_NUM_THREADS or all cores); results do not depend on it")
      ->check(CLI::Range(1L, kMaxThreadsPerLevel));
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
        fmt::print(
            "Scenario keys (TOML tables [pile], [contact], [gravity], [relax], [disorder]):\n{}",
            scenarioKeysText());
        throw CLI::Success();
      },
      "print every scenario key with its type, unit, range and default, and exit");
  run->add_flag_callback(
      "--help-scenario-markdown",
      [] {
        fmt::print("{}", scenarioKeysMarkdown());
        throw CLI::Success();
      },
      "the same as a Markdown page (docs/scenario.md)");
  run->footer("Every scenario key: granpile run --help-scenario");
  return run;
}

CLI::App* addEnsembleCommand(CLI::App& app, EnsembleOptions& options) {
  CLI::App* ensemble = app.add_subcommand(
      "ensemble", "run realisations of a disordered pile (seeds S, S+1, ...) and average them");
  ensemble->add_option("SCENARIO", options.scenario, "scenario file (TOML)");
  ensemble->add_option("--realisations", options.realisations, "how many realisations")
      ->check(CLI::Range(1L, 1000000L));
  ensemble->add_option("--merge", options.merge,
                       "instead of running: combine these run folders of single realisations "
                       "(granpile run --set disorder.seed=k)");
  ensemble->add_option("--out", options.out, "output folder")->required();
  ensemble->add_option("--seed", options.seed, "the first realisation's disorder.seed")
      ->capture_default_str()
      ->check(CLI::Range(0L, 9007199254740992L));
  ensemble->add_option("--set", options.overrides, "override a scenario key")
      ->allow_extra_args(false);
  ensemble
      ->add_option("--keep", options.keep,
                   "what each realisation keeps: rows (rows.csv and summary.json) or all (every "
                   "output of a run)")
      ->check(CLI::IsMember({"rows", "all"}))
      ->capture_default_str();
  ensemble->add_option("--threads", options.threads, "realisations run at once (default: cores)")
      ->check(CLI::Range(1L, kMaxThreadsPerLevel));
  ensemble->add_flag("--force", options.force, "replace an earlier run in the output folder");
  return ensemble;
}

struct ReproduceOptions {
  std::string out;        ///< default: results/paper, or results/disorder
  std::string scenarios;  ///< default: the shipped scenarios/paper, or scenarios/disorder
  std::string friction;   ///< default: the shipped scenarios/friction
  bool disorder = false;
  long realisations = 40;
};

CLI::App* addReproduceCommand(CLI::App& app, ReproduceOptions& options) {
  CLI::App* reproduce =
      app.add_subcommand("reproduce", "run the paper's piles and draw its figures and a report");
  reproduce->add_option("--out", options.out,
                        "output folder (default results/paper, with --disorder results/disorder)");
  reproduce->add_option("--scenarios", options.scenarios,
                        "folder with linear.toml, hertz.toml and polygon.toml (with --disorder: "
                        "linear.toml and hertz.toml; default: the shipped scenarios/paper or "
                        "scenarios/disorder)");
  reproduce->add_option("--friction-scenarios", options.friction,
                        "folder with the frictional piles compared with linear.toml's, every "
                        "*.toml in it (default: the shipped scenarios/friction; \"none\": no "
                        "friction section)");
  reproduce->add_flag("--disorder", options.disorder,
                      "Luding's disorder and vacancy set-up instead of the paper's piles");
  reproduce
      ->add_option("--realisations", options.realisations,
                   "with --disorder: realisations per ensemble")
      ->check(CLI::Range(1L, 100000L))
      ->capture_default_str();
  return reproduce;
}

struct PlotOptions {
  std::string runDir;
  int row = 1;
  std::string field;
  std::string out;
  std::string reference;
};

CLI::App* addPlotCommand(CLI::App& app, PlotOptions& options) {
  CLI::App* plot = app.add_subcommand("plot", "draw the figures of one run folder");
  plot->add_option("RUN_DIR", options.runDir,
                   "a folder written by 'granpile run' or 'granpile ensemble'")
      ->required();
  plot->add_option("--row", options.row, "layer of the row profiles")->capture_default_str();
  plot->add_option("--field", options.field, "also draw a stress map of this field")
      ->check(CLI::IsMember({"Szz", "ratio", "phi"}));
  plot->add_option("--out", options.out, "folder for the figures (default: RUN_DIR)");
  plot->add_option("--reference", options.reference,
                   "an ensemble's figures: a run folder whose row profile to draw beside them");
  return plot;
}

CLI::App* addFieldsCommand(CLI::App& app, FieldsOptions& options) {
  CLI::App* fields = app.add_subcommand(
      "fields", "coarse-grained continuum fields of a run folder: fields.csv, fields.vti, figures");
  fields->add_option("RUN_DIR", options.runDir, "a folder written by 'granpile run'")->required();
  fields->add_option("--width", options.width, "the kernel's width w, in units of d0")
      ->capture_default_str();
  fields->add_option("--grid", options.grid, "the grid spacing, in units of d0")
      ->capture_default_str();
  fields->add_option("--kernel", options.kernel, "gauss, lucy or heaviside (docs/physics.md)")
      ->check(CLI::IsMember({"gauss", "lucy", "heaviside"}))
      ->capture_default_str();
  fields->add_option("--out", options.out, "folder for the fields and figures (default: RUN_DIR)");
  return fields;
}

int plotCommand(const PlotOptions& o) {
  std::vector<std::string> args = {o.runDir, "--row", std::to_string(o.row)};
  if (!o.field.empty()) args.insert(args.end(), {"--field", o.field});
  if (!o.out.empty()) args.insert(args.end(), {"--out", o.out});
  if (!o.reference.empty()) args.insert(args.end(), {"--reference", o.reference});
  return runPythonScript("plot_run.py", args);
}

}  // namespace

int runReproduce(const ReproduceOptions& o) {
  const std::string set = o.disorder ? "disorder" : "paper";
  const std::string out = o.out.empty() ? "results/" + set : o.out;
  const std::string scenarios =
      o.scenarios.empty() ? std::string(GRANPILE_SOURCE_DIR) + "/scenarios/" + set : o.scenarios;
  if (o.disorder) return reproduceDisorderCommand(out, scenarios, o.realisations);
  const std::string friction =
      o.friction.empty() ? std::string(GRANPILE_SOURCE_DIR) + "/scenarios/friction" : o.friction;
  return reproduceCommand(out, scenarios, friction == "none" ? "" : friction);
}

int main(int argc, char** argv) {
  setUpProcess();
  CLI::App app{"granpile: static granular piles in 2D by discrete-element simulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", GRANPILE_VERSION);
  RunOptions runOptions;
  ReproduceOptions reproduceOptions;
  PlotOptions plotOptions;
  FieldsOptions fieldsOptions;
  EnsembleOptions ensembleOptions;
  const CLI::App* run = addRunCommand(app, runOptions);
  const CLI::App* reproduce = addReproduceCommand(app, reproduceOptions);
  addPlotCommand(app, plotOptions);
  const CLI::App* fields = addFieldsCommand(app, fieldsOptions);
  const CLI::App* ensemble = addEnsembleCommand(app, ensembleOptions);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitInput;
  }

  try {
    catchStopSignals();
    if (*run) return runCommand(runOptions);
    if (*ensemble) return ensembleCommand(ensembleOptions);
    if (*reproduce) return runReproduce(reproduceOptions);
    if (*fields) return fieldsCommand(fieldsOptions);
    return plotCommand(plotOptions);
  } catch (const InputError& e) {
    fmt::print(stderr, "granpile: error: {}\n", printable(e.what()));
    return kExitInput;
  } catch (const OutputError& e) {
    fmt::print(stderr, "granpile: error: {}\n", printable(e.what()));
    return kExitOutput;
  } catch (const std::filesystem::filesystem_error& e) {  // a folder that cannot be read or changed
    fmt::print(stderr, "granpile: error: {}\n", printable(e.what()));
    return kExitOutput;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "granpile: error: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "granpile: internal error: {}\n", printable(e.what()));
    return kExitInternal;
  }
}
