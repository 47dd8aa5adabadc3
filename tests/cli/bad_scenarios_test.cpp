// Table of malformed scenarios: each exits 2, names the offending key (or file and line) in one
// line on stderr, and leaves the output folder exactly as it was.

#include <gmock/gmock.h>
#include <sys/stat.h>

#include <chrono>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace granpile::testing_cli {
namespace {

struct BadScenario {
  const char* what;
  std::string text;
  std::string expected;   // must appear in the error message
  std::string args = {};  // extra command-line arguments
};

const std::vector<BadScenario>& badScenarios() {
  static const std::vector<BadScenario> cases = {
      {"syntax: unclosed table", "[pile\nL = 10\n", "bad.toml:1:"},
      {"syntax: double equals", "[pile]\nL = = 10\n", "bad.toml:2:"},
      {"syntax: unterminated string", "name = \"pile\n", "bad.toml:1:"},
      {"syntax: duplicate key", "[pile]\nL = 10\nL = 12\n", "bad.toml:3:"},
      {"unknown key", "[pile]\nsize = 10\n", "unknown key 'pile.size'"},
      {"unknown table", "[grains]\nd0 = 1e-3\n", "unknown key 'grains.d0'"},
      {"misspelt key", "[contact]\nstifness = 1e4\n", "did you mean 'contact.stiffness'"},
      {"misspelt table", "[contakt]\ne = 0\n", "did you mean 'contact.e'"},
      {"key in the wrong table", "[pile]\ne = 0.5\n", "did you mean 'contact.e'"},
      {"wrong type: string for integer", "[pile]\nL = \"ten\"\n", "pile.L must be an integer"},
      {"wrong type: float for integer", "[pile]\nL = 10.5\n", "pile.L must be an integer"},
      {"wrong type: bool for number", "[pile]\nd0 = true\n", "pile.d0 must be a number"},
      {"wrong type: array", "[pile]\nd0 = [1e-3]\n", "pile.d0 must be a number"},
      {"wrong type: number for string", "name = 3\n", "name must be a string"},
      {"NaN", "[pile]\nd0 = nan\n", "pile.d0 must be a number"},
      {"infinity", "[gravity]\ng = inf\n", "gravity.g must be a number"},
      {"negative infinity", "[contact]\nstiffness = -inf\n", "contact.stiffness"},
      {"L too small", "[pile]\nL = 3\n", "pile.L must be in [4, 10000]"},
      {"L negative", "[pile]\nL = -100\n", "pile.L"},
      {"zero diameter", "[pile]\nd0 = 0\n", "pile.d0 must be > 0"},
      {"negative diameter", "[pile]\nd0 = -1.5e-3\n", "pile.d0 must be > 0"},
      {"zero density", "[pile]\ndensity = 0\n", "pile.density must be > 0"},
      {"negative thickness", "[pile]\nthickness = -1\n", "pile.thickness"},
      {"bottom spacing too wide", "[pile]\nbottom_spacing = 4e-3\n", "pile.bottom_spacing"},
      {"negative stiffness", "[contact]\nstiffness = -3\n", "contact.stiffness must be > 0"},
      {"unsupported exponent 2", "[contact]\ne = 2\n", "contact.e must be one of"},
      {"polygon law on disks", "[contact]\ne = 1\n", "set pile.shape = \"polygon\""},
      {"disk law on polygons", "[pile]\nshape = \"polygon\"\n", "contact.e must be 1"},
      {"unknown shape", "[pile]\nshape = \"square\"\n", "pile.shape must be \"disk\" or"},
      {"polygon key for disks", "[pile]\nsides = 6\n", "pile.sides applies to pile.shape"},
      {"too few sides", "[pile]\nshape = \"polygon\"\nsides = 2\n[contact]\ne = 1\n",
       "pile.sides must be in [3, 64]"},
      {"unknown size convention",
       "[pile]\nshape = \"polygon\"\npolygon_size = \"middle\"\n[contact]\ne = 1\n",
       "pile.polygon_size must be"},
      {"overlapping polygons",
       "[pile]\nshape = \"polygon\"\npolygon_size = \"inscribed\"\n[contact]\ne = 1\n",
       "overlap their neighbours"},
      {"disk stiffness for polygons",
       "[pile]\nshape = \"polygon\"\n[contact]\ne = 1\nstiffness = 1e6\n",
       "polygons take contact.modulus"},
      {"modulus and max_overlap",
       "[pile]\nshape = \"polygon\"\n[contact]\ne = 1\nmodulus = 1e6\nmax_overlap = 1e-4\n",
       "contradicts contact.modulus"},
      {"newton for polygons",
       "[pile]\nshape = \"polygon\"\n[contact]\ne = 1\n[relax]\nmethod = \"newton\"\n",
       "handles the disk laws"},
      {"modulus too soft", "[pile]\nshape = \"polygon\"\n[contact]\ne = 1\nmodulus = 1e-3\n",
       "is too soft"},
      {"unsupported exponent 0.25", "[contact]\ne = 0.25\n", "contact.e must be one of"},
      {"overlap too large", "[contact]\nmax_overlap = 0.5\n", "contact.max_overlap"},
      {"restitution above one", "[contact]\nrestitution = 1.2\n", "contact.restitution"},
      {"restitution zero", "[contact]\nrestitution = 0\n", "contact.restitution"},
      {"negative damping", "[contact]\ndamping = -0.1\n", "contact.damping must be >= 0"},
      {"damping ratio one", "[contact]\ndamping_ratio = 1\n", "contact.damping_ratio"},
      {"stiffness and overlap", "[contact]\nstiffness = 1e4\nmax_overlap = 1e-4\n",
       "contradicts contact.stiffness"},
      {"two damping keys", "[contact]\ndamping = 0.1\nrestitution = 0.5\n", "give only one of"},
      {"restitution with Hertz", "[contact]\ne = 0.5\nrestitution = 0.5\n",
       "contact.restitution is defined only for e = 0"},
      {"negative gravity", "[gravity]\ng = -1\n", "gravity.g must be >= 0"},
      {"zero gravity on the lattice", "[gravity]\ng = 0\n",
       "gravity.g = 0 leaves the lattice pile without a load"},
      {"negative ramp", "[gravity]\nramp_time = -1\n", "gravity.ramp_time"},
      {"unstable time step", "[relax]\ndt = 1e-4\n", "relax.dt = 0.0001 s is unstable"},
      {"zero time step", "[relax]\ndt = 0\n", "relax.dt must be > 0"},
      {"damping too strong for dt", "[relax]\nglobal_damping = 1e9\n", "relax.global_damping"},
      {"zero step limit", "[relax]\nmax_steps = 0\n", "relax.max_steps"},
      {"zero threshold", "[relax]\nresidual = 0\n", "relax.residual must be > 0"},
      {"skin too large", "[relax]\nskin = 2\n", "relax.skin"},
      {"unknown relax method", "[relax]\nmethod = \"simplex\"\n",
       "relax.method must be \"md\", \"fire\" or \"newton\""},
      {"adaptive damping with FIRE", "[relax]\nmethod = \"fire\"\nadaptive_damping = true\n",
       "relax.adaptive_damping = true needs relax.method = \"md\""},
      {"adaptive damping from zero", "[relax]\nglobal_damping = 0\nadaptive_damping = true\n",
       "needs a positive relax.global_damping to start from"},
      {"ramp with FIRE", "[relax]\nmethod = \"fire\"\n[gravity]\nramp_time = 1e-3\n",
       "gravity.ramp_time has no meaning"},
      {"bad --set value", "", "--set pile.L=2: pile.L", "--set pile.L=2"},
      {"--set without value", "", "expected key=value", "--set pile.L"},
      {"--set unknown key", "", "unknown key 'pile.LL'", "--set pile.LL=10"},
      {"--set of a table", "", "sets one key, not a table", "--set 'pile={L=10}'"},
      {"dt unstable for the dashpot", "[contact]\nrestitution = 0.2\n[relax]\ndt = 1.2e-6\n",
       "relax.dt = 1.2e-06 s is unstable for this stiffness, mass and damping", ""},
      {"huge grains", "", "pile.d0 makes the grain mass inf kg", "--set pile.d0=1e300"},
      {"vanishing grains", "", "pile.d0 makes the grain mass 0 kg", "--set pile.d0=1e-300"},
      {"huge gravity", "", "gravity.g makes the grain weight", "--set gravity.g=1e308"},
      {"huge thickness", "", "pile.thickness makes the grain mass", "--set pile.thickness=1e300"},
      {"vanishing time step", "", "relax.dt makes the time step 1e-200 s", "--set relax.dt=1e-200"},
      {"negative disorder", "[disorder]\nsize = -0.01\n", "disorder.size must be in [0, 1)"},
      {"disorder of a whole diameter", "[disorder]\nsize = 1\n", "disorder.size must be in [0, 1)"},
      {"gaussian reaching zero", "[disorder]\nsize = 0.4\ndistribution = \"gaussian\"\n",
       "give r < 1/3"},
      {"fraction above one",
       "[disorder]\ndistribution = \"bidisperse\"\nratio = 1.2\nfraction = 1.5\n",
       "disorder.fraction must be in [0, 1]"},
      {"unknown distribution", "[disorder]\ndistribution = \"lognormal\"\n",
       "disorder.distribution must be \"uniform\", \"gaussian\" or \"bidisperse\""},
      {"fraction without bidisperse", "[disorder]\nfraction = 0.3\n",
       "disorder.fraction applies to disorder.distribution = \"bidisperse\" only"},
      {"voronoi polygons",
       "[pile]\nshape = \"polygon\"\n[contact]\ne = 1\n[analysis]\nvolume = \"voronoi\"\n",
       "analysis.volume = \"voronoi\" applies to disks only"},
      {"newton with friction", "[contact]\nfriction = 0.5\n[relax]\nmethod = \"newton\"\n",
       "relax.method = \"newton\" solves for a minimum of the potential energy, and a frictional "
       "contact has none"},
      {"newton with rolling friction",
       "[contact]\nrolling_friction = 0.1\n[relax]\nmethod = \"newton\"\n",
       "its force depends on the path it took"},
      {"negative friction", "[contact]\nfriction = -0.1\n", "contact.friction must be >= 0"},
      {"tangential ratio without friction", "[contact]\ntangential_ratio = 0.3\n",
       "contact.tangential_ratio has no effect without friction"},
      {"two tangential stiffnesses",
       "[contact]\nfriction = 0.5\ntangential_ratio = 0.3\ntangential_stiffness = 1e4\n",
       "contact.tangential_stiffness contradicts contact.tangential_ratio"},
      {"rolling friction of polygons",
       "[pile]\nshape = \"polygon\"\n[contact]\ne = 1\nrolling_friction = 0.1\n",
       "contact.rolling_friction applies to disks only"},
      {"fields grid without a width", "[fields]\ngrid = 0.25\n",
       "fields.grid applies only with fields.width"},
      {"unknown kernel", "[fields]\nwidth = 2\nkernel = \"cubic\"\n",
       "fields.kernel must be \"gauss\", \"lucy\" or \"heaviside\""},
      {"unknown volume", "[analysis]\nvolume = \"cell\"\n",
       "analysis.volume must be \"lattice\" or \"voronoi\""},
      {"vacancy in the fixed row", "[pile]\nL = 20\nvacancies = [[0, 3]]\n",
       "pile.vacancies entry 1 = [0, 3]: row 0 is not a mobile row (1 to 6)"},
      {"vacancy beyond its row", "[pile]\nL = 20\nvacancies = [[2, 1], [2, 14]]\n",
       "pile.vacancies entry 2 = [2, 14]: row 2 has grains 0 to 13"},
      {"vacancy twice", "[pile]\nL = 20\nvacancies = [[2, 1], [2, 1]]\n",
       "entry 2 = [2, 1]: the same grain as entry 1"},
      {"vacancy not a pair", "[pile]\nvacancies = [[2, 1, 3]]\n",
       "pile.vacancies must be an array of [integer, integer] pairs (entry 1 is not a pair"},
      {"checks too rare to act on", "", "relax.check_every = 1000000000 steps checks less often",
       "--set relax.check_every=1000000000"},
  };
  return cases;
}

class BadScenarios : public CliTest {};

TEST_F(BadScenarios, EachIsRefusedBeforeAnythingIsWritten) {
  ASSERT_GE(badScenarios().size(), 30u);
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "precious results";
  for (const BadScenario& bad : badScenarios()) {
    const fs::path scenario = write("bad.toml", bad.text);
    const Invocation r =
        granpile("run " + scenario.string() + " --out " + out.string() + " " + bad.args);
    EXPECT_EQ(r.status, 2) << bad.what << ": " << r.stderrText;
    EXPECT_THAT(r.stderrText, testing::HasSubstr(bad.expected)) << bad.what;
    EXPECT_EQ(std::count(r.stderrText.begin(), r.stderrText.end(), '\n'), 1) << bad.what;
    EXPECT_EQ(readFile(out / "summary.json"), "precious results") << bad.what;
    EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}), 1) << bad.what;
  }
}

