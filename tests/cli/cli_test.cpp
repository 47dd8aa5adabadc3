// The granpile command: exit codes, outputs, and that bad input never touches the output folder.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace granpile {
namespace {

namespace fs = std::filesystem;

// `environment`: assignments put before the command, e.g. "OMP_NUM_THREADS=2 ".
int runGranpile(const std::string& args, const std::string& environment = "") {
  const std::string cmd = environment + std::string(GRANPILE_BINARY) + " " + args + " 2>/dev/null";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string firstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("granpile_cli_" + std::to_string(::getpid()) + "_" +
                                     testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

constexpr const char* kSmallPile = "[pile]\nL = 10\n[relax]\nresidual = 1e-3\n";

TEST_F(Cli, SmallPileWritesTheDocumentedFiles) {
  const fs::path scenario = write("small.toml", kSmallPile);
  ASSERT_EQ(runGranpile("run " + scenario.string() + " --out " + (dir_ / "out").string()), 0);
  EXPECT_EQ(firstLine(dir_ / "out/particles.csv"),
            "id,layer,fixed,x,z,angle,vx,vz,Sxx,Szz,Sxz,Szx,omega,shape,diameter,volume");
  EXPECT_EQ(firstLine(dir_ / "out/contacts.csv"), "i,j,cx,cz,nx,nz,overlap,fn,area,ft,slip");
  EXPECT_EQ(firstLine(dir_ / "out/rows.csv"),
            "row,index,x,X,Sxx,Szz,Sxz,Szx,Smax,Smin,phi_deg,angle");
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_EQ(summary["n_particles"], 22);  // H = 4: 10 + 7 + 4 + 1
  EXPECT_EQ(summary["n_mobile"], 12);
  EXPECT_TRUE(summary["converged"].get<bool>());
  for (const char* key :
       {"steps", "sim_time", "wall_seconds", "ke_over_pe", "max_residual_force_over_weight",
        "row1_sum_Szz_dX", "row1_center_Sxx_over_Szz", "scenario", "version"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["scenario"]["pile"]["L"], 10);
  // No temporary files are left behind.
  for (const auto& entry : fs::directory_iterator(dir_ / "out")) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

// Off a terminal, progress lines come every 30 s by default (none in a run this short), and at
// every check with --progress-every 0: Newton's name its iteration and, before the run's own
// pile, the smaller pile it starts from.
TEST_F(Cli, ProgressLinesComeAtTheGivenIntervalAndNameNewtonsSmallerPile) {
  const fs::path scenario = write("newton.toml", "[pile]\nL = 60\n[relax]\nmethod = \"newton\"\n");
  const auto run = [&](const std::string& more) {
    const std::string cmd = std::string(GRANPILE_BINARY) + " run " + scenario.string() + " --out " +
                            (dir_ / "out").string() + more + " 2>" + (dir_ / "stderr.txt").string();
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    return readFile(dir_ / "stderr.txt");
  };
  const std::string quiet = run("");
  EXPECT_EQ(quiet.find("granpile:   "), std::string::npos) << quiet;
  const std::string every = run(" --progress-every 0 --force");
  EXPECT_NE(every.find("granpile:   smaller pile L = 30: Newton iteration    1  residual = "),
            std::string::npos)
      << every;
  EXPECT_NE(every.find("granpile:   Newton iteration    1  residual = "), std::string::npos)
      << every;
  EXPECT_LT(every.find("smaller pile L = 30"), every.find("granpile:   Newton iteration"));
}

TEST_F(Cli, SetOverridesAKey) {
  const fs::path scenario = write("small.toml", kSmallPile);
  ASSERT_EQ(
      runGranpile("run " + scenario.string() + " --set pile.L=13 --out " + (dir_ / "out").string()),
      0);
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_EQ(summary["scenario"]["pile"]["L"], 13);
}

// A run never crashes on OMP_NUM_THREADS, nor writes a garbage thread count: what is not a
// thread count is dropped with a warning, and every value runs the pile, MD and Newton alike.
TEST_F(Cli, AnyOmpNumThreadsRunsAndReportsARealThreadCount) {
  const fs::path scenario = write("small.toml", kSmallPile);
  long checked = 0;
  for (const std::string method : {"md", "newton"}) {
    for (const std::string value : {"", "abc", "0", "99999999", "1", "2"}) {
      const fs::path out = dir_ / ("out-" + method + "-" + std::to_string(checked));
      const int status = runGranpile("run " + scenario.string() + " --set relax.method='\"" +
                                         method + "\"' --out " + out.string(),
                                     "OMP_NUM_THREADS='" + value + "' ");
      ASSERT_EQ(status, 0) << "OMP_NUM_THREADS='" << value << "' " << method;
      const auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
      EXPECT_GE(summary["threads"].get<int>(), 1) << value;
      EXPECT_LE(summary["threads"].get<int>(), value == "1" ? 1 : 1024) << value;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
}

// Options: a --set before the scenario takes one value and leaves the scenario; thread counts and
// seconds out of range are refused with the range, NaN and infinity included.
TEST_F(Cli, OptionsTakeTheirOwnValuesAndRefuseWhatIsOutOfRange) {
  const fs::path scenario = write("small.toml", kSmallPile);
  ASSERT_EQ(
      runGranpile("run --set pile.L=11 " + scenario.string() + " --out " + (dir_ / "out").string()),
      0);
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_EQ(summary["scenario"]["pile"]["L"], 11);
  long checked = 0;
  for (const std::string bad : {"--threads 0", "--threads 5000", "--checkpoint-every nan",
                                "--checkpoint-every -1", "--progress-every inf"}) {
    const std::string cmd = std::string(GRANPILE_BINARY) + " run " + scenario.string() + " " + bad +
                            " --out " + (dir_ / "bad").string() + " 2>" +
                            (dir_ / "err.txt").string();
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << bad;
    const std::string err = readFile(dir_ / "err.txt");
    EXPECT_TRUE(err.find("not in range 1 to 1024") != std::string::npos ||
                err.find("must be a finite number of seconds >= 0") != std::string::npos)
        << bad << ": " << err;
    EXPECT_LT(err.size(), 200u) << bad;  // one line, no 300-digit bound
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << bad;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

// What a scenario says reaches the terminal without its control characters: an escape sequence
// in `name` is printed as \x1b, never as the byte itself.
TEST_F(Cli, ControlCharactersOfAScenarioAreNotSentToTheTerminal) {
  const fs::path scenario =
      write("named.toml", std::string("name = \"red\\u001b[31m bell\\u0007\"\n") + kSmallPile);
  const std::string cmd = std::string(GRANPILE_BINARY) + " run " + scenario.string() + " --out " +
                          (dir_ / "out").string() + " 2>" + (dir_ / "err.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string err = readFile(dir_ / "err.txt");
  EXPECT_NE(err.find("red\\x1b[31m bell\\x07"), std::string::npos) << err;
  EXPECT_EQ(err.find('\x1b'), std::string::npos);
  EXPECT_EQ(err.find('\x07'), std::string::npos);
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_EQ(summary["scenario"]["name"], "red\x1b[31m bell\x07");  // the data keeps it as given
}

// Newton stops where it no longer gets closer to a target below the forces' round-off (exit 3,
// with the reason, in about a hundred iterations rather than the step limit's millions), and
// keeps the overlap limit every method keeps (exit 4).
TEST_F(Cli, NewtonStopsWhenItStagnatesAndKeepsTheOverlapLimit) {
  const fs::path scenario = write("newton.toml", "[pile]\nL = 30\n[relax]\nmethod = \"newton\"\n");
  ASSERT_EQ(runGranpile("run " + scenario.string() + " --set relax.residual=1e-16 --out " +
                        (dir_ / "floor").string()),
            4);
  const auto floor = nlohmann::json::parse(readFile(dir_ / "floor/summary.json"));
  EXPECT_FALSE(floor["converged"].get<bool>());
  EXPECT_NE(floor["aborted"].get<std::string>().find("stopped getting closer to static"),
            std::string::npos);
  EXPECT_LT(floor["newton"]["residuals"].size(), 300u);
  ASSERT_EQ(runGranpile("run " + scenario.string() + " --set relax.abort_overlap=1e-5 --out " +
                        (dir_ / "overlap").string()),
            4);
  const auto overlap = nlohmann::json::parse(readFile(dir_ / "overlap/summary.json"));
  EXPECT_NE(overlap["aborted"].get<std::string>().find("relax.abort_overlap"), std::string::npos);
}

// An output folder never mixes two runs and a run never writes onto its inputs: an earlier run
// is refused without --force and replaced whole with it (no stale polygons.vtu), a folder of
// other files is refused and left alone, and so is a checkpoint onto the scenario.
TEST_F(Cli, OutputFoldersHoldOneRunAndInputsAreNeverOverwritten) {
  const fs::path polygons =
      write("polygons.toml",
            "[pile]\nL = 10\nshape = \"polygon\"\npolygon_size = \"inscribed\"\nangle = 15\n"
            "[contact]\ne = 1\n[relax]\nresidual = 1e-3\n");
  const fs::path disks = write("disks.toml", kSmallPile);
  const fs::path out = dir_ / "out";
  ASSERT_EQ(runGranpile("run " + polygons.string() + " --out " + out.string()), 0);
  ASSERT_TRUE(fs::exists(out / "polygons.vtu"));
  const std::string first = readFile(out / "summary.json");
  EXPECT_EQ(runGranpile("run " + disks.string() + " --out " + out.string()), 2);
  EXPECT_EQ(readFile(out / "summary.json"), first);
  ASSERT_EQ(runGranpile("run " + disks.string() + " --force --out " + out.string()), 0);
  EXPECT_FALSE(fs::exists(out / "polygons.vtu"));  // nothing of the earlier run is left
  EXPECT_NE(readFile(out / "summary.json"), first);

  const fs::path other = dir_ / "other";
  fs::create_directories(other);
  std::ofstream(other / "notes.txt") << "mine";
  EXPECT_EQ(runGranpile("run " + disks.string() + " --force --out " + other.string()), 2);
  EXPECT_EQ(readFile(other / "notes.txt"), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(other), fs::directory_iterator{}), 1);

  const std::string scenarioText = readFile(disks);
  EXPECT_EQ(runGranpile("run " + disks.string() + " --checkpoint " + disks.string() +
                        " --checkpoint-every 0 --out " + (dir_ / "fresh").string()),
            2);
  EXPECT_EQ(readFile(disks), scenarioText);
  EXPECT_FALSE(fs::exists(dir_ / "fresh"));
  EXPECT_EQ(runGranpile("run " + disks.string() + " --out /proc/no-such-folder/out"), 2);
  // A checkpoint is written by renaming a new file onto its path, which must not replace a
  // folder or a FIFO (or, run as root, a device).
  fs::create_directories(dir_ / "folder");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  for (const char* target : {"folder", "fifo"}) {
    EXPECT_EQ(runGranpile("run " + disks.string() + " --checkpoint " + (dir_ / target).string() +
                          " --checkpoint-every 0 --out " + (dir_ / "fresh").string()),
              2)
        << target;
    EXPECT_FALSE(fs::is_regular_file(dir_ / target)) << target;
  }
  // A checkpoint inside the run folder would go with the earlier run when it is replaced.
  EXPECT_EQ(runGranpile("run " + disks.string() + " --force --checkpoint " +
                        (out / "mine.gpck").string() + " --out " + out.string()),
            2);
  EXPECT_FALSE(fs::exists(out.string() + ".running"));
}

// MD that is not getting closer to static (a time step, with the check switched off, at which
// the dashpots keep the pile ringing) stops with exit 4 and the reason after
// relax.abort_stagnant_checks checks, not after the step limit.
TEST_F(Cli, MdThatDoesNotSettleStopsWithTheReason) {
  const fs::path scenario = write("ringing.toml",
                                  "[pile]\nL = 40\n[contact]\nrestitution = 0.2\n[relax]\n"
                                  "dt = 2e-6\ncheck_dt = false\n");
  ASSERT_EQ(runGranpile("run " + scenario.string() + " --out " + (dir_ / "out").string()), 4);
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_NE(summary["aborted"].get<std::string>().find("not getting closer to static"),
            std::string::npos);
  EXPECT_LT(summary["steps"].get<long>(), 100000);
}

// FIRE asked for a residual below its round-off stops the same way, long before the step limit.
TEST_F(Cli, FireBelowItsRoundOffStopsWithTheReason) {
  const fs::path scenario =
      write("floor.toml", "[pile]\nL = 20\n[relax]\nmethod = \"fire\"\nresidual = 1e-300\n");
  ASSERT_EQ(runGranpile("run " + scenario.string() + " --out " + (dir_ / "out").string()), 4);
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_NE(summary["aborted"].get<std::string>().find("not getting closer to static"),
            std::string::npos);
  EXPECT_LT(summary["steps"].get<long>(), 200000);
}

TEST_F(Cli, StepLimitWritesOutputsMarkedNotConvergedAndExits3) {
  const fs::path scenario = write("short.toml", "[pile]\nL = 10\n[relax]\nmax_steps = 50\n");
  EXPECT_EQ(runGranpile("run " + scenario.string() + " --out " + (dir_ / "out").string()), 3);
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_FALSE(summary["converged"].get<bool>());
  EXPECT_EQ(summary["steps"], 50);
}

TEST_F(Cli, BadInputExits2AndLeavesTheOutputFolderAlone) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "precious";
  const std::string bad[] = {
      "[pile]\nL = 2\n",              // too small
      "[pile]\nd0 = -1\n",            // negative size
      "[contact]\nstiffness = -3\n",  // negative k
      "[contact]\ne = 1\n",           // unsupported exponent for disks
      "[relax]\ndt = 1\n",            // unstable time step
      "[pile\nL = 10\n",              // syntax error
      "[pile]\nsize = 10\n",          // unknown key
      "[pile]\nL = \"ten\"\n",        // wrong type
  };
  for (const std::string& text : bad) {
    const fs::path scenario = write("bad.toml", text);
    EXPECT_EQ(runGranpile("run " + scenario.string() + " --out " + out.string()), 2) << text;
    EXPECT_EQ(readFile(out / "summary.json"), "precious") << text;
    EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 1) << text;
  }
  EXPECT_EQ(runGranpile("run " + (dir_ / "missing.toml").string() + " --out " +
                        (dir_ / "never").string()),
            2);
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

TEST_F(Cli, HelpListsOptionsAndScenarioKeys) {
  EXPECT_EQ(runGranpile("run --help > " + (dir_ / "help.txt").string()), 0);
  const std::string help = readFile(dir_ / "help.txt");
  EXPECT_NE(help.find("--set"), std::string::npos);
  EXPECT_NE(help.find("--resume"), std::string::npos);
  EXPECT_EQ(runGranpile("run --help-scenario > " + (dir_ / "keys.txt").string()), 0);
  const std::string keys = readFile(dir_ / "keys.txt");
  EXPECT_NE(keys.find("contact.max_overlap"), std::string::npos);
  EXPECT_NE(keys.find("in (0, 0.1]"), std::string::npos);
}

TEST_F(Cli, ScenarioDocIsUpToDate) {
  // docs/scenario.md is generated from the key declarations; regenerate it with
  //   granpile run --help-scenario-markdown > docs/scenario.md
  EXPECT_EQ(runGranpile("run --help-scenario-markdown > " + (dir_ / "scenario.md").string()), 0);
  EXPECT_EQ(readFile(dir_ / "scenario.md"),
            readFile(std::string(GRANPILE_SOURCE_DIR) + "/docs/scenario.md"))
      << "docs/scenario.md is stale";
}

}  // namespace
}  // namespace granpile
