#pragma once
/// What an ensemble keeps of each realisation, and the files it writes from them
/// (ensemble_rows.csv, ensemble_summary.json): shared by `granpile ensemble` and its --merge.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "granpile/relax/relax_result.hpp"
#include "output_folder.hpp"

namespace granpile {

/// One realisation's ending and its run folder.
struct Realisation {
  long seed = 0;
  RelaxEnding ending = RelaxEnding::Aborted;
  int status = 0;                       ///< its exit status as a single run's
  std::string reason;                   ///< why it did not end static
  std::optional<bool> minimumVerified;  ///< at a static end, where relax.check_minimum checked it
  std::filesystem::path dir;            ///< its folder, with rows.csv and summary.json
};

/// A realisation's record for another MPI rank (its folder is not part of it), and back.
nlohmann::json realisationJson(const Realisation& r);
Realisation realisationFromJson(const nlohmann::json& j);

/// The worst of the realisations' exit statuses (0 when all ended static).
int statusOf(const std::vector<Realisation>& runs);

/// ensemble_rows.csv (the static realisations' rows.csv, read back exactly, in the order of
/// `runs`) and ensemble_summary.json into the folder, which is then committed.
void writeEnsemble(OutputFolder& folder, const std::vector<Realisation>& runs,
                   nlohmann::json scenario, double seconds, int ranks);

}  // namespace granpile
