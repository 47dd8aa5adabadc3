// writeRunOutputs formats its files on several threads: the files must not depend on the thread
// count, and a file that cannot be written must fail the whole set without a summary.json.

#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>

#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

RunOutcome smallPolygonRun() {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/polygon.toml";
  return runPlan(planRun(parseScenarioFile(path, {"pile.L=8", "relax.max_steps=200"})));
}

fs::path freshFolder(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("granpile-run-outputs-" + name);
  fs::remove_all(dir);
  return dir;
}

std::map<std::string, std::string> filesIn(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    files[entry.path().filename().string()] =
        std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

TEST(RunOutputs, AreTheSameBytesOnOneAndTwoThreads) {
  const RunOutcome outcome = smallPolygonRun();
  const int threads = omp_get_max_threads();
  const fs::path one = freshFolder("one"), two = freshFolder("two");
  omp_set_num_threads(1);
  writeRunOutputs(one, outcome);
  omp_set_num_threads(2);
  writeRunOutputs(two, outcome);
  omp_set_num_threads(threads);
  auto a = filesIn(one), b = filesIn(two);
  EXPECT_EQ(a.size(), 7u);  // three CSVs, three VTUs (polygons too), summary.json
  EXPECT_TRUE(a.contains("polygons.vtu"));
  // summary.json records the thread count (and the wall time) of its own run.
  EXPECT_TRUE(a.erase("summary.json") == 1 && b.erase("summary.json") == 1);
  EXPECT_EQ(a, b);
  fs::remove_all(one);
  fs::remove_all(two);
}

TEST(RunOutputs, AFileThatCannotBeWrittenFailsTheSetWithoutASummary) {
  const RunOutcome outcome = smallPolygonRun();
  const fs::path dir = freshFolder("blocked");
  fs::create_directories(dir / "contacts.csv" / "occupied");  // a folder where the file goes
  const int threads = omp_get_max_threads();
  omp_set_num_threads(2);
  try {
    writeRunOutputs(dir, outcome);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("contacts.csv"), std::string::npos) << e.what();
  }
  omp_set_num_threads(threads);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "contacts.csv" / "occupied")) << "the folder in the way is kept";
  EXPECT_TRUE(fs::exists(dir / "particles.csv"));
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos)
        << "temporary file left: " << entry.path();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granpile
