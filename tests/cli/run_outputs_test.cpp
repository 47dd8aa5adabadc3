// writeRunOutputs formats its files on several threads: the files must not depend on the thread
// count, and a file that cannot be written must fail the whole set without a summary.json.

#include <gtest/gtest.h>
#include <omp.h>

#include <map>
#include <stdexcept>
#include <string>

#include "cli_support.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile::testing_cli {
namespace {

RunOutcome smallPolygonRun() {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/polygon.toml";
  return runPlan(planRun(parseScenarioFile(path, {"pile.L=8", "relax.max_steps=200"})));
}

std::map<std::string, std::string> filesIn(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    files[entry.path().filename().string()] = readFile(entry.path());
  }
  return files;
}

// Writes with `threads` OpenMP threads, then restores the count.
void writeOn(int threads, const fs::path& dir, const RunOutcome& outcome) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  fs::create_directories(dir);
  try {
    writeRunOutputs(dir, outcome);
  } catch (...) {
    omp_set_num_threads(before);
    throw;
  }
  omp_set_num_threads(before);
}

class RunOutputs : public CliTest {};

TEST_F(RunOutputs, AreTheSameBytesOnOneAndTwoThreads) {
  const RunOutcome outcome = smallPolygonRun();
  writeOn(1, dir_ / "one", outcome);
  writeOn(2, dir_ / "two", outcome);
  auto a = filesIn(dir_ / "one"), b = filesIn(dir_ / "two");
  EXPECT_EQ(a.size(), 7u);  // three CSVs, three VTUs (polygons too), summary.json
  EXPECT_TRUE(a.contains("polygons.vtu"));
  // summary.json records the thread count (and the wall time) of its own run.
  EXPECT_TRUE(a.erase("summary.json") == 1 && b.erase("summary.json") == 1);
  EXPECT_EQ(a, b);
}

TEST_F(RunOutputs, AFileThatCannotBeWrittenFailsTheSetWithoutASummary) {
  const RunOutcome outcome = smallPolygonRun();
  const fs::path out = dir_ / "out";
  fs::create_directories(out / "contacts.csv" / "occupied");  // a folder where the file goes
  try {
    writeOn(2, out, outcome);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("contacts.csv"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "contacts.csv" / "occupied")) << "the folder in the way is kept";
  EXPECT_TRUE(fs::exists(out / "particles.csv"));
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos)
        << "temporary file left: " << entry.path();
  }
}

}  // namespace
}  // namespace granpile::testing_cli
