#include "granpile/io/grains_csv_reader.hpp"

#include <fmt/format.h>

#include <cmath>

#include "granpile/core/errors.hpp"
#include "granpile/io/csv_columns.hpp"

namespace granpile {
namespace {

long integerAt(const CsvColumns& t, const std::vector<double>& column, std::size_t row,
               const char* name) {
  const double value = column[row];
  if (value != std::floor(value) || std::abs(value) > 9.0e15) {
    throw InputError(fmt::format("{}: column {} is {}, not an integer", t.where(row), name, value));
  }
  return static_cast<long>(value);
}

}  // namespace

std::vector<GrainRecord> readGrainsCsv(const std::filesystem::path& path) {
  const CsvColumns t = readCsvColumns(path, "grains file", {});
  // particles.csv names the diameter "diameter".
  const char* diameter = t.has("d") ? "d" : "diameter";
  for (const char* name : {"id", "x", "z", diameter, "fixed"}) {
    if (!t.has(name)) {
      throw InputError(
          fmt::format("{}:1: no column {} (a grains file needs id, x, z, d and "
                      "fixed; vx, vz, omega, sides and angle are optional)",
                      t.file, name == diameter ? "d" : name));
    }
  }
  if (t.rows() == 0) throw InputError(fmt::format("{}: no grains after the header", t.file));
  const std::vector<double> id = t.column("id"), x = t.column("x"), z = t.column("z"),
                            d = t.column(diameter), vx = t.column("vx"), vz = t.column("vz"),
                            omega = t.column("omega"), fixed = t.column("fixed"),
                            sides = t.column("sides"), angle = t.column("angle");
  std::vector<GrainRecord> grains;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    GrainRecord g;
    g.line = t.line[k];
    g.id = integerAt(t, id, k, "id");
    g.x = x[k];
    g.z = z[k];
    g.diameter = d[k];
    g.vx = vx[k];
    g.vz = vz[k];
    g.omega = omega[k];
    const long f = integerAt(t, fixed, k, "fixed");
    if (f != 0 && f != 1) {
      throw InputError(fmt::format("{}: column fixed is {}, not 0 or 1", t.where(k), f));
    }
    g.fixed = f == 1;
    g.sides = static_cast<int>(integerAt(t, sides, k, "sides"));
    g.angle = angle[k];
    grains.push_back(g);
  }
  return grains;
}

}  // namespace granpile