TEST_F(BadScenarios, MissingFileAndOutputFolderProblems) {
  Invocation r =
      granpile("run " + (dir_ / "missing.toml").string() + " --out " + (dir_ / "never").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.stderrText,
              testing::HasSubstr("missing.toml: cannot read the scenario file: No such file"));
  EXPECT_FALSE(fs::exists(dir_ / "never"));

  write("ok.toml", "[pile]\nL = 10\n");
  write("a-file", "not a folder");
  r = granpile("run " + (dir_ / "ok.toml").string() + " --out " + (dir_ / "a-file").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.stderrText, testing::HasSubstr("exists and is not a folder"));
  EXPECT_EQ(readFile(dir_ / "a-file"), "not a folder");
}

// A scenario or checkpoint that is not a regular file of bounded size is refused at once, naming
// it, and nothing is written: a directory, a FIFO (which would block), an endless device, a file
// the kernel cannot read, and a file over the size read.
TEST_F(BadScenarios, InputsThatAreNotRegularFilesAreRefusedAtOnce) {
  const fs::path fifo = dir_ / "fifo.toml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const fs::path large = dir_ / "large.toml";
  std::ofstream(large) << "# " << std::string((std::size_t{16} << 20) + 1, 'x') << "\n";
  struct Input {
    std::string path, asScenario, asCheckpoint;
  };
  const std::vector<Input> inputs = {
      {dir_.string(), "it is a directory", "it is a directory"},
      {fifo.string(), "it is a FIFO", "it is a FIFO"},
      {"/dev/urandom", "it is a character device", "it is a character device"},
      {"/proc/self/mem", "cannot read the scenario file", "cannot read the checkpoint"},
      {large.string(), "more than the 16777216", "not a granpile checkpoint"},
  };
  long checked = 0;
  for (const Input& input : inputs) {
    for (const bool resume : {false, true}) {
      const fs::path out = dir_ / "out";
      const std::string args =
          (resume ? "run --resume " : "run ") + input.path + " --out " + out.string();
      const auto start = std::chrono::steady_clock::now();
      const Invocation r = granpile(args);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      EXPECT_EQ(r.status, 2) << args << ": " << r.stderrText;
      EXPECT_THAT(r.stderrText, testing::HasSubstr(input.path)) << args;
      EXPECT_THAT(r.stderrText, testing::HasSubstr(resume ? input.asCheckpoint : input.asScenario))
          << args;
      EXPECT_LT(seconds, 10.0) << args;
      EXPECT_FALSE(fs::exists(out)) << args;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10);
}

}  // namespace
}  // namespace granpile::testing_cli
