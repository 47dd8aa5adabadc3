#include "reproduce_disorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

#include "ensemble_command.hpp"
#include "exit_status.hpp"
#include "granpile/scenario/scenario_parser.hpp"
#include "python_runner.hpp"
#include "run_command.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

// Luding's three sizes of disorder, by name: r = 2/3000, 2/300, 1/30.
const std::array<std::pair<const char*, double>, 3> kSizes = {
    {{"r2_3000", 2.0 / 3000.0}, {"r2_300", 2.0 / 300.0}, {"r1_30", 1.0 / 30.0}}};
// The vacancies' distance from the right end of row 7 (R = 1: its last grain).
constexpr std::array<int, 3> kFromRight = {3, 5, 7};
constexpr int kVacancyRow = 7;
const std::array<const char*, 2> kLaws = {"linear", "hertz"};

// A single run of the reproduction: its folder name and scenario.
struct SingleRun {
  std::string name;
  ScenarioSpec spec;
};

// The intact and holed piles of both laws, and the first realisation of the largest disorder
// with all its files (its contact network).
std::vector<SingleRun> singleRuns(const std::string& scenarioDir) {
  const auto& [name, size] = kSizes.back();
  std::vector<SingleRun> runs = {
      {fmt::format("disordered-{}", name),
       parseScenarioFile(scenarioDir + "/linear.toml", {fmt::format("disorder.size={}", size)})}};
  for (const char* law : kLaws) {
    const std::string file = scenarioDir + "/" + law + ".toml";
    const ScenarioSpec intact = parseScenarioFile(file);
    runs.push_back({fmt::format("intact-{}", law), intact});
    const long count = intact.pile.bottomCount - 3L * kVacancyRow;
    for (const int r : kFromRight) {
      runs.push_back({fmt::format("vacancy-{}-R{}", law, r),
                      parseScenarioFile(file, {fmt::format("pile.vacancies=[[{}, {}]]", kVacancyRow,
                                                           count - r)})});
    }
  }
  return runs;
}

}  // namespace

int reproduceDisorderCommand(const fs::path& out, const std::string& scenarioDir,
                             long realisations) {
  // Plan every run first: a bad scenario stops before anything is written.
  const std::string linear = scenarioDir + "/linear.toml";
  std::vector<EnsembleOptions> ensembles;
  for (const auto& [name, size] : kSizes) {
    EnsembleOptions o;
    o.scenario = linear;
    o.out = (out / fmt::format("ensemble-{}", name)).string();
    o.overrides = {fmt::format("disorder.size={}", size)};
    o.realisations = realisations;
    o.force = true;  // the reproduction's runs are made anew each time
    planRun(parseScenarioFile(o.scenario, o.overrides));
    ensembles.push_back(std::move(o));
  }
  std::vector<SingleRun> singles = singleRuns(scenarioDir);
  for (const SingleRun& s : singles) planRun(s.spec);
  std::error_code ec;
  fs::create_directories(out, ec);
  int worst = 0;
  for (const SingleRun& s : singles) {
    worst = std::max(worst, runAnew(planRun(s.spec), out / s.name));
    if (stopSignal() != 0) return worst;
  }
  for (const EnsembleOptions& o : ensembles) {
    worst = std::max(worst, ensembleCommand(o));
    if (stopSignal() != 0) return worst;
  }
  fmt::print(stderr, "granpile: drawing the figures and the report\n");
  const int plotStatus = runPythonScript("disorder_report.py", {out.string()});
  if (plotStatus != 0) return plotStatus;
  fmt::print(stderr, "granpile: report in {}\n", (out / "report-disorder.html").string());
  return worst;
}

}  // namespace granpile
