#include "ensemble_files.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>

#include "granpile/analysis/ensemble_profile.hpp"
#include "granpile/io/atomic_file.hpp"
#include "granpile/io/csv_tables.hpp"
#include "granpile/io/rows_csv_reader.hpp"

namespace granpile {
namespace {

nlohmann::json ensembleSummary(const std::vector<Realisation>& runs, nlohmann::json scenario,
                               double seconds, int ranks) {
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
          {"ranks", ranks},
          {"threads", omp_get_max_threads()},
          {"scenario", std::move(scenario)}};
}

}  // namespace

nlohmann::json realisationJson(const Realisation& r) {
  return {{"seed", r.seed},
          {"ending", static_cast<int>(r.ending)},
          {"status", r.status},
          {"reason", r.reason},
          {"minimum_verified",
           r.minimumVerified ? nlohmann::json(*r.minimumVerified) : nlohmann::json(nullptr)}};
}

Realisation realisationFromJson(const nlohmann::json& j) {
  Realisation r;
  r.seed = j.at("seed").get<long>();
  r.ending = static_cast<RelaxEnding>(j.at("ending").get<int>());
  r.status = j.at("status").get<int>();
  r.reason = j.at("reason").get<std::string>();
  if (j.at("minimum_verified").is_boolean()) r.minimumVerified = j["minimum_verified"].get<bool>();
  return r;
}

int statusOf(const std::vector<Realisation>& runs) {
  int status = 0;
  for (const Realisation& r : runs) status = std::max(status, r.status);
  return status;
}

void writeEnsemble(OutputFolder& folder, const std::vector<Realisation>& runs,
                   nlohmann::json scenario, double seconds, int ranks) {
  EnsembleProfile profile;
  long minima = 0;
  for (const Realisation& r : runs) {
    if (r.ending != RelaxEnding::Static) continue;
    const RowsTable rows = readRowsCsv(r.dir / "rows.csv");
    profile.add(rows.layer, rows.site, rows.X, rows.values);
    minima += r.minimumVerified == true ? 1 : 0;
  }
  writeFileAtomically(folder.staging() / "ensemble_rows.csv", [&](std::ostream& stream) {
    TextStream out(stream);
    writeEnsembleRowsCsv(out, profile);
  });
  writeFileAtomically(folder.staging() / "ensemble_summary.json",
                      ensembleSummary(runs, std::move(scenario), seconds, ranks).dump(2) + "\n");
  folder.commit();
  fmt::print(stderr,
             "granpile: {} of {} realisations static, {} at a verified minimum; wrote "
             "{}/ensemble_rows.csv\n",
             profile.realisations(), runs.size(), minima, folder.path().string());
}

}  // namespace granpile
