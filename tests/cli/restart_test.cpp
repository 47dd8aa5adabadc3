// Runs cut short: blow-ups abort with a reason and a loadable checkpoint; a run killed at a
// random moment and resumed ends bit for bit where the uninterrupted run ends; signals write a
// checkpoint; bad checkpoints are refused. And a run is deterministic.

#include <fcntl.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "cli_support.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/io/checkpoint.hpp"

extern char** environ;

namespace granpile::testing_cli {
namespace {

using testing::HasSubstr;
using testing::Not;

// Long enough (a few seconds) to be interrupted; small enough for the test suite.
constexpr const char* kSlowPile = "[pile]\nL = 150\n[relax]\nresidual = 1e-8\nke_over_pe = 1e-16\n";
constexpr const char* kOutputs[] = {"particles.csv", "contacts.csv", "rows.csv", "particles.vtu",
                                    "contacts.vtu"};

nlohmann::json summaryWithoutRunEnvironment(const fs::path& dir) {
  auto summary = nlohmann::json::parse(readFile(dir / "summary.json"));
  summary.erase("wall_seconds");  // how long and on how many threads it ran,
  summary.erase("threads");       // not what it computed
  if (summary["newton"].is_object()) {
    for (auto& pile : summary["newton"]["coarse_piles"]) pile.erase("seconds");
  }
  return summary;
}

void expectSameOutputs(const fs::path& a, const fs::path& b) {
  for (const char* name : kOutputs) {
    EXPECT_TRUE(readFile(a / name) == readFile(b / name)) << name << " differs";
  }
  EXPECT_EQ(summaryWithoutRunEnvironment(a), summaryWithoutRunEnvironment(b));
}

// Starts granpile in the background; returns its pid.
pid_t spawnGranpile(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {GRANPILE_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, GRANPILE_BINARY, &actions, nullptr, cargv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Waits up to a minute for `path` to exist.
bool waitFor(const fs::path& path) {
  for (int k = 0; k < 12000; ++k) {
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

int waitStatus(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

class Restart : public CliTest {
 protected:
  void killAndResume(const std::string& scenarioText);
};

TEST_F(Restart, BlowUpAbortsWithReasonOutputsAndALoadableCheckpoint) {
  // A time step 20x the stability limit, let through on purpose.
  write("boom.toml", "[pile]\nL = 20\n[relax]\ncheck_dt = false\ndt = 1e-4\n");
  const Invocation r =
      granpile("run " + (dir_ / "boom.toml").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 4) << r.stderrText;
  const auto summary = nlohmann::json::parse(readFile(dir_ / "out/summary.json"));
  EXPECT_FALSE(summary["converged"].get<bool>());
  const std::string reason = summary["aborted"].get<std::string>();
  EXPECT_THAT(reason, HasSubstr("step "));
  EXPECT_THAT(reason, HasSubstr("particle"));
  EXPECT_THAT(reason, HasSubstr("time step is probably too large"));
  EXPECT_THAT(r.stderrText, HasSubstr(reason));
  // Resuming would blow up again: the checkpoint is offered for inspection, not to continue.
  EXPECT_THAT(r.stderrText, HasSubstr("resumed, it would end the same way"));
  EXPECT_THAT(r.stderrText, Not(HasSubstr("continue with")));
  const Checkpoint c = readCheckpoint(dir_ / "out/checkpoint.gpck");
  EXPECT_EQ(c.state.step, summary["steps"].get<long>());
  EXPECT_THAT(c.scenarioText, HasSubstr("dt = 1e-4"));
}

TEST_F(Restart, KilledAndResumedRunEndsBitForBitLikeTheUninterruptedOne) {
  killAndResume(kSlowPile);
}

// With friction the contacts' springs are part of the state: a resumed run finds them as the
// killed one left them.
TEST_F(Restart, AKilledAndResumedFrictionalRunEndsBitForBitLikeTheUninterruptedOne) {
  killAndResume(std::string(kSlowPile) + "[contact]\nfriction = 0.5\n");
}

void Restart::killAndResume(const std::string& scenarioText) {
  const fs::path scenario = write("slow.toml", scenarioText);
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "whole").string()).status, 0);

  // Killed at a random moment once a first checkpoint exists (start-up takes much longer under
  // the sanitizers than in a release build).
  std::random_device seed;
  std::uniform_int_distribution<int> delayMs(0, 600);
  const int delay = delayMs(seed);
  const pid_t pid = spawnGranpile({"run", scenario.string(), "--out", (dir_ / "killed").string(),
                                   "--checkpoint-every", "0.05"});
  ASSERT_TRUE(waitFor(dir_ / "killed.running/checkpoint.gpck")) << "no checkpoint after a minute";
  std::this_thread::sleep_for(std::chrono::milliseconds(delay));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const int status = waitStatus(pid);
  ASSERT_TRUE(WIFSIGNALED(status))
      << "the run finished before it was killed, " << delay << " ms after its first checkpoint";
  // The killed run never reached its folder; its staging folder holds its last checkpoint.
  EXPECT_FALSE(fs::exists(dir_ / "killed"));
  EXPECT_FALSE(fs::exists(dir_ / "killed.running/summary.json"));

  // A new run into that folder is refused (the killed run's checkpoint is not thrown away)...
  const Invocation again =
      granpile("run " + scenario.string() + " --out " + (dir_ / "killed").string());
  EXPECT_EQ(again.status, 2);
  EXPECT_THAT(again.stderrText, HasSubstr("holds a run that was killed"));
  // ... and resuming the checkpoint continues the run there, leaving one complete run.
  const Invocation resumed =
      granpile("run --resume " + (dir_ / "killed.running/checkpoint.gpck").string() + " --out " +
               (dir_ / "killed").string());
  ASSERT_EQ(resumed.status, 0) << resumed.stderrText;
  EXPECT_THAT(resumed.stderrText, HasSubstr("resuming at step"));
  expectSameOutputs(dir_ / "whole", dir_ / "killed");
  EXPECT_FALSE(fs::exists(dir_ / "killed.running"));
  EXPECT_FALSE(fs::exists(dir_ / "killed/checkpoint.gpck"));  // superseded by the static state
}

// Starts a slow run into `out`, sends `signal` 300 ms after it created its staging folder (its
// handlers are installed by then), and checks that it stops with 128 + signal and outputs
// marked as interrupted; returns their summary.
nlohmann::json interruptedRun(const fs::path& scenario, const fs::path& out, int signal,
                              const std::string& name) {
  const pid_t pid = spawnGranpile({"run", scenario.string(), "--out", out.string()});
  EXPECT_TRUE(waitFor(out.string() + ".running")) << "the run never created its staging folder";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(kill(pid, signal), 0);
  const int status = waitStatus(pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
  auto summary = nlohmann::json::parse(readFile(out / "summary.json"));
  EXPECT_FALSE(summary["converged"].get<bool>());
  EXPECT_THAT(summary["aborted"].get<std::string>(), HasSubstr("interrupted by " + name));
  return summary;
}

TEST_F(Restart, SigtermWritesCheckpointAndOutputsThenResumes) {
  const fs::path scenario = write("slow.toml", kSlowPile);
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "whole").string()).status, 0);
  interruptedRun(scenario, dir_ / "stopped", SIGTERM, "SIGTERM");
  ASSERT_EQ(granpile("run --resume " + (dir_ / "stopped/checkpoint.gpck").string() + " --out " +
                     (dir_ / "resumed").string())
                .status,
            0);
  expectSameOutputs(dir_ / "whole", dir_ / "resumed");
}

// A run whose files cannot be written (here its staging folder is removed while it runs) ends
// with exit 5 and leaves the earlier run in its folder as it was, and no half-written one.
TEST_F(Restart, AFailedWriteLeavesTheEarlierRunAsItWas) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(
      granpile("run " + write("small.toml", "[pile]\nL = 10\n").string() + " --out " + out.string())
          .status,
      0);
  const std::string earlier = readFile(out / "summary.json");
  const fs::path staging = out.string() + ".running";
  const pid_t pid = spawnGranpile(
      {"run", write("slow.toml", kSlowPile).string(), "--out", out.string(), "--force"});
  ASSERT_TRUE(waitFor(staging)) << "the run never created its staging folder";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  fs::remove_all(staging);
  const int status = waitStatus(pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 5);
  EXPECT_EQ(readFile(out / "summary.json"), earlier);
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}),
            std::ssize(kOutputs) + 1);  // the earlier run's files, and nothing else
  EXPECT_FALSE(fs::exists(staging));
}

