#pragma once
/// readGrainsCsv: a configuration of grains from a CSV file (pile.builder = "file").
///
/// A header line names the columns, in any order: id, x, z, d, fixed are required; vx, vz,
/// omega (default 0), and for polygons sides and angle, are optional; the columns of
/// particles.csv that are not among these (layer, Sxx, ...) are ignored, so a run's
/// particles.csv is a valid grains file with d taken from its `diameter` column. SI units.
/// Every value must be a finite number (fixed and sides integers); an error names the file, the
/// line and the column.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace granpile {

/// One line of a grains file.
struct GrainRecord {
  long id = 0;
  double x = 0.0, z = 0.0;    ///< m, the centre
  double diameter = 0.0;      ///< m (polygons: per pile.polygon_size)
  double vx = 0.0, vz = 0.0;  ///< m/s
  double omega = 0.0;         ///< rad/s, counterclockwise
  bool fixed = false;
  int sides = 0;       ///< polygons: vertices; 0 where the file has no sides column
  double angle = 0.0;  ///< rad, polygons: the body frame's turn
  long line = 0;       ///< where it stands in the file, for error messages
};

/// The grains of `path`; throws InputError naming the file, line and column of a bad value.
std::vector<GrainRecord> readGrainsCsv(const std::filesystem::path& path);

}  // namespace granpile
