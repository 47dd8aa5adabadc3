#include "ensemble_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "exit_status.hpp"
#include "granpile/analysis/ensemble_profile.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/io/atomic_file.hpp"
#include "granpile/io/csv_tables.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"
#include "granpile/scenario/scenario_schema.hpp"
#include "output_folder.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

// What the ensemble keeps of one realisation.
struct Realisation {
  long seed = 0;
  RelaxEnding ending = RelaxEnding::Aborted;
  std::string reason;  // why it did not end static
  ParticleStore particles;
  PileAnalysis analysis;
};

ScenarioSpec withSeed(const EnsembleOptions& o, long seed) {
  std::vector<std::string> overrides = o.overrides;
  overrides.push_back(fmt::format("disorder.seed={}", seed));
  return parseScenarioFile(o.scenario, overrides);
}

// Runs and writes one realisation; never throws (it runs on an OpenMP thread).
Realisation runRealisation(const EnsembleOptions& o, long seed, const fs::path& dir) {
  Realisation r;
  r.seed = seed;
  try {
    RunOutcome out = runPlan(planRun(withSeed(o, seed)), [](const StateCheck&, const Simulation&) {
      return stopSignal() == 0;
    });
    fs::create_directory(dir);
    writeRunOutputs(dir, out, o.keepAll ? RunFiles::All : RunFiles::RowsAndSummary);
    r.ending = out.relax.ending;
    r.reason = out.relax.reason;
    r.particles = std::move(out.particles);
    r.analysis = std::move(out.analysis);
  } catch (const std::exception& e) {
    r.reason = e.what();
  }
  return r;
}

int statusOf(const std::vector<Realisation>& runs) {
  int status = 0;
  for (const Realisation& r : runs) {
    const int s = r.ending == RelaxEnding::Static      ? 0
                  : r.ending == RelaxEnding::StepLimit ? kExitNotConverged
                  : r.ending == RelaxEnding::Stopped   ? kExitSignalBase + stopSignal()
                                                       : kExitSimulation;
    status = std::max(status, s);
  }
  return status;
}

nlohmann::json ensembleSummary(const EnsembleOptions& o, const std::vector<Realisation>& runs,
                               const ScenarioSpec& spec, double seconds) {
  nlohmann::json failed = nlohmann::json::array();
  nlohmann::json seeds = nlohmann::json::array();
  long converged = 0;
  for (const Realisation& r : runs) {
    seeds.push_back(r.seed);
    if (r.ending == RelaxEnding::Static) {
      ++converged;
    } else {
      failed.push_back({{"seed", r.seed}, {"reason", r.reason}});
    }
  }
  return {{"version", GRANPILE_VERSION},
          {"realisations_asked", o.realisations},
          {"converged", converged},
          {"failed", failed},
          {"seeds", seeds},
          {"wall_seconds", seconds},
          {"threads", omp_get_max_threads()},
          {"scenario", scenarioJson(spec)}};
}

}  // namespace

int ensembleCommand(const EnsembleOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  // The first realisation's plan checks the scenario before anything is written.
  const ScenarioSpec first = withSeed(o, o.seed);
  resolveRun(first);
  OutputFolder folder(o.out, o.force, {o.scenario});
  fmt::print(stderr, "granpile: {} realisations of {} (seeds {} to {}) on {} threads into {}\n",
             o.realisations, first.name, o.seed, o.seed + o.realisations - 1, omp_get_max_threads(),
             folder.path().string());
  const auto start = std::chrono::steady_clock::now();
  std::vector<Realisation> runs(static_cast<std::size_t>(o.realisations));
  std::atomic<long> done{0};
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // each realisation on one thread
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < o.realisations; ++k) {
    const long seed = o.seed + k;
    runs[static_cast<std::size_t>(k)] =
        runRealisation(o, seed, folder.staging() / fmt::format("realisation-{}", seed));
    const long now = ++done;
#pragma omp critical(ensemble_progress)
    fmt::print(
        stderr, "granpile:   {}/{} done (seed {}{})\n", now, o.realisations, seed,
        runs[static_cast<std::size_t>(k)].ending == RelaxEnding::Static ? "" : ": NOT static");
  }
  omp_set_max_active_levels(levels);
  EnsembleProfile profile;
  for (const Realisation& r : runs) {
    if (r.ending == RelaxEnding::Static) profile.add(r.particles, r.analysis);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeFileAtomically(folder.staging() / "ensemble_rows.csv", [&](std::ostream& stream) {
    TextStream out(stream);
    writeEnsembleRowsCsv(out, profile);
  });
  writeFileAtomically(folder.staging() / "ensemble_summary.json",
                      ensembleSummary(o, runs, first, seconds).dump(2) + "\n");
  folder.commit();
  fmt::print(stderr,
             "granpile: {} of {} realisations static ({:.1f} s); wrote {}/ensemble_rows.csv\n",
             profile.realisations(), o.realisations, seconds, folder.path().string());
  return statusOf(runs);
}

}  // namespace granpile
