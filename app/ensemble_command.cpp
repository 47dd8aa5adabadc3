#include "ensemble_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "ensemble_files.hpp"
#include "ensemble_merge.hpp"
#include "exit_status.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"
#include "granpile/scenario/scenario_schema.hpp"
#include "ranks.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

ScenarioSpec withSeed(const EnsembleOptions& o, long seed) {
  std::vector<std::string> overrides = o.overrides;
  overrides.push_back(fmt::format("disorder.seed={}", seed));
  return parseScenarioFile(o.scenario, overrides);
}

int exitStatusOf(RelaxEnding ending) {
  switch (ending) {
    case RelaxEnding::Static:
    case RelaxEnding::TimeLimit:
      return 0;
    case RelaxEnding::StepLimit:
      return kExitNotConverged;
    case RelaxEnding::Stopped:
      return kExitSignalBase + stopSignal();
    case RelaxEnding::Aborted:
      break;
  }
  return kExitSimulation;
}

// Runs and writes one realisation; never throws (it runs on an OpenMP thread).
Realisation runRealisation(const EnsembleOptions& o, long seed, const fs::path& dir) {
  Realisation r;
  r.seed = seed;
  r.dir = dir;
  try {
    RunOutcome out = runPlan(planRun(withSeed(o, seed)), [](const StateCheck&, const Simulation&) {
      return stopSignal() == 0;
    });
    fs::create_directory(dir);
    writeRunOutputs(dir, out, o.keep == "all" ? RunFiles::All : RunFiles::RowsAndSummary);
    r.ending = out.relax.ending;
    r.reason = out.relax.reason;
    r.minimumVerified = out.relax.minimumVerified;
  } catch (const std::exception& e) {
    r.reason = e.what();
  }
  r.status = exitStatusOf(r.ending);
  return r;
}

// This rank's share of the realisations (k = rank, rank + ranks, ...), spread over its threads.
std::vector<Realisation> runShare(const EnsembleOptions& o, const Ranks& ranks,
                                  const fs::path& staging) {
  std::vector<long> seeds;
  for (long k = ranks.rank(); k < o.realisations; k += ranks.size()) seeds.push_back(o.seed + k);
  const auto count = static_cast<long>(seeds.size());
  std::vector<Realisation> runs(seeds.size());
  std::atomic<long> done{0};
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // each realisation on one thread
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < count; ++k) {
    Realisation& r = runs[static_cast<std::size_t>(k)];
    const long seed = seeds[static_cast<std::size_t>(k)];
    r = runRealisation(o, seed, staging / fmt::format("realisation-{}", seed));
    const long now = ++done;
#pragma omp critical(ensemble_progress)
    fmt::print(stderr, "granpile:   {}{}/{} done (seed {}{})\n",
               ranks.size() > 1 ? fmt::format("rank {}: ", ranks.rank()) : "", now, count, seed,
               r.ending == RelaxEnding::Static ? "" : ": NOT static");
  }
  omp_set_max_active_levels(levels);
  return runs;
}

// Every rank's realisations, on the root in seed order, with their folders there.
std::vector<Realisation> gatherRuns(const std::vector<Realisation>& mine, const Ranks& ranks,
                                    const fs::path& staging, const EnsembleOptions& o) {
  nlohmann::json records = nlohmann::json::array();
  for (const Realisation& r : mine) records.push_back(realisationJson(r));
  std::vector<Realisation> all(ranks.isRoot() ? static_cast<std::size_t>(o.realisations) : 0);
  for (const std::string& text : ranks.gather(records.dump())) {
    for (const nlohmann::json& j : nlohmann::json::parse(text)) {
      Realisation r = realisationFromJson(j);
      r.dir = staging / fmt::format("realisation-{}", r.seed);
      all[static_cast<std::size_t>(r.seed - o.seed)] = std::move(r);
    }
  }
  return all;
}

// The root checks and opens the output folder into `folder` and tells every rank where it
// stages; where the root refuses the folder it throws why, and the others get nothing.
std::optional<fs::path> openOutput(const EnsembleOptions& o, const Ranks& ranks,
                                   std::optional<OutputFolder>& folder) {
  std::string opened;
  if (ranks.isRoot()) {
    try {
      folder.emplace(o.out, o.force, std::vector<fs::path>{o.scenario});
      opened = "staging:" + folder->staging().string();
    } catch (const InputError& e) {
      ranks.broadcast("error:" + std::string(e.what()));
      throw;
    }
  }
  opened = ranks.broadcast(opened);
  if (opened.rfind("error:", 0) == 0) return std::nullopt;
  return fs::path(opened.substr(opened.find(':') + 1));
}

// The root writes the ensemble; every rank gets its exit status. Where the root fails it
// throws why, and the others get kExitInternal.
int writeOnRoot(OutputFolder* folder, const std::vector<Realisation>& runs,
                const ScenarioSpec& first, double seconds, const Ranks& ranks) {
  std::string status = std::to_string(kExitInternal);
  if (ranks.isRoot()) {
    try {
      nlohmann::json scenario = scenarioJson(first);
      scenario["disorder"]["seed"] = nullptr;  // the realisations' seeds are listed apart
      writeEnsemble(*folder, runs, scenario, seconds, ranks.size());
      status = std::to_string(statusOf(runs));
    } catch (...) {
      ranks.broadcast(status);
      throw;
    }
  }
  return std::stoi(ranks.broadcast(status));
}

}  // namespace

int ensembleCommand(const EnsembleOptions& o) {
  const Ranks ranks;
  if (!o.merge.empty()) {
    if (!o.scenario.empty() || o.realisations > 0) {
      throw InputError("--merge combines finished runs: give no SCENARIO and no --realisations");
    }
    if (ranks.size() > 1) throw InputError("--merge runs in one process: start it without mpirun");
    return mergeRuns(o);
  }
  if (o.scenario.empty() || o.realisations < 1) {
    throw InputError("give a SCENARIO and --realisations N, or --merge RUN_DIR...");
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  // The first realisation's plan checks the scenario before anything is written, on every rank.
  const ScenarioSpec first = withSeed(o, o.seed);
  resolveRun(first);
  std::optional<OutputFolder> folder;
  const std::optional<fs::path> staging = openOutput(o, ranks, folder);
  if (!staging) return kExitInput;  // the root said why
  if (ranks.isRoot()) {
    fmt::print(stderr,
               "granpile: {} realisations of {} (seeds {} to {}) on {} rank{} of {} threads "
               "into {}\n",
               o.realisations, first.name, o.seed, o.seed + o.realisations - 1, ranks.size(),
               ranks.size() > 1 ? "s" : "", omp_get_max_threads(), folder->path().string());
  }
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Realisation> runs =
      gatherRuns(runShare(o, ranks, *staging), ranks, *staging, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return writeOnRoot(folder ? &*folder : nullptr, runs, first, seconds, ranks);
}

}  // namespace granpile