TEST_F(Restart, SigintWritesCheckpointAndOutputsAndExits130) {
  const fs::path scenario = write("slow.toml", kSlowPile);
  const auto summary = interruptedRun(scenario, dir_ / "stopped", SIGINT, "SIGINT");
  EXPECT_EQ(readCheckpoint(dir_ / "stopped/checkpoint.gpck").state.step,
            summary["steps"].get<long>());
}

// A run at its step limit writes a checkpoint that continues with a higher limit (the one key
// --set may change on a resumed run) and ends bit for bit where a run with that limit ends; the
// end of the gravity ramp is reported once, at its step, whether the run resumed before it or
// after it (L = 10: gravity is at full strength after 200 steps).
TEST_F(Restart, AStepLimitedRunContinuesWithAHigherLimit) {
  const fs::path scenario = write("short.toml", "[pile]\nL = 10\n");
  const Invocation whole =
      granpile("run " + scenario.string() + " --out " + (dir_ / "whole").string());
  ASSERT_EQ(whole.status, 0) << whole.stderrText;
  ASSERT_THAT(whole.stderrText, HasSubstr("gravity at full strength after 200 steps"));
  for (const long limit : {100L, 300L}) {
    const fs::path cut = dir_ / fmt::format("cut{}", limit);
    const Invocation r = granpile(fmt::format("run {} --set relax.max_steps={} --out {}",
                                              scenario.string(), limit, cut.string()));
    ASSERT_EQ(r.status, 3) << r.stderrText;
    EXPECT_THAT(r.stderrText, HasSubstr(fmt::format("--set relax.max_steps={}", 2 * limit)));
    const fs::path resumedDir = dir_ / fmt::format("resumed{}", limit);
    const Invocation resumed =
        granpile(fmt::format("run --resume {} --set relax.max_steps=2000000 --out {}",
                             (cut / "checkpoint.gpck").string(), resumedDir.string()));
    ASSERT_EQ(resumed.status, 0) << resumed.stderrText;
    EXPECT_EQ(resumed.stderrText.find("gravity at full strength") != std::string::npos, limit < 200)
        << resumed.stderrText;
    if (limit < 200) {
      EXPECT_THAT(resumed.stderrText, HasSubstr("gravity at full strength after 200 steps"));
    }
    expectSameOutputs(dir_ / "whole", resumedDir);
  }
}

