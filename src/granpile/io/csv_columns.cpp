#include "granpile/io/csv_columns.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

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

}  // namespace

std::vector<double> CsvColumns::column(const std::string& name, double absent) const {
  const auto it = data.find(name);
  return it == data.end() ? std::vector<double>(rows(), absent) : it->second;
}

std::string CsvColumns::where(std::size_t row) const {
  return fmt::format("{}:{}", file, line[row]);
}

CsvColumns readCsvColumns(const std::filesystem::path& path, std::string_view what,
                          const std::vector<std::string>& required) {
  CsvColumns table;
  table.file = path.string();
  // A run's tables grow with its pile (particles.csv of the L = 1000 pile: 28 MB).
  constexpr std::size_t kMaxTableBytes = std::size_t{1} << 32;
  std::istringstream in(readInputFile(path, what, kMaxTableBytes));
  std::string text;
  if (!std::getline(in, text)) throw InputError(fmt::format("{}: empty {}", table.file, what));
  const std::vector<std::string> names = cellsOf(text);
  for (const std::string& name : names) {
    if (table.data.contains(name)) {
      throw InputError(fmt::format("{}:1: column {} appears twice", table.file, name));
    }
    table.data[name];
  }
  for (const std::string& name : required) {
    if (!table.data.contains(name)) {
      throw InputError(
          fmt::format("{}:1: no column {} in the header of this {}", table.file, name, what));
    }
  }
  std::vector<std::vector<double>*> byIndex;
  for (const std::string& name : names) byIndex.push_back(&table.data[name]);
  for (long number = 2; std::getline(in, text); ++number) {
    if (text.empty()) continue;
    const std::vector<std::string> cells = cellsOf(text);
    if (cells.size() != names.size()) {
      throw InputError(fmt::format("{}:{}: {} values, the header has {} columns", table.file,
                                   number, cells.size(), names.size()));
    }
    for (std::size_t k = 0; k < cells.size(); ++k) {
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(cells[k].c_str(), &end);
      if (cells[k].empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
        throw InputError(fmt::format("{}:{}: column {} is '{}', not a finite number", table.file,
                                     number, names[k], cells[k]));
      }
      byIndex[k]->push_back(value);
    }
    table.line.push_back(number);
  }
  return table;
}

}  // namespace granpile
