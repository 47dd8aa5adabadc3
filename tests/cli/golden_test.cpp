// Golden outputs of the three paper scenarios: row 1 of rows.csv and the summary's figures, as
// the command writes them, against tests/golden/. A change of results shows as a failure here
// and, once regenerated, as a reviewable diff of those files:
//   GRANPILE_UPDATE_GOLDEN=1 build/release/tests/granpile_tests --gtest_filter='*Golden*'
// (tests/golden/README.md).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace granpile {
namespace {

using namespace testing_cli;

// Stresses within this fraction of row 1's peak S_zz, positions and angles within this
// fraction of d0 and of a radian, the summary's real numbers within this relative difference.
constexpr double kTolerance = 1e-12;
// The principal direction only where the principal stresses differ by this fraction of the
// peak (where they are nearly equal it is ill-conditioned).
constexpr double kDistinctPrincipal = 1e-6;
// Summary figures kept: numbers compared within kTolerance, the rest exactly.
const std::vector<std::string> kSummaryKeys = {"converged",
                                               "steps",
                                               "n_particles",
                                               "n_mobile",
                                               "n_contacts",
                                               "row1_sum_Szz_dX",
                                               "row1_center_Sxx_over_Szz",
                                               "bottom_load_over_weight",
                                               "max_overlap_over_d0"};

const fs::path kGolden = fs::path(GRANPILE_SOURCE_DIR) / "tests/golden";

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

Table readCsv(const fs::path& path) {
  std::ifstream in(path);
  Table t;
  std::string line;
  if (std::getline(in, line)) t.header = split(line);
  while (std::getline(in, line)) t.rows.push_back(split(line));
  return t;
}

// Row 1 of a rows.csv, with its header.
std::string rowOne(const fs::path& rowsCsv) {
  std::ifstream in(rowsCsv);
  std::string header, line, out;
  std::getline(in, header);
  out = header + "\n";
  while (std::getline(in, line)) {
    if (line.rfind("1,", 0) == 0) out += line + "\n";
  }
  return out;
}

nlohmann::json summaryFigures(const fs::path& summaryJson) {
  const auto all = nlohmann::json::parse(readFile(summaryJson));
  nlohmann::json kept;
  for (const std::string& key : kSummaryKeys) kept[key] = all.at(key);
  return kept;
}

double number(const std::string& cell) {
  return std::stod(cell);
}

// Compares row 1 cell by cell; returns the cells checked.
long compareRowOne(const Table& got, const Table& want, double d0) {
  EXPECT_EQ(got.header, want.header);
  EXPECT_EQ(got.rows.size(), want.rows.size());
  double peak = 0.0;
  for (const auto& r : want.rows) peak = std::max(peak, std::abs(number(r[want.column("Szz")])));
  EXPECT_GT(peak, 0.0);
  long checked = 0;
  const std::map<std::string, double> scale = {{"x", d0},      {"X", 1.0},     {"Sxx", peak},
                                               {"Szz", peak},  {"Sxz", peak},  {"Szx", peak},
                                               {"Smax", peak}, {"Smin", peak}, {"angle", 1.0}};
  for (std::size_t k = 0; k < std::min(got.rows.size(), want.rows.size()); ++k) {
    const auto& g = got.rows[k];
    const auto& w = want.rows[k];
    EXPECT_EQ(g[got.column("index")], w[want.column("index")]) << k;
    for (const auto& [name, unit] : scale) {
      const std::size_t c = want.column(name);
      EXPECT_NEAR(number(g[c]), number(w[c]), kTolerance * unit) << name << " of grain " << k;
      ++checked;
    }
    const double spread = number(w[want.column("Smax")]) - number(w[want.column("Smin")]);
    if (spread > kDistinctPrincipal * peak) {
      const std::size_t c = want.column("phi_deg");
      EXPECT_NEAR(number(g[c]), number(w[c]), 1e-6) << "phi_deg of grain " << k;
      ++checked;
    }
  }
  return checked;
}

void compareSummary(const nlohmann::json& got, const nlohmann::json& want) {
  for (const std::string& key : kSummaryKeys) {
    if (want.at(key).is_number_float()) {
      const double w = want.at(key).get<double>();
      EXPECT_NEAR(got.at(key).get<double>(), w, kTolerance * std::abs(w)) << key;
    } else {
      EXPECT_EQ(got.at(key), want.at(key)) << key;
    }
  }
}

class Golden : public CliTest, public testing::WithParamInterface<const char*> {};

TEST_P(Golden, PaperScenarioMatchesItsGoldenOutputs) {
  const std::string law = GetParam();
  const fs::path scenario = fs::path(GRANPILE_SOURCE_DIR) / "scenarios/paper" / (law + ".toml");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + out.string()).status, 0);
  const fs::path golden = kGolden / law;
  if (std::getenv("GRANPILE_UPDATE_GOLDEN") != nullptr) {
    fs::create_directories(golden);
    std::ofstream(golden / "row1.csv") << rowOne(out / "rows.csv");
    std::ofstream(golden / "summary.json") << summaryFigures(out / "summary.json").dump(2) << "\n";
  }
  ASSERT_TRUE(fs::exists(golden / "row1.csv")) << "no golden files: see tests/golden/README.md";
  std::ofstream(dir_ / "row1.csv") << rowOne(out / "rows.csv");
  const auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
  const double d0 = summary["scenario"]["pile"]["d0"].get<double>();
  const long checked = compareRowOne(readCsv(dir_ / "row1.csv"), readCsv(golden / "row1.csv"), d0);
  EXPECT_GT(checked, 500);
  compareSummary(summaryFigures(out / "summary.json"),
                 nlohmann::json::parse(readFile(golden / "summary.json")));
}

INSTANTIATE_TEST_SUITE_P(Paper, Golden, testing::Values("linear", "hertz", "polygon"));

}  // namespace
}  // namespace granpile