TEST_F(Restart, AResumedRunMayOnlyRaiseItsStepLimit) {
  const fs::path scenario = write("short.toml", "[pile]\nL = 10\n[relax]\nmax_steps = 300\n");
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "a").string()).status, 3);
  const std::string checkpoint = (dir_ / "a/checkpoint.gpck").string();
  const Invocation other =
      granpile("run --resume " + checkpoint + " --set pile.L=5 --out " + (dir_ / "b").string());
  EXPECT_EQ(other.status, 2);
  EXPECT_THAT(other.stderrText, HasSubstr("--set pile.L=5: a resumed run continues its "
                                          "checkpoint's scenario; only relax.max_steps"));
  const Invocation lower = granpile("run --resume " + checkpoint +
                                    " --set relax.max_steps=200 --out " + (dir_ / "b").string());
  EXPECT_EQ(lower.status, 2);
  EXPECT_THAT(lower.stderrText, HasSubstr("the checkpoint is at step 300 already"));
  EXPECT_FALSE(fs::exists(dir_ / "b"));
}

// A checkpoint whose scenario was changed after its state was saved (another L, another d0) is
// refused as bad input, naming it, instead of running the state on another pile.
TEST_F(Restart, ACheckpointWhoseScenarioChangedIsRefused) {
  write("short.toml", "[pile]\nL = 10\n[relax]\nmax_steps = 300\n");
  ASSERT_EQ(granpile("run " + (dir_ / "short.toml").string() + " --out " + (dir_ / "a").string() +
                     " --checkpoint-every 0")
                .status,
            3);
  const Checkpoint saved = readCheckpoint(dir_ / "a/checkpoint.gpck");
  ASSERT_NE(saved.pile, 0u);
  long checked = 0;
  for (const std::string& changed :
       {std::string("[pile]\nL = 11\n[relax]\nmax_steps = 300\n"),
        std::string("[pile]\nL = 10\nd0 = 2e-3\n[relax]\nmax_steps = 300\n")}) {
    Checkpoint edited = saved;
    edited.scenarioText = changed;
    const fs::path file = dir_ / "edited.gpck";
    writeCheckpoint(file, edited);
    const Invocation r =
        granpile("run --resume " + file.string() + " --out " + (dir_ / "resumed").string());
    EXPECT_EQ(r.status, 2) << changed << r.stderrText;
    EXPECT_THAT(r.stderrText, HasSubstr("does not belong to the pile its scenario plans"));
    EXPECT_FALSE(fs::exists(dir_ / "resumed"));
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

TEST_F(Restart, BadCheckpointsAreRefused) {
  write("short.toml", "[pile]\nL = 10\n[relax]\nmax_steps = 300\n");
  ASSERT_EQ(granpile("run " + (dir_ / "short.toml").string() + " --out " + (dir_ / "a").string() +
                     " --checkpoint-every 0")
                .status,
            3);
  const std::string good = readFile(dir_ / "a/checkpoint.gpck");
  ASSERT_GT(good.size(), 100u);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  std::string version = good;
  version[8] = 99;
  const struct {
    const char* what;
    std::string bytes;
    const char* expected;
  } cases[] = {
      {"corrupt", flipped, "checksum mismatch"},
      {"truncated", good.substr(0, good.size() - 17), "truncated checkpoint"},
      {"version", version, "checkpoint format version 99"},
      {"not a checkpoint", "[pile]\nL = 10\n", "not a granpile checkpoint"},
      {"empty", "", "not a granpile checkpoint"},
  };
  for (const auto& c : cases) {
    const fs::path file = write("bad.gpck", c.bytes);
    const Invocation r =
        granpile("run --resume " + file.string() + " --out " + (dir_ / "never").string());
    EXPECT_EQ(r.status, 2) << c.what;
    EXPECT_THAT(r.stderrText, HasSubstr("bad.gpck")) << c.what;
    EXPECT_THAT(r.stderrText, HasSubstr(c.expected)) << c.what;
    EXPECT_FALSE(fs::exists(dir_ / "never")) << c.what;
  }
  EXPECT_EQ(granpile("run --resume " + (dir_ / "missing.gpck").string() + " --out " +
                     (dir_ / "never").string())
                .status,
            2);
}

TEST_F(Restart, SameScenarioGivesBitIdenticalOutputs) {
  const fs::path scenario = write("pile.toml", "[pile]\nL = 40\n[contact]\ne = 0.5\n");
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "one").string()).status, 0);
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "two").string()).status, 0);
  expectSameOutputs(dir_ / "one", dir_ / "two");
}

