#pragma once
/// Runs a planned scenario to its static state, analyses it and writes the outputs.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "granpile/analysis/pile_analysis.hpp"
#include "granpile/contact/contact.hpp"
#include "granpile/relax/simulation.hpp"
#include "granpile/scenario/coarse_start.hpp"
#include "granpile/scenario/run_plan.hpp"

namespace granpile {

/// Called after every check with the running simulation; returning false stops the run.
using RunHook = std::function<bool(const StateCheck&, const Simulation&)>;

/// The result of one run, ready for output.
struct RunOutcome {
  RunPlan plan;                              ///< what was run, without its particles
  ParticleStore particles;                   ///< final state
  RelaxResult relax;                         ///< how the relaxation ended
  std::vector<Contact> contacts;             ///< closed contacts of the final state
  PileAnalysis analysis;                     ///< stresses, profiles, network
  double wallSeconds = 0.0;                  ///< wall-clock time of the relaxation, s
  long neighborBuilds = 0;                   ///< Verlet-list rebuilds
  RelaxState finalState;                     ///< for a final checkpoint
  std::vector<CoarsePileSolve> coarsePiles;  ///< Newton: the smaller piles solved for the start
};

/// Relaxes the plan's pile (calling `hook` at each check) and analyses the final state. With
/// `resume`, continues from that state (from a checkpoint of the same plan) instead of rest.
/// Newton's smaller piles (coarse_start.hpp) call `onCoarseCheck` instead. The plan's particles
/// become the simulation's: a caller that moves its plan in holds no copy of the pile while it
/// relaxes.
RunOutcome runPlan(RunPlan plan, const RunHook& hook = {}, const RelaxState* resume = nullptr,
                   const CoarseCheck& onCoarseCheck = {});

/// summary.json's content (docs/outputs.md).
nlohmann::json summaryJson(const RunOutcome& outcome);

/// Which of a run's files to write: all of them, or rows.csv and summary.json alone (an
/// ensemble's realisations).
enum class RunFiles { All, RowsAndSummary };

/// Writes particles.csv, contacts.csv, rows.csv, particles.vtu, contacts.vtu and summary.json
/// into the folder `dir` (or those of `which`), each atomically, summary.json last (OutputError
/// if one cannot be).
void writeRunOutputs(const std::filesystem::path& dir, const RunOutcome& outcome,
                     RunFiles which = RunFiles::All);

}  // namespace granpile
