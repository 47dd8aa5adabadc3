#pragma once
// Helpers for tests that run the granpile command: a scratch folder per test, and running the
// binary with its exit status and stderr.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace granpile::testing_cli {

namespace fs = std::filesystem;

/// Exit status and stderr of one granpile invocation.
struct Invocation {
  int status = -1;
  std::string stderrText;
};

inline std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the shell command `command`, capturing stderr into `errFile`.
inline Invocation runCommand(const std::string& command, const fs::path& errFile) {
  const std::string cmd = command + " 2>" + errFile.string() + " >/dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readFile(errFile)};
}

/// Runs `granpile ARGS`, capturing stderr into `errFile`.
inline Invocation runGranpile(const std::string& args, const fs::path& errFile) {
  return runCommand(std::string(GRANPILE_BINARY) + " " + args, errFile);
}

/// Runs `mpirun -np RANKS granpile ARGS` (OpenMPI's, allowed to run as root and on more ranks
/// than cores), capturing stderr into `errFile`.
inline Invocation runGranpileOnRanks(int ranks, const std::string& args, const fs::path& errFile) {
  return runCommand("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " +
                        std::string(GRANPILE_MPIEXEC) + " --oversubscribe -np " +
                        std::to_string(ranks) + " " + GRANPILE_BINARY + " " + args,
                    errFile);
}

/// A test fixture with its own scratch folder.
class CliTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("granpile_" + std::to_string(::getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  Invocation granpile(const std::string& args) { return runGranpile(args, dir_ / "stderr.txt"); }
  /// `granpile ARGS` on `ranks` MPI ranks.
  Invocation granpileOnRanks(int ranks, const std::string& args) {
    return runGranpileOnRanks(ranks, args, dir_ / "stderr.txt");
  }
  fs::path dir_;
};

}  // namespace granpile::testing_cli