TEST_F(Restart, OneAndTwoThreadsGiveBitIdenticalOutputs) {
  // Large enough (10542 particles, 31k pairs) that every loop runs threaded; 3000 steps, so it
  // ends at the step limit (exit 3) with the contact network still forming.
  const fs::path scenario = write("pile.toml", "[pile]\nL = 250\n[relax]\nmax_steps = 3000\n");
  ASSERT_EQ(
      granpile("run " + scenario.string() + " --threads 1 --out " + (dir_ / "one").string()).status,
      3);
  ASSERT_EQ(
      granpile("run " + scenario.string() + " --threads 2 --out " + (dir_ / "two").string()).status,
      3);
  expectSameOutputs(dir_ / "one", dir_ / "two");
  const auto summary = nlohmann::json::parse(readFile(dir_ / "two/summary.json"));
  EXPECT_EQ(summary["threads"], 2);
}

// Newton, from the smaller piles L = 31, 62 and 125: the same static state, bit for bit, with
// either factorisation ("auto" takes the supernodal one for L = 250, the simplicial one below).
TEST_F(Restart, NewtonGivesBitIdenticalOutputsOnOneAndTwoThreads) {
  for (const char* factorisation : {"simplicial", "supernodal"}) {
    const std::string name = factorisation;
    const fs::path scenario =
        write(name + ".toml", fmt::format("[pile]\nL = 250\n[relax]\nmethod = \"newton\"\n"
                                          "residual = 1e-10\nfactorisation = \"{}\"\n",
                                          factorisation));
    for (const char* threads : {"1", "2"}) {
      ASSERT_EQ(granpile("run " + scenario.string() + " --threads " + threads + " --out " +
                         (dir_ / (name + threads)).string())
                    .status,
                0);
    }
    expectSameOutputs(dir_ / (name + "1"), dir_ / (name + "2"));
    const auto summary = nlohmann::json::parse(readFile(dir_ / (name + "2/summary.json")));
    EXPECT_EQ(summary["newton"]["coarse_piles"].size(), 3U);
    EXPECT_EQ(summary["newton"]["factorisation"], factorisation);
  }
}

}  // namespace
}  // namespace granpile::testing_cli
