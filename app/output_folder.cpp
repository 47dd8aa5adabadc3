#include "output_folder.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <string>

#include "granpile/core/errors.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

// What `granpile run` and `granpile plot` write into a run folder (docs/outputs.md).
const std::set<std::string> kRunFiles = {"particles.csv", "contacts.csv",   "rows.csv",
                                         "particles.vtu", "contacts.vtu",   "polygons.vtu",
                                         "summary.json",  "checkpoint.gpck"};

bool isRunFile(const fs::directory_entry& entry) {
  if (!entry.is_regular_file()) return false;
  const std::string name = entry.path().filename().string();
  const std::string ext = entry.path().extension().string();
  // Figures of `granpile plot`, and the temporaries of an interrupted atomic write.
  return kRunFiles.contains(name) || ext == ".png" || ext == ".svg" ||
         name.find(".tmp.") != std::string::npos;
}

bool isInput(const fs::path& path, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  for (const fs::path& input : inputs) {
    if (fs::equivalent(path, input, ec)) return true;
  }
  return false;
}

// The run's files in `dir`, or throws where it holds anything else.
std::vector<fs::path> earlierRun(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!isRunFile(entry)) {
      throw InputError(fmt::format(
          "--out {}: the folder is not empty and is not a granpile run's (it holds '{}'): give a "
          "new or empty folder",
          dir.string(), entry.path().filename().string()));
    }
    files.push_back(entry.path());
  }
  return files;
}

void checkWritable(const fs::path& dir) {
  const fs::path probe = dir / fmt::format(".granpile-write-test.{}", ::getpid());
  const bool written = static_cast<bool>(std::ofstream(probe) << "x");
  std::error_code ec;
  fs::remove(probe, ec);
  if (!written)
    throw InputError(fmt::format("--out {}: cannot write into the folder", dir.string()));
}

}  // namespace

void prepareOutputFolder(const fs::path& dir, bool replace, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("--out {}: exists and is not a folder", dir.string()));
  }
  if (fs::is_directory(dir, ec)) {
    const std::vector<fs::path> files = earlierRun(dir);
    if (!files.empty() && !replace) {
      throw InputError(fmt::format(
          "--out {}: the folder holds an earlier run: give --force to replace it, or another "
          "folder",
          dir.string()));
    }
    for (const fs::path& file : files) {
      if (!isInput(file, inputs)) fs::remove(file);
    }
  }
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(
        fmt::format("--out {}: cannot create the folder ({})", dir.string(), ec.message()));
  }
  checkWritable(dir);
}

void refuseWritingOnto(const fs::path& output, const std::vector<fs::path>& inputs,
                       const char* option) {
  if (isInput(output, inputs)) {
    throw InputError(
        fmt::format("{} {}: is an input of the run; give another file", option, output.string()));
  }
}

}  // namespace granpile
