#include "output_folder.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <string>

#include "granpile/core/errors.hpp"

namespace granpile {
namespace {

namespace fs = std::filesystem;

// What `granpile run`, `ensemble` and `plot` write into a run folder (docs/outputs.md).
const std::set<std::string> kRunFiles = {
    "particles.csv",     "contacts.csv",          "rows.csv",     "particles.vtu",
    "contacts.vtu",      "polygons.vtu",          "summary.json", "checkpoint.gpck",
    "ensemble_rows.csv", "ensemble_summary.json", "fields.csv",   "fields.vti"};

bool isRunFile(const fs::directory_entry& entry);

// An ensemble's realisation: a folder of one run's files.
bool isRealisation(const fs::directory_entry& entry) {
  if (!entry.is_directory() || !entry.path().filename().string().starts_with("realisation-")) {
    return false;
  }
  std::error_code ec;
  for (const auto& inside : fs::directory_iterator(entry.path(), ec)) {
    if (!isRunFile(inside)) return false;
  }
  return !ec;
}

bool isRunFile(const fs::directory_entry& entry) {
  if (isRealisation(entry)) return true;
  if (!entry.is_regular_file()) return false;
  const std::string name = entry.path().filename().string();
  const std::string ext = entry.path().extension().string();
  // Figures of `granpile plot`, and the temporaries of an interrupted atomic write.
  return kRunFiles.contains(name) || ext == ".png" || ext == ".svg" ||
         name.find(".tmp.") != std::string::npos;
}

bool isInput(const fs::path& path, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  return std::any_of(inputs.begin(), inputs.end(),
                     [&](const fs::path& input) { return fs::equivalent(path, input, ec); });
}

// The run's files in `dir` (a folder), or throws where it holds anything else.
std::vector<fs::path> runFilesIn(const fs::path& dir, const fs::path& shown) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!isRunFile(entry)) {
      throw InputError(fmt::format(
          "--out {}: {} is not empty and is not a granpile run's (it holds '{}'): give a new or "
          "empty folder",
          shown.string(), dir.string(), entry.path().filename().string()));
    }
    files.push_back(entry.path());
  }
  return files;
}

// Removes the run files in `dir` but `inputs`, then `dir` itself if that left it empty; returns
// whether it did. Never throws: it tidies up after a run.
bool removeRun(const fs::path& dir, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (isRunFile(entry) && !isInput(entry.path(), inputs)) fs::remove_all(entry.path(), ec);
  }
  return fs::remove(dir, ec);  // fails, leaving it, when it is not empty
}

void checkWritable(const fs::path& dir, const fs::path& shown) {
  const fs::path probe = dir / fmt::format(".granpile-write-test.{}", ::getpid());
  const bool written = static_cast<bool>(std::ofstream(probe) << "x");
  std::error_code ec;
  fs::remove(probe, ec);
  if (!written) {
    throw InputError(fmt::format("--out {}: cannot write into {}", shown.string(), dir.string()));
  }
}

// `dir` with its links resolved, absolute and without a trailing separator, so that it has a
// name of its own to put beside it.
fs::path resolved(const fs::path& dir) {
  if (dir.empty()) throw InputError("--out needs a folder's path");
  std::error_code ec;
  fs::path full = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (ec) throw InputError(fmt::format("--out {}: {}", dir.string(), ec.message()));
  if (!full.has_filename()) full = full.parent_path();
  return full;
}

// A file's inode number (0 when it does not exist): a file written anew (atomic_file.hpp
// writes a temporary and renames it) has another.
unsigned long inodeOf(const fs::path& file) {
  struct stat s {};
  return ::stat(file.c_str(), &s) == 0 ? static_cast<unsigned long>(s.st_ino) : 0UL;
}

fs::path beside(const fs::path& dir, const char* suffix) {
  return dir.parent_path() / (dir.filename().string() + suffix);
}

}  // namespace

OutputFolder::OutputFolder(fs::path dir, bool replace, const std::vector<fs::path>& inputs)
    : dir_(std::move(dir)),
      target_(resolved(dir_)),
      staging_(beside(target_, ".running")),
      replaced_(beside(target_, ".replaced")),
      inputs_(inputs) {
  std::error_code ec;
  for (const fs::path& folder : {target_, staging_, replaced_}) {
    if (fs::exists(fs::symlink_status(folder, ec)) && !fs::is_directory(folder, ec)) {
      throw InputError(
          fmt::format("--out {}: {} exists and is not a folder", dir_.string(), folder.string()));
    }
  }
  if (fs::is_directory(target_, ec)) {
    if (!runFilesIn(target_, dir_).empty() && !replace) {
      throw InputError(fmt::format(
          "--out {}: the folder holds an earlier run: give --force to replace it, or another "
          "folder",
          dir_.string()));
    }
    checkWritable(target_, dir_);  // so that the earlier run's files can be removed at the end
  }
  // Left by a replacement that was cut short: the earlier run, superseded.
  if (fs::is_directory(replaced_, ec)) {
    runFilesIn(replaced_, dir_);
    if (!replace || !removeRun(replaced_, {})) {
      throw InputError(fmt::format(
          "--out {}: {} holds a run that an interrupted replacement left: give --force to remove "
          "it",
          dir_.string(), replaced_.string()));
    }
  }
  if (fs::is_directory(staging_, ec)) {
    const std::vector<fs::path> files = runFilesIn(staging_, dir_);
    const bool resuming = std::any_of(files.begin(), files.end(),
                                      [&](const fs::path& f) { return isInput(f, inputs_); });
    if (!resuming && !replace) {
      throw InputError(fmt::format(
          "--out {}: {} is in use by another run, or holds a run that was killed (resume its "
          "checkpoint.gpck with --resume, or give --force to discard it)",
          dir_.string(), staging_.string()));
    }
    for (const fs::path& file : files) {
      if (!isInput(file, inputs_)) {
        fs::remove_all(file);
      } else {
        stagedInputs_.emplace_back(file, inodeOf(file));
      }
    }
  } else {
    fs::create_directories(staging_.parent_path(), ec);
    if (ec || !fs::create_directory(staging_, ec)) {
      throw InputError(fmt::format("--out {}: cannot create {} ({})", dir_.string(),
                                   staging_.string(), ec.message()));
    }
  }
  try {
    checkWritable(staging_, dir_);
  } catch (const InputError&) {
    fs::remove(staging_, ec);  // if it is empty
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_) removeRun(staging_, inputs_);
}

void OutputFolder::commit() {
  std::error_code ec;
  for (const auto& [file, inode] : stagedInputs_) {
    if (inodeOf(file) == inode) fs::remove(file, ec);
  }
  const bool earlier = fs::exists(target_, ec);
  if (earlier) {
    fs::rename(target_, replaced_, ec);
    if (ec) {
      throw OutputError(fmt::format("{}: cannot move the earlier run aside to {} ({})",
                                    dir_.string(), replaced_.string(), ec.message()));
    }
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code back;
    if (earlier) fs::rename(replaced_, target_, back);
    throw OutputError(fmt::format("{}: cannot move the run in from {} ({})", dir_.string(),
                                  staging_.string(), ec.message()));
  }
  committed_ = true;
  if (earlier && !removeRun(replaced_, {})) {
    fmt::print(stderr, "granpile: warning: kept {}: it holds files that are not a run's\n",
               replaced_.string());
  }
}

void refuseWritingOnto(const fs::path& output, const std::vector<fs::path>& inputs,
                       const char* option) {
  if (isInput(output, inputs)) {
    throw InputError(
        fmt::format("{} {}: is an input of the run; give another file", option, output.string()));
  }
}

}  // namespace granpile
