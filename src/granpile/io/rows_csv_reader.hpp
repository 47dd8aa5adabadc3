#pragma once
/// Reads back a run's rows.csv (csv_tables.hpp writes it): what an ensemble merged from single
/// runs needs of each. The numbers are in shortest round-trip form, so they read back exactly.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "granpile/analysis/ensemble_profile.hpp"

namespace granpile {

/// The grains of one rows.csv, in its order.
struct RowsTable {
  std::vector<std::int32_t> layer;
  std::vector<std::int32_t> site;  ///< the lattice index in the row
  std::vector<double> X;
  std::vector<EnsembleValues> values;  ///< Sxx, Szz, Sxz, Szx, Smax, Smin, phi_deg
};

/// Throws InputError naming the file and the line when it is not a rows.csv of this version.
RowsTable readRowsCsv(const std::filesystem::path& path);

}  // namespace granpile
