#pragma once
/// Progress of a relaxation on stderr: one line per phase, and between them a progress line at
/// most every `everySeconds` (by default 0.2 s on a terminal, where the line is redrawn in place,
/// and 30 s otherwise, one line each, so that a log shows a long run advancing).

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

#include "granpile/relax/relax_settings.hpp"
#include "granpile/relax/simulation.hpp"

namespace granpile {

/// `text` with every control character (a terminal's escape sequences among them) written as
/// \xNN, so that what a scenario says cannot act on the user's terminal.
std::string printable(std::string_view text);

/// Receives every StateCheck of a run and reports it.
class ProgressReporter {
 public:
  /// `settings`: the run's thresholds; `out`: where to write (stderr); `everySeconds`: the
  /// interval of the progress lines (negative: the default above; 0: at every check);
  /// `firstStep`: the step the run starts from (a resumed run's).
  ProgressReporter(const RelaxSettings& settings, std::FILE* out, double everySeconds = -1.0,
                   long firstStep = 0);
  /// Called at every check; `smallerPile`: the bottom row of the smaller pile Newton starts
  /// from that the check is of (0: the run's own pile).
  void onCheck(const StateCheck& check, int smallerPile = 0);
  /// Ends the live line, if any.
  void finish();
  /// A one-line message on its own line.
  void phase(const std::string& message);

 private:
  double estimateSecondsLeft(const StateCheck& check) const;
  std::string progressText(const StateCheck& check, int smallerPile) const;

  RelaxSettings settings_;
  std::FILE* out_;
  bool terminal_;
  std::chrono::duration<double> every_;
  bool liveLine_ = false;
  bool rampRising_;  ///< gravity has not yet been reported at full strength
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point lastPrint_;
  StateCheck previous_;
};

}  // namespace granpile
