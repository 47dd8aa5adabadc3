// `granpile fields RUN_DIR`: the coarse-grained fields of a run folder, read back from its files:
// fields.csv, fields.vti and the maps; momentum balance holds on the fields of a static run
// read from disk; bad options are refused.

#include <gmock/gmock.h>

#include <fstream>
#include <sstream>

#include "cli_support.hpp"

namespace granpile::testing_cli {
namespace {

using testing::HasSubstr;

class Fields : public CliTest {};

TEST_F(Fields, ARunFoldersFieldsBalanceItsWeightAndAreWrittenForParaView) {
  const fs::path scenario =
      write("pile.toml", "[pile]\nL = 20\n[relax]\nmethod = \"newton\"\nresidual = 1e-11\n");
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "run").string()).status, 0);
  const Invocation r =
      granpile("fields " + (dir_ / "run").string() +
               " --width 1.5 --grid 0.5 --kernel gauss --out " + (dir_ / "fields").string());
  ASSERT_EQ(r.status, 0) << r.stderrText;
  EXPECT_TRUE(fs::exists(dir_ / "fields/fields.png"));
  const std::string vti = readFile(dir_ / "fields/fields.vti");
  EXPECT_THAT(vti, HasSubstr("<ImageData WholeExtent="));
  EXPECT_THAT(vti, HasSubstr("Name=\"balance\""));
  // The run's files hold every digit: read back, the state still balances its weight.
  std::istringstream csv(readFile(dir_ / "fields/fields.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "x,z,density,packing,Sxx,Szz,Sxz,Szx,Smax,Smin,phi_deg,Fxx,Fzz,Fxz,bx,bz,balance_x,"
            "balance_z");
  double rhoMax = 0.0, worst = 0.0;
  long points = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    rhoMax = std::max(rhoMax, v[2]);
    worst = std::max(worst, std::hypot(v[16], v[17]));
    ++points;
  }
  EXPECT_GT(points, 1000);
  EXPECT_LT(worst, 1e-9 * rhoMax * 9.81);
}

// The table of fields.csv as numbers.
std::vector<std::vector<double>> fieldsTable(const fs::path& file) {
  std::istringstream csv(readFile(file));
  std::string line;
  std::getline(csv, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    rows.push_back(v);
  }
  return rows;
}

TEST_F(Fields, AScenariosFieldsTableGivesTheFieldsOfItsEnd) {
  const fs::path scenario =
      write("pile.toml", "[pile]\nL = 20\n[fields]\nwidth = 1.5\nkernel = \"gauss\"\n");
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "run").string()).status, 0);
  ASSERT_EQ(granpile("fields " + (dir_ / "run").string() + " --width 1.5 --kernel gauss --out " +
                     (dir_ / "after").string())
                .status,
            0);
  const auto during = fieldsTable(dir_ / "run/fields.csv");
  const auto after = fieldsTable(dir_ / "after/fields.csv");
  ASSERT_EQ(during.size(), after.size());
  // The same state, read back from its files with every digit; masses recomputed from the
  // scenario's density may differ in their last bit.
  for (std::size_t k = 0; k < during.size(); ++k) {
    for (std::size_t c = 0; c < 14; ++c) {
      EXPECT_NEAR(during[k][c], after[k][c], 1e-12 * std::max(1.0, std::abs(during[k][c])))
          << k << " " << c;
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "run/fields.vti"));
}

TEST_F(Fields, BadOptionsAndFoldersAreRefused) {
  EXPECT_EQ(granpile("fields " + (dir_ / "none").string()).status, 2);
  const fs::path scenario = write("pile.toml", "[pile]\nL = 10\n");
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "run").string()).status, 0);
  for (const char* bad : {" --kernel cubic", " --width 0", " --grid -1"}) {
    const Invocation r = granpile("fields " + (dir_ / "run").string() + bad);
    EXPECT_EQ(r.status, 2) << bad;
  }
  EXPECT_FALSE(fs::exists(dir_ / "run/fields.csv"));
}

}  // namespace
}  // namespace granpile::testing_cli
