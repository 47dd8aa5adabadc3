#include "ensemble_merge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ensemble_files.hpp"
#include "exit_status.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/io/input_file.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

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

// What the ensemble keeps of a finished run.
Realisation realisationOf(const Member& m) {
  Realisation r;
  r.seed = m.seed;
  r.dir = m.dir;
  if (m.summary.value("converged", false)) {
    r.ending = RelaxEnding::Static;
    const nlohmann::json minimum = m.summary.value("minimum_verified", nlohmann::json());
    if (minimum.is_boolean()) r.minimumVerified = minimum.get<bool>();
  } else {
    const nlohmann::json aborted = m.summary.value("aborted", nlohmann::json());
    r.reason = aborted.is_string() ? aborted.get<std::string>() : "not static (step limit)";
    r.status = aborted.is_string() ? kExitSimulation : kExitNotConverged;
  }
  return r;
}

}  // namespace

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
  std::vector<Realisation> runs;
  for (const Member& m : members) runs.push_back(realisationOf(m));
  nlohmann::json scenario = members.front().summary["scenario"];
  scenario["disorder"]["seed"] = nullptr;  // the realisations' seeds are listed apart
  writeEnsemble(folder, runs, scenario, 0.0, 1);
  return statusOf(runs);
}

}  // namespace granpile
