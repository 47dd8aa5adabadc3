#pragma once
/// granpile's exit statuses (docs/outputs.md says what is on disk after each), and the signal
/// that asked a run to stop.

namespace granpile {

constexpr int kExitInternal = 1;      ///< out of memory, or a bug
constexpr int kExitInput = 2;         ///< bad input: nothing written or overwritten
constexpr int kExitNotConverged = 3;  ///< the step limit came first
constexpr int kExitSimulation = 4;    ///< the run was aborted
constexpr int kExitOutput = 5;        ///< a file could not be written
constexpr int kExitSignalBase = 128;  ///< + the signal: 130 for SIGINT, 143 for SIGTERM

/// Makes SIGINT and SIGTERM ask the run to stop at its next check instead of killing it.
void catchStopSignals();

/// The signal that asked the run to stop; 0 while none has.
int stopSignal();

}  // namespace granpile
