#pragma once
/// `granpile ensemble`: the realisations of a disordered pile with seeds S, S+1, ..., spread over
/// the local cores, and their ensemble averages (docs/outputs.md, "Ensembles").

#include <string>
#include <vector>

namespace granpile {

/// The options of `granpile ensemble`.
struct EnsembleOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> overrides;
  long realisations = 0;
  long seed = 1;              ///< the first realisation's disorder.seed
  std::string keep = "rows";  ///< "all": each realisation's full outputs, not only rows.csv and
                              ///< summary.json
  int threads = 0;            ///< 0: OpenMP's default
  bool force = false;         ///< replace an earlier ensemble in the output folder
  /// Instead of running: run folders of single realisations (`granpile run --set
  /// disorder.seed=k`) to combine.
  std::vector<std::string> merge;
};

/// Runs the ensemble (or merges `o.merge`) into `o.out`; returns the exit status (the worst of
/// its realisations').
int ensembleCommand(const EnsembleOptions& o);

}  // namespace granpile
