#include "granpile/io/grains_csv_reader.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <string>

#include "granpile/core/errors.hpp"
#include "granpile/io/input_file.hpp"

namespace granpile {
namespace {

std::vector<std::string> cellsOf(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// Where each known column stands in the header.
class Columns {
 public:
  Columns(const std::string& header, const std::string& file) {
    const std::vector<std::string> names = cellsOf(header);
    for (std::size_t k = 0; k < names.size(); ++k) {
      // particles.csv names the diameter "diameter".
      const std::string name = names[k] == "diameter" ? "d" : names[k];
      if (index_.contains(name)) {
        throw InputError(fmt::format("{}:1: column {} appears twice", file, name));
      }
      index_[name] = k;
    }
    for (const char* name : {"id", "x", "z", "d", "fixed"}) {
      if (!index_.contains(name)) {
        throw InputError(
            fmt::format("{}:1: no column {} (a grains file needs id, x, z, d and "
                        "fixed; vx, vz, omega, sides and angle are optional)",
                        file, name));
      }
    }
    count_ = names.size();
  }
  std::optional<std::size_t> of(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? std::nullopt : std::optional(it->second);
  }
  std::size_t count() const { return count_; }

 private:
  std::map<std::string, std::size_t> index_;
  std::size_t count_ = 0;
};

// One line's values by column name.
class Line {
 public:
  Line(std::vector<std::string> cells, const Columns& columns, std::string where)
      : cells_(std::move(cells)), columns_(columns), where_(std::move(where)) {
    if (cells_.size() != columns.count()) {
      throw InputError(fmt::format("{}: {} values, the header has {} columns", where_,
                                   cells_.size(), columns.count()));
    }
  }
  double number(const std::string& name, double absent = 0.0) const {
    const std::optional<std::size_t> k = columns_.of(name);
    if (!k) return absent;
    const std::string& text = cells_[*k];
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
      throw InputError(
          fmt::format("{}: column {} is '{}', not a finite number", where_, name, text));
    }
    return value;
  }
  long integer(const std::string& name) const {
    const double value = number(name);
    if (value != std::floor(value) || std::abs(value) > 9.0e15) {
      throw InputError(fmt::format("{}: column {} is {}, not an integer", where_, name, value));
    }
    return static_cast<long>(value);
  }

 private:
  std::vector<std::string> cells_;
  const Columns& columns_;
  std::string where_;
};

}  // namespace

std::vector<GrainRecord> readGrainsCsv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::istringstream in(readInputFile(path, "grains file"));
  std::string header;
  if (!std::getline(in, header)) throw InputError(fmt::format("{}: empty grains file", file));
  const Columns columns(header, file);
  std::vector<GrainRecord> grains;
  std::string text;
  for (long number = 2; std::getline(in, text); ++number) {
    if (text.empty()) continue;
    const Line line(cellsOf(text), columns, fmt::format("{}:{}", file, number));
    GrainRecord g;
    g.line = number;
    g.id = line.integer("id");
    g.x = line.number("x");
    g.z = line.number("z");
    g.diameter = line.number("d");
    g.vx = line.number("vx");
    g.vz = line.number("vz");
    g.omega = line.number("omega");
    const long fixed = line.integer("fixed");
    if (fixed != 0 && fixed != 1) {
      throw InputError(fmt::format("{}:{}: column fixed is {}, not 0 or 1", file, number, fixed));
    }
    g.fixed = fixed == 1;
    g.sides = columns.of("sides") ? static_cast<int>(line.integer("sides")) : 0;
    g.angle = line.number("angle");
    grains.push_back(g);
  }
  if (grains.empty()) throw InputError(fmt::format("{}: no grains after the header", file));
  return grains;
}

}  // namespace granpile
