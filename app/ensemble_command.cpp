#include "ensemble_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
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
#include "granpile/io/input_file.hpp"
#include "granpile/io/rows_csv_reader.hpp"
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
  std::string reason;                   // why it did not end static
  std::optional<bool> minimumVerified;  // at a static end, where relax.check_minimum checked it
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
    r.minimumVerified = out.relax.minimumVerified;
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

nlohmann::json ensembleSummary(const std::vector<Realisation>& runs, nlohmann::json scenario,
                               double seconds) {
  nlohmann::json failed = nlohmann::json::array();
  nlohmann::json seeds = nlohmann::json::array();
  nlohmann::json notMinima = nlohmann::json::array();
  long converged = 0, minima = 0;
  for (const Realisation& r : runs) {
    seeds.push_back(r.seed);
    if (r.ending == RelaxEnding::Static) {
      ++converged;
      if (r.minimumVerified == true) ++minima;
      if (r.minimumVerified == false) notMinima.push_back(r.seed);
    } else {
      failed.push_back({{"seed", r.seed}, {"reason", r.reason}});
    }
  }
  return {{"version", GRANPILE_VERSION},
          {"realisations_asked", runs.size()},
          {"converged", converged},
          {"minimum_verified", minima},
          {"not_a_minimum", notMinima},
          {"failed", failed},
          {"seeds", seeds},
          {"wall_seconds", seconds},
          {"threads", omp_get_max_threads()},
          {"scenario", std::move(scenario)}};
}

// ensemble_rows.csv and ensemble_summary.json into the folder, which is then committed.
void writeEnsemble(OutputFolder& folder, const EnsembleProfile& profile,
                   const std::vector<Realisation>& runs, nlohmann::json scenario, double seconds) {
  writeFileAtomically(folder.staging() / "ensemble_rows.csv", [&](std::ostream& stream) {
    TextStream out(stream);
    writeEnsembleRowsCsv(out, profile);
  });
  writeFileAtomically(folder.staging() / "ensemble_summary.json",
                      ensembleSummary(runs, std::move(scenario), seconds).dump(2) + "\n");
  folder.commit();
  const long minima = std::count_if(runs.begin(), runs.end(),
                                    [](const Realisation& r) { return r.minimumVerified == true; });
  fmt::print(stderr,
             "granpile: {} of {} realisations static, {} at a verified minimum; wrote "
             "{}/ensemble_rows.csv\n",
             profile.realisations(), runs.size(), minima, folder.path().string());
}

// A run folder's summary.json, and its scenario without what may differ between realisations:
// the seed, and the step limit (a realisation continued with a higher one ends where it would
// have).
struct Member {
  fs::path dir;
  nlohmann::json summary;
  long seed = 0;
  nlohmann::json scenario;
};

Member readMember(const fs::path& dir) {
  Member m{dir, {}, 0, {}};
  const fs::path file = dir / "summary.json";
  try {
    m.summary = nlohmann::json::parse(readInputFile(file, "summary.json"));
    m.seed = m.summary.at("scenario").at("disorder").at("seed").get<long>();
    m.scenario = m.summary.at("scenario");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        fmt::format("--merge {}: not a granpile run's summary ({})", file.string(), e.what()));
  }
  m.scenario.erase("source");
  m.scenario["disorder"].erase("seed");
  m.scenario["relax"].erase("max_steps");
  return m;
}

// Combines single runs of one scenario, in seed order, as `granpile ensemble` would have.
int mergeRuns(const EnsembleOptions& o) {
  std::vector<Member> members;
  for (const std::string& dir : o.merge) members.push_back(readMember(dir));
  std::sort(members.begin(), members.end(),
            [](const Member& a, const Member& b) { return a.seed < b.seed; });
  for (std::size_t k = 1; k < members.size(); ++k) {
    if (members[k].seed == members[k - 1].seed) {
      throw InputError(fmt::format("--merge {} and {}: the same disorder.seed {}",
                                   members[k - 1].dir.string(), members[k].dir.string(),
                                   members[k].seed));
    }
    if (members[k].scenario != members[0].scenario) {
      throw InputError(
          fmt::format("--merge {}: its scenario differs from that of {} in more than disorder.seed",
                      members[k].dir.string(), members[0].dir.string()));
    }
  }
  std::vector<fs::path> inputs(o.merge.begin(), o.merge.end());
  OutputFolder folder(o.out, o.force, inputs);
  EnsembleProfile profile;
  std::vector<Realisation> runs;
  for (const Member& m : members) {
    Realisation r;
    r.seed = m.seed;
    if (m.summary.value("converged", false)) {
      const RowsTable rows = readRowsCsv(m.dir / "rows.csv");
      profile.add(rows.layer, rows.X, rows.values);
      r.ending = RelaxEnding::Static;
      const nlohmann::json minimum = m.summary.value("minimum_verified", nlohmann::json());
      if (minimum.is_boolean()) r.minimumVerified = minimum.get<bool>();
    } else {
      const nlohmann::json aborted = m.summary.value("aborted", nlohmann::json());
      r.reason = aborted.is_string() ? aborted.get<std::string>() : "not static (step limit)";
    }
    runs.push_back(std::move(r));
  }
  nlohmann::json scenario = members.front().summary["scenario"];
  scenario["disorder"]["seed"] = nullptr;  // the realisations' seeds are listed apart
  writeEnsemble(folder, profile, runs, scenario, 0.0);
  return statusOf(runs);
}

}  // namespace

int ensembleCommand(const EnsembleOptions& o) {
  if (!o.merge.empty()) {
    if (!o.scenario.empty() || o.realisations > 0) {
      throw InputError("--merge combines finished runs: give no SCENARIO and no --realisations");
    }
    return mergeRuns(o);
  }
  if (o.scenario.empty() || o.realisations < 1) {
    throw InputError("give a SCENARIO and --realisations N, or --merge RUN_DIR...");
  }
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
  nlohmann::json scenario = scenarioJson(first);
  scenario["disorder"]["seed"] = nullptr;  // the realisations' seeds are listed apart
  writeEnsemble(folder, profile, runs, scenario, seconds);
  return statusOf(runs);
}

}  // namespace granpile
