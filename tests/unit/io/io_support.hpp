#pragma once
// A small relaxed pile with its contacts and analysis, for the writers' tests.

#include <string>

#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile::testing_io {

inline const RunOutcome& smallPile() {
  static const RunOutcome outcome =
      runPlan(planRun(parseScenarioText("[pile]\nL = 7\n[relax]\nresidual = 1e-3\n", "small")));
  return outcome;
}

/// What a TextStream writer puts into a file, as a string.
template <class Write>
std::string textOf(Write&& write) {
  std::ostringstream file;
  {
    TextStream out(file);
    write(out);
  }
  return file.str();
}

}  // namespace granpile::testing_io
