#pragma once
/// `granpile fields RUN_DIR`: the coarse-grained continuum fields of a run's final state
/// (analysis/coarse_grain.hpp), written as fields.csv and fields.vti, and drawn.

#include <string>

namespace granpile {

struct FieldsOptions {
  std::string runDir;
  std::string out;              ///< default: runDir
  std::string kernel = "lucy";  ///< gauss, lucy or heaviside
  double width = 2.0;           ///< w, in d0
  double grid = 0.5;            ///< grid spacing, in d0
};

/// Reads the run folder, computes the fields, writes them and their figures; returns the exit
/// status. Bad input throws InputError before anything is written.
int fieldsCommand(const FieldsOptions& options);

}  // namespace granpile
