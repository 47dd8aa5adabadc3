#pragma once
/// `granpile ensemble --merge RUN_DIR...`: single runs of one scenario that differ only in
/// disorder.seed (and relax.max_steps), combined in seed order as `granpile ensemble` over
/// those seeds would have.

#include "ensemble_command.hpp"

namespace granpile {

/// Merges `o.merge` into `o.out`; returns the exit status (the worst of the runs').
int mergeRuns(const EnsembleOptions& o);

}  // namespace granpile
