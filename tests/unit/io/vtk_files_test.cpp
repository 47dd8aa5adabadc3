// The .vtu writers: a well-formed grid whose every data array holds one tuple per point or cell.

#include "granpile/io/vtk_files.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>

#include "granpile/io/text_stream.hpp"
#include "io_support.hpp"

namespace granpile {
namespace {

using testing_io::smallPile;
using testing_io::textOf;

long attribute(const std::string& text, const std::string& name) {
  std::smatch m;
  const std::regex pattern(name + "=\"([0-9]+)\"");
  EXPECT_TRUE(std::regex_search(text, m, pattern)) << name;
  return std::stol(m[1]);
}

// Every DataArray's values counted against its components and the points or cells it is on;
// returns the arrays checked.
long checkArrays(const std::string& text, long points, long cells) {
  const std::regex array(
      R"re(<DataArray type="[A-Za-z0-9]+" Name="([A-Za-z_]+)"(?: NumberOfComponents="([0-9]+)")?[^>]*>([^<]*)</DataArray>)re");
  long checked = 0;
  const std::string pointData = text.substr(0, text.find("<CellData"));
  for (auto it = std::sregex_iterator(text.begin(), text.end(), array);
       it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    const long components = (*it)[2].matched ? std::stol((*it)[2]) : 1;
    std::istringstream values((*it)[3]);
    long count = 0;
    for (std::string v; values >> v;) ++count;
    const bool onPoints = static_cast<std::size_t>(it->position()) < pointData.size();
    const bool topology = name == "connectivity" || name == "offsets" || name == "types";
    if (topology) continue;
    EXPECT_EQ(count, components * (name == "Points" || onPoints ? points : cells)) << name;
    ++checked;
  }
  return checked;
}

TEST(VtkFiles, ParticlesVtuHasATupleOfEveryArrayPerParticle) {
  const RunOutcome& o = smallPile();
  const std::string text =
      textOf([&](TextStream& out) { writeParticlesVtu(out, o.particles, o.analysis); });
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
  const long n = static_cast<long>(o.particles.size());
  EXPECT_EQ(attribute(text, "NumberOfPoints"), n);
  EXPECT_EQ(attribute(text, "NumberOfCells"), n);
  EXPECT_GE(checkArrays(text, n, n), 8);
}

TEST(VtkFiles, ContactsVtuHasALineCellPerContact) {
  const RunOutcome& o = smallPile();
  const std::string text =
      textOf([&](TextStream& out) { writeContactsVtu(out, o.particles, o.contacts); });
  const long points = static_cast<long>(o.particles.size());
  const long cells = static_cast<long>(o.contacts.size());
  EXPECT_EQ(attribute(text, "NumberOfPoints"), points);
  EXPECT_EQ(attribute(text, "NumberOfCells"), cells);
  EXPECT_GE(checkArrays(text, points, cells), 2);
}

}  // namespace
}  // namespace granpile
