// Atomic writes: the file appears whole under its name or not at all, and a failed write leaves
// the earlier file and no temporary behind.

#include "granpile/io/atomic_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "granpile/core/errors.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

std::string contentOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

long filesIn(const fs::path& dir) {
  long n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, ReplacesAFileWhole) {
  const fs::path dir = fs::path(testing::TempDir()) / "atomic_replace";
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeFileAtomically(dir / "a.txt", "first");
  writeFileAtomically(dir / "a.txt", "second, longer");
  EXPECT_EQ(contentOf(dir / "a.txt"), "second, longer");
  EXPECT_EQ(filesIn(dir), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, AFailedWriteLeavesTheEarlierFileAndNoTemporary) {
  const fs::path dir = fs::path(testing::TempDir()) / "atomic_failure";
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeFileAtomically(dir / "a.txt", "kept");
  EXPECT_THROW(writeFileAtomically(dir / "a.txt",
                                   [](std::ostream& out) {
                                     out << "half of it";
                                     throw std::runtime_error("formatting failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(contentOf(dir / "a.txt"), "kept");
  EXPECT_EQ(filesIn(dir), 1);
  EXPECT_THROW(writeFileAtomically(dir / "no-such-folder" / "b.txt", "x"), OutputError);
  EXPECT_EQ(filesIn(dir), 1);
  // A folder in the file's place: the rename fails, and the message says why.
  fs::create_directories(dir / "c.txt" / "inside");
  try {
    writeFileAtomically(dir / "c.txt", "x");
    ADD_FAILURE() << "a file renamed onto a folder";
  } catch (const OutputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("cannot rename into place"));
    EXPECT_THAT(e.what(), testing::Not(testing::HasSubstr("Success")));
  }
  EXPECT_EQ(filesIn(dir), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granpile
