// The library's includes follow the module order of ARCHITECTURE.md's table, which lists the
// modules from the bottom up: a file of the k-th module includes the modules 0..k alone.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace granpile {
namespace {

const std::filesystem::path kSource = GRANPILE_SOURCE_DIR;

// The modules of ARCHITECTURE.md's table ("| `name/` | job |" rows), in their order.
std::vector<std::string> declaredModules() {
  std::ifstream in(kSource / "ARCHITECTURE.md");
  const std::regex row(R"(^\| `([a-z_]+)/` \|)");
  std::vector<std::string> modules;
  std::smatch m;
  for (std::string line; std::getline(in, line);) {
    if (std::regex_search(line, m, row)) modules.push_back(m[1]);
  }
  return modules;
}

long rank(const std::vector<std::string>& modules, const std::string& name) {
  const auto it = std::find(modules.begin(), modules.end(), name);
  return it == modules.end() ? -1 : it - modules.begin();
}

TEST(Architecture, EveryLibraryFolderIsADeclaredModule) {
  const std::vector<std::string> modules = declaredModules();
  ASSERT_GE(modules.size(), 10u) << "ARCHITECTURE.md's module table was not found";
  long folders = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "src/granpile")) {
    if (!entry.is_directory()) continue;
    ++folders;
    EXPECT_GE(rank(modules, entry.path().filename().string()), 0)
        << entry.path() << " is not a module of ARCHITECTURE.md's table";
  }
  EXPECT_GE(folders, 10);
}

TEST(Architecture, IncludesPointOnlyDown) {
  const std::vector<std::string> modules = declaredModules();
  const std::regex include(R"(^#include "granpile/([a-z_]+)/)");
  long checked = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(kSource / "src/granpile")) {
    if (!entry.is_regular_file()) continue;
    const std::filesystem::path relative =
        std::filesystem::relative(entry.path(), kSource / "src/granpile");
    const std::string module = relative.begin()->string();
    const long own = rank(modules, module);
    std::ifstream in(entry.path());
    std::smatch m;
    for (std::string line; std::getline(in, line);) {
      if (!std::regex_search(line, m, include)) continue;
      ++checked;
      const long target = rank(modules, m[1]);
      EXPECT_GE(target, 0) << relative << " includes the undeclared module " << m[1];
      EXPECT_LE(target, own) << relative << " (module " << module << ") includes " << m[1]
                             << ", which ARCHITECTURE.md lists below it";
    }
  }
  EXPECT_GT(checked, 100) << "too few includes read: is GRANPILE_SOURCE_DIR right?";
}

}  // namespace
}  // namespace granpile
