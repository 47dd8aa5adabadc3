// The CSV writers: the documented header, one line per particle or contact, and every number
// read back to the very double that was written.

#include "granpile/io/csv_tables.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "granpile/io/text_stream.hpp"
#include "io_support.hpp"

namespace granpile {
namespace {

using testing_io::smallPile;
using testing_io::textOf;

std::vector<std::vector<std::string>> cellsOf(const std::string& text) {
  std::vector<std::vector<std::string>> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    lines.push_back(cells);
  }
  return lines;
}

TEST(CsvTables, ParticlesCsvHoldsEveryParticleAsWritten) {
  const RunOutcome& o = smallPile();
  const auto lines =
      cellsOf(textOf([&](TextStream& out) { writeParticlesCsv(out, o.particles, o.analysis); }));
  ASSERT_EQ(lines.size(), o.particles.size() + 1);
  EXPECT_EQ(lines[0], (std::vector<std::string>{"id", "layer", "fixed", "x", "z", "angle", "vx",
                                                "vz", "Sxx", "Szz", "Sxz", "Szx", "omega", "shape",
                                                "diameter", "volume"}));
  long checked = 0;
  for (std::size_t i = 0; i < o.particles.size(); ++i) {
    const auto& c = lines[i + 1];
    ASSERT_EQ(c.size(), 16u);
    EXPECT_EQ(std::stol(c[0]), static_cast<long>(i));
    EXPECT_EQ(std::stoi(c[1]), o.particles.layer[i]);
    EXPECT_EQ(c[2] == "1", o.particles.isFixed(i));
    EXPECT_EQ(std::stod(c[3]), o.particles.position[i].x);  // exactly: shortest round-trip form
    EXPECT_EQ(std::stod(c[4]), o.particles.position[i].z);
    EXPECT_EQ(std::stod(c[9]), o.analysis.stress[i].zz);
    EXPECT_EQ(std::stod(c[14]), 2.0 * o.particles.radius[i]);
    EXPECT_EQ(std::stod(c[15]), o.analysis.volume[i]);
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(CsvTables, ContactsCsvHoldsEveryContactAsWritten) {
  const RunOutcome& o = smallPile();
  ASSERT_FALSE(o.contacts.empty());
  const auto lines = cellsOf(textOf([&](TextStream& out) { writeContactsCsv(out, o.contacts); }));
  ASSERT_EQ(lines.size(), o.contacts.size() + 1);
  EXPECT_EQ(lines[0], (std::vector<std::string>{"i", "j", "cx", "cz", "nx", "nz", "overlap", "fn",
                                                "area", "ft", "slip"}));
  for (std::size_t k = 0; k < o.contacts.size(); ++k) {
    const auto& c = lines[k + 1];
    ASSERT_EQ(c.size(), 11u);
    EXPECT_EQ(std::stoul(c[0]), o.contacts[k].i);
    EXPECT_EQ(std::stoul(c[1]), o.contacts[k].j);
    EXPECT_EQ(std::stod(c[6]), o.contacts[k].overlap);
    EXPECT_EQ(std::stod(c[7]), o.contacts[k].normalForce);
    EXPECT_EQ(std::stod(c[9]), o.contacts[k].tangentialForce);
    EXPECT_EQ(c[10], o.contacts[k].slip ? "1" : "0");
  }
}

TEST(CsvTables, RowsCsvHasOneLinePerParticleInRowOrder) {
  const RunOutcome& o = smallPile();
  const auto lines =
      cellsOf(textOf([&](TextStream& out) { writeRowsCsv(out, o.particles, o.analysis); }));
  ASSERT_EQ(lines.size(), o.particles.size() + 1);
  EXPECT_EQ(lines[0][0], "row");
  int previousRow = -1;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const int row = std::stoi(lines[k][0]);
    EXPECT_GE(row, previousRow);
    previousRow = row;
  }
  EXPECT_GT(previousRow, 0);
}

// A stream passed on in pieces writes what one string would hold.
TEST(TextStream, PassesItsTextOnInPiecesUnchanged) {
  std::string whole;
  const std::string text = textOf([&](TextStream& out) {
    for (int k = 0; k < 600000; ++k) {
      fmt::format_to(out.it(), "{},{}\n", k, 0.1 * k);
      out.pass();
    }
  });
  for (int k = 0; k < 600000; ++k) whole += fmt::format("{},{}\n", k, 0.1 * k);
  EXPECT_GT(whole.size(), std::size_t{8} << 20);  // more than two pieces
  EXPECT_EQ(text, whole);
}

}  // namespace
}  // namespace granpile
