// Configurations from a grains file (pile.builder = "file"): a disk thrown along a flat support
// ends rolling at (2/3) v0 from the command line; an oblique collision without gravity conserves
// momentum; bad grains files are refused (exit 2) naming the file, line and column.

#include <gmock/gmock.h>

#include <cmath>
#include <sstream>

#include "cli_support.hpp"

namespace granpile::testing_cli {
namespace {

using testing::HasSubstr;

const fs::path kScenarios = fs::path(GRANPILE_SOURCE_DIR) / "scenarios/file";

// particles.csv's column `name` of particle `id`.
double particleValue(const fs::path& dir, int id, const std::string& name) {
  std::istringstream in(readFile(dir / "particles.csv"));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  const auto column =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  for (int k = 0; k <= id; ++k) std::getline(in, line);
  std::stringstream row(line);
  std::string cell;
  for (std::size_t c = 0; c <= column; ++c) std::getline(row, cell, ',');
  return std::stod(cell);
}

class GrainsFile : public CliTest {};

TEST_F(GrainsFile, ADiskThrownAlongASupportEndsRollingAtTwoThirdsOfItsSpeed) {
  const Invocation r = granpile("run " + (kScenarios / "sliding-disk.toml").string() + " --out " +
                                (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.stderrText;
  EXPECT_THAT(r.stderrText, HasSubstr("ran to relax.max_time"));
  const double v = particleValue(dir_ / "out", 1, "vx");
  const double w = particleValue(dir_ / "out", 1, "omega");
  EXPECT_NEAR(v, 0.2 / 3.0, 5e-3 * 0.2 / 3.0);
  EXPECT_NEAR(-w * 0.75e-3, v, 5e-3 * v);
}

TEST_F(GrainsFile, AnObliqueCollisionWithoutGravityConservesMomentum) {
  const Invocation r = granpile("run " + (kScenarios / "collision.toml").string() + " --out " +
                                (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.stderrText;
  const fs::path out = dir_ / "out";
  const double px = particleValue(out, 0, "vx") + particleValue(out, 1, "vx");
  const double pz = particleValue(out, 0, "vz") + particleValue(out, 1, "vz");
  EXPECT_NEAR(px, -0.0707107, 1e-12);
  EXPECT_NEAR(pz, 0.0707107, 1e-12);
  // The disks touched, separated and turned: equal spins, from the one friction force.
  EXPECT_GT(particleValue(out, 0, "omega"), 0.0);
  EXPECT_NEAR(particleValue(out, 0, "omega"), particleValue(out, 1, "omega"), 1e-9);
}

struct BadFile {
  const char* what;
  std::string csv;
  std::string expected;
};

TEST_F(GrainsFile, BadFilesAreRefusedNamingTheLine) {
  const std::string header = "id,x,z,d,vx,vz,omega,fixed\n";
  const std::vector<BadFile> cases = {
      {"missing column", "id,x,z,fixed\n0,0,0,0\n", "grains.csv:1: no column d"},
      {"NaN", header + "0,0,0,1e-3,0,0,0,0\n1,nan,0,1e-3,0,0,0,0\n",
       "grains.csv:3: column x is 'nan', not a finite number"},
      {"short line", header + "0,0,0,1e-3,0,0,0\n", "grains.csv:2: 7 values, the header has 8"},
      {"duplicate id", header + "0,0,0,1e-3,0,0,0,0\n0,0.01,0,1e-3,0,0,0,0\n",
       "grains.csv:3: id 0 again (first at line 2)"},
      {"id out of range", header + "0,0,0,1e-3,0,0,0,0\n5,0.01,0,1e-3,0,0,0,0\n",
       "grains.csv:3: id 5 is not among 0 to 1"},
      {"overlapping fixed grains",
       header + "0,0,0,1e-3,0,0,0,1\n1,0.9e-3,0,1e-3,0,0,0,1\n2,0,0.01,1e-3,0,0,0,0\n",
       "grains.csv:3: fixed grain 1 overlaps fixed grain 0 (line 2)"},
      {"negative diameter", header + "0,0,0,-1e-3,0,0,0,0\n", "grains.csv:2: diameter d"},
      {"fixed 2", header + "0,0,0,1e-3,0,0,0,2\n", "grains.csv:2: column fixed is 2, not 0 or 1"},
      {"all fixed", header + "0,0,0,1e-3,0,0,0,1\n", "every grain is fixed"},
      {"moving fixed grain", header + "0,0,0,1e-3,0.1,0,0,1\n1,0,0.01,1e-3,0,0,0,0\n",
       "grains.csv:2: fixed grain 0 has a velocity"},
  };
  for (const BadFile& c : cases) {
    write("grains.csv", c.csv);
    const fs::path scenario =
        write("grains.toml",
              "[pile]\nbuilder = \"file\"\nfile = \"grains.csv\"\n[contact]\nstiffness = 1e4\n");
    const Invocation r = granpile("run " + scenario.string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << c.what;
    EXPECT_THAT(r.stderrText, HasSubstr(c.expected)) << c.what;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.what;
  }
}

TEST_F(GrainsFile, TheLatticesKeysAndAMissingStiffnessAreRefused) {
  write("grains.csv", "id,x,z,d,fixed\n0,0,0,1e-3,0\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[pile]\nbuilder = \"file\"\n", "pile.builder = \"file\" needs pile.file"},
      {"[pile]\nfile = \"grains.csv\"\n", "pile.file applies to pile.builder = \"file\" only"},
      {"[pile]\nbuilder = \"file\"\nfile = \"grains.csv\"\n",
       "pile.builder = \"file\" needs contact.stiffness"},
      {"[pile]\nbuilder = \"file\"\nfile = \"grains.csv\"\nL = 20\n[contact]\nstiffness = 1e4\n",
       "pile.L applies to the lattice pile"},
      {"[gravity]\ng = 0\n", "gravity.g = 0 leaves the lattice pile without a load"},
      {"[pile]\nbuilder = \"file\"\nfile = \"none.csv\"\n[contact]\nstiffness = 1e4\n", "none.csv"},
  };
  for (const auto& [text, expected] : cases) {
    const fs::path scenario = write("grains.toml", text);
    const Invocation r = granpile("run " + scenario.string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << text;
    EXPECT_THAT(r.stderrText, HasSubstr(expected)) << text;
  }
}

}  // namespace
}  // namespace granpile::testing_cli
