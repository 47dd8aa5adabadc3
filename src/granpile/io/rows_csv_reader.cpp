#include "granpile/io/rows_csv_reader.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <string>

#include "granpile/core/errors.hpp"
#include "granpile/io/input_file.hpp"

namespace granpile {
namespace {

constexpr const char* kHeader = "row,index,x,X,Sxx,Szz,Sxz,Szx,Smax,Smin,phi_deg,angle";
constexpr int kColumns = 12;

// The line's numbers, or an empty vector when it does not hold kColumns of them.
std::vector<double> numbersOf(const std::string& line) {
  std::vector<double> numbers;
  const char* at = line.c_str();
  while (true) {
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(at, &end);
    if (end == at || errno == ERANGE) return {};
    numbers.push_back(value);
    if (*end == '\0') break;
    if (*end != ',') return {};
    at = end + 1;
  }
  return numbers.size() == kColumns ? numbers : std::vector<double>{};
}

}  // namespace

RowsTable readRowsCsv(const std::filesystem::path& path) {
  std::istringstream in(readInputFile(path, "rows.csv"));
  std::string line;
  if (!std::getline(in, line) || line != kHeader) {
    throw InputError(
        fmt::format("{}:1: not a rows.csv (its header is not '{}')", path.string(), kHeader));
  }
  RowsTable table;
  for (long number = 2; std::getline(in, line); ++number) {
    const std::vector<double> v = numbersOf(line);
    if (v.empty()) {
      throw InputError(fmt::format("{}:{}: not {} numbers", path.string(), number, kColumns));
    }
    table.layer.push_back(static_cast<std::int32_t>(v[0]));
    table.site.push_back(static_cast<std::int32_t>(v[1]));
    table.X.push_back(v[3]);
    table.values.push_back({v[4], v[5], v[6], v[7], v[8], v[9], v[10]});
  }
  return table;
}

}  // namespace granpile
