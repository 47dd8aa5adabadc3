// Disordered piles from the command line: r = 0 is the monodisperse pile bit for bit; grown
// disorder and vacancies settle with the bottom carrying the actual weight, MD, FIRE and Newton
// at one static minimum; a "grow" run cut short at one of its stages resumes there, bit for bit.

#include <fmt/format.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "granpile/io/checkpoint.hpp"

namespace granpile::testing_cli {
namespace {

constexpr const char* kFiles[] = {"particles.csv", "contacts.csv", "rows.csv"};
constexpr const char* kGrown =
    "[pile]\nL = 20\n[disorder]\nsize = 0.0333333\nseed = 5\n[relax]\nmethod = \"fire\"\n";

// Column `name` of a CSV file's lines, as numbers.
std::vector<double> column(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::size_t at = 0;
  for (std::size_t start = 0, k = 0;; ++k) {
    const std::size_t end = line.find(',', start);
    if (line.substr(start, end - start) == name) at = k;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::size_t start = 0;
    for (std::size_t k = 0; k < at; ++k) start = line.find(',', start) + 1;
    values.push_back(std::stod(line.substr(start, line.find(',', start) - start)));
  }
  return values;
}

class Disorder : public CliTest {
 protected:
  nlohmann::json summary(const std::string& run) {
    return nlohmann::json::parse(readFile(dir_ / run / "summary.json"));
  }
  void expectSameFiles(const std::string& a, const std::string& b) {
    for (const char* name : kFiles) {
      EXPECT_TRUE(readFile(dir_ / a / name) == readFile(dir_ / b / name)) << name << " differs";
    }
  }
};

TEST_F(Disorder, NoSizeDisorderIsTheMonodispersePileBitForBit) {
  const fs::path plain = write("plain.toml", "[pile]\nL = 20\n");
  ASSERT_EQ(granpile("run " + plain.string() + " --out " + (dir_ / "a").string()).status, 0);
  ASSERT_EQ(granpile("run " + plain.string() +
                     " --set disorder.size=0 --set disorder.seed=99 --set "
                     "disorder.protocol='\"initial\"' --out " +
                     (dir_ / "b").string())
                .status,
            0);
  expectSameFiles("a", "b");
  EXPECT_TRUE(summary("a")["disorder"].is_null());
  EXPECT_EQ(summary("a")["derived"]["dt"], summary("b")["derived"]["dt"]);
}

TEST_F(Disorder, GrownDisorderSettlesOnTheActualWeightAndOneSeedGivesOnePile) {
  const fs::path scenario = write("grown.toml", kGrown);
  for (const char* run : {"a", "b"}) {
    const Invocation r = granpile("run " + scenario.string() + " --out " + (dir_ / run).string());
    ASSERT_EQ(r.status, 0) << r.stderrText;
  }
  const auto s = summary("a");
  EXPECT_TRUE(s["converged"].get<bool>());
  EXPECT_EQ(s["disorder"]["stages_done"], 10);
  EXPECT_NEAR(s["bottom_load_over_weight"].get<double>(), 1.0, 1e-6);
  // r d0 over the design overlap 1e-4 d0.
  EXPECT_NEAR(s["disorder"]["misfit_over_overlap"].get<double>(), 333.333, 1e-3);
  expectSameFiles("a", "b");
  // particles.csv gives each grain its drawn diameter: d0 for the fixed row (disorder.bottom is
  // off), within d0 (1 +- r/2) and not d0 for the mobile ones.
  const std::string particles = readFile(dir_ / "a/particles.csv");
  const std::vector<double> diameters = column(particles, "diameter");
  const std::vector<double> fixed = column(particles, "fixed");
  long mobile = 0;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    if (fixed[i] != 0.0) {
      EXPECT_EQ(diameters[i], 1.5e-3) << "grain " << i;
    } else {
      EXPECT_NE(diameters[i], 1.5e-3) << "grain " << i;
      EXPECT_LE(std::abs(diameters[i] / 1.5e-3 - 1.0), 0.5 * 0.0333333 + 1e-15) << "grain " << i;
      ++mobile;
    }
  }
  EXPECT_EQ(mobile, s["n_mobile"].get<long>());
}

TEST_F(Disorder, AVacancyTakesExactlyOneGrainsWeightOffTheBottom) {
  const std::string fire = "[relax]\nmethod = \"fire\"\n";
  const fs::path full = write("full.toml", "[pile]\nL = 20\n" + fire);
  const fs::path holed = write("holed.toml", "[pile]\nL = 20\nvacancies = [[2, 3]]\n" + fire);
  ASSERT_EQ(granpile("run " + full.string() + " --out " + (dir_ / "full").string()).status, 0);
  ASSERT_EQ(granpile("run " + holed.string() + " --out " + (dir_ / "holed").string()).status, 0);
  const auto a = summary("full");
  const auto b = summary("holed");
  EXPECT_EQ(b["n_mobile"].get<long>() + 1, a["n_mobile"].get<long>());
  EXPECT_EQ(b["disorder"]["vacancies"], 1);
  // The bottom's load in grain weights: all mobile grains, one fewer with the vacancy.
  const double loadFull = a["bottom_load_over_weight"].get<double>() * a["n_mobile"].get<double>();
  const double loadHoled = b["bottom_load_over_weight"].get<double>() * b["n_mobile"].get<double>();
  EXPECT_NEAR(loadFull - loadHoled, 1.0, 1e-4);
  // rows.csv numbers the grains by lattice site: row 2 of the holed pile skips site 3.
  const std::string rows = readFile(dir_ / "holed/rows.csv");
  const std::vector<double> row = column(rows, "row"), index = column(rows, "index");
  std::vector<double> sites;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (row[i] == 2) sites.push_back(index[i]);
  }
  EXPECT_EQ(sites, (std::vector<double>{0, 1, 2, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13}));
}

TEST_F(Disorder, AGrowRunCutShortResumesAtItsStageBitForBit) {
  const fs::path scenario = write("grown.toml", kGrown);
  ASSERT_EQ(granpile("run " + scenario.string() + " --out " + (dir_ / "whole").string()).status, 0);
  const Invocation cut = granpile("run " + scenario.string() +
                                  " --set relax.max_steps=3000 --out " + (dir_ / "cut").string());
  ASSERT_EQ(cut.status, 3) << cut.stderrText;
  const Checkpoint c = readCheckpoint(dir_ / "cut/checkpoint.gpck");
  EXPECT_GT(c.state.stage, 0);
  EXPECT_LT(c.state.stage, 10);
  const Invocation resumed =
      granpile("run --resume " + (dir_ / "cut/checkpoint.gpck").string() +
               " --set relax.max_steps=2000000 --out " + (dir_ / "resumed").string());
  ASSERT_EQ(resumed.status, 0) << resumed.stderrText;
  expectSameFiles("whole", "resumed");
}

// The closed contacts of a run, as "i,j".
std::set<std::string> closedPairs(const std::string& contactsCsv) {
  const std::vector<double> i = column(contactsCsv, "i");
  const std::vector<double> j = column(contactsCsv, "j");
  std::set<std::string> pairs;
  for (std::size_t k = 0; k < i.size(); ++k) pairs.insert(fmt::format("{},{}", i[k], j[k]));
  return pairs;
}

// MD, FIRE and Newton find one static state of a grown disordered pile and of a pile whose
// grains above two holes in row 1 fall in (Newton sets those falling grains' steps apart; under
// the linear and the Hertz law): the same closed contacts, every stress within 1e-4 of the peak
// S_zz, each at a verified minimum.
TEST_F(Disorder, MdFireAndNewtonReachOneStaticMinimum) {
  const std::string tight = "[relax]\nresidual = 1e-6\n";
  const struct {
    const char* name;
    std::string scenario;
  } piles[] = {
      {"grown", "[pile]\nL = 20\n[disorder]\nsize = 0.0333333\nseed = 5\n" + tight},
      {"holed", "[pile]\nL = 20\nvacancies = [[1, 5], [1, 6]]\n" + tight},
      {"holed-hertz", "[pile]\nL = 20\nvacancies = [[1, 5], [1, 6]]\n[contact]\ne = 0.5\n" + tight},
  };
  for (const auto& pile : piles) {
    const fs::path scenario = write(std::string(pile.name) + ".toml", pile.scenario);
    for (const char* method : {"md", "fire", "newton"}) {
      const std::string run = fmt::format("{}-{}", pile.name, method);
      const Invocation r = granpile(fmt::format("run {} --set relax.method='\"{}\"' --out {}",
                                                scenario.string(), method, (dir_ / run).string()));
      ASSERT_EQ(r.status, 0) << run << ": " << r.stderrText;
      EXPECT_TRUE(summary(run)["minimum_verified"].get<bool>()) << run;
    }
    const std::string newton = fmt::format("{}-newton", pile.name);
    const std::string newtonParticles = readFile(dir_ / newton / "particles.csv");
    const std::vector<double> peakColumn = column(newtonParticles, "Szz");
    const double peak = *std::max_element(peakColumn.begin(), peakColumn.end());
    for (const char* method : {"md", "fire"}) {
      const std::string run = fmt::format("{}-{}", pile.name, method);
      EXPECT_EQ(closedPairs(readFile(dir_ / run / "contacts.csv")),
                closedPairs(readFile(dir_ / newton / "contacts.csv")))
          << run;
      const std::string particles = readFile(dir_ / run / "particles.csv");
      for (const char* component : {"Sxx", "Szz", "Sxz", "Szx"}) {
        const std::vector<double> a = column(particles, component);
        const std::vector<double> b = column(newtonParticles, component);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t k = 0; k < a.size(); ++k) {
          EXPECT_NEAR(a[k], b[k], 1e-4 * peak) << run << " " << component << " grain " << k;
        }
      }
    }
  }
  EXPECT_GT(summary("holed-newton")["newton"]["rattler_steps"].get<long>(), 0);
}

// analysis.volume = "voronoi" divides the same force moments by each grain's radical cell: on
// the grown pile S V^(i) is the lattice run's grain by grain, and on the monodisperse pile the
// cells of row 1 under row 2 (between the fixed row and two grains of row 2; row 1's two end
// grains on either side reach the surface) are the lattice cell to the overlaps' strain.
TEST_F(Disorder, VoronoiVolumesDivideTheSameForceMoments) {
  const std::string voronoi = " --set analysis.volume='\"voronoi\"'";
  const fs::path grown = write("grown.toml", kGrown);
  const fs::path plain = write("plain.toml", "[pile]\nL = 20\n[relax]\nmethod = \"fire\"\n");
  for (const auto& [scenario, name] : {std::pair{grown, "grown"}, std::pair{plain, "plain"}}) {
    ASSERT_EQ(granpile(fmt::format("run {} --out {}", scenario.string(),
                                   (dir_ / (std::string(name) + "-lattice")).string()))
                  .status,
              0);
    ASSERT_EQ(granpile(fmt::format("run {}{} --out {}", scenario.string(), voronoi,
                                   (dir_ / (std::string(name) + "-voronoi")).string()))
                  .status,
              0);
  }
  const double cell = std::sqrt(3.0) / 2.0 * 1.5e-3 * 1.5e-3;
  const std::string lattice = readFile(dir_ / "grown-lattice/particles.csv");
  const std::string cells = readFile(dir_ / "grown-voronoi/particles.csv");
  const std::vector<double> szzL = column(lattice, "Szz"), volL = column(lattice, "volume");
  const std::vector<double> szzV = column(cells, "Szz"), volV = column(cells, "volume");
  ASSERT_EQ(szzL.size(), szzV.size());
  for (std::size_t i = 0; i < szzL.size(); ++i) {
    EXPECT_DOUBLE_EQ(volL[i], cell);
    EXPECT_NEAR(szzV[i] * volV[i], szzL[i] * volL[i], 1e-12 * std::abs(szzL[i] * volL[i]))
        << "grain " << i;
  }
  const std::string plainCells = readFile(dir_ / "plain-voronoi/particles.csv");
  const std::vector<double> layer = column(plainCells, "layer"), vol = column(plainCells, "volume");
  long inner = 0;
  for (std::size_t i = 2; i + 2 < layer.size(); ++i) {
    if (layer[i - 2] != 1 || layer[i] != 1 || layer[i + 2] != 1) continue;
    EXPECT_NEAR(vol[i] / cell, 1.0, 1e-3) << "grain " << i;
    ++inner;
  }
  EXPECT_EQ(inner, 13);  // row 1 has 17 grains
}

// An ensemble spread over 1 or 2 MPI ranks writes the threaded one's files, bit for bit; a
// folder it may not write into is refused on every rank.
TEST_F(Disorder, AnEnsembleOnMpiRanksIsTheThreadedOne) {
  if (std::string(GRANPILE_MPIEXEC).empty()) GTEST_SKIP() << "built without MPI";
  const fs::path scenario = write("grown.toml", kGrown);
  const std::string args = fmt::format("ensemble {} --realisations 5 --seed 21", scenario.string());
  ASSERT_EQ(granpile(args + " --threads 2 --out " + (dir_ / "threads").string()).status, 0);
  for (const int ranks : {1, 2}) {
    const std::string out = fmt::format("ranks{}", ranks);
    const Invocation r =
        granpileOnRanks(ranks, args + " --threads 1 --out " + (dir_ / out).string());
    ASSERT_EQ(r.status, 0) << r.stderrText;
    EXPECT_TRUE(readFile(dir_ / out / "ensemble_rows.csv") ==
                readFile(dir_ / "threads/ensemble_rows.csv"))
        << out;
    for (int seed = 21; seed <= 25; ++seed) {
      const std::string rows = fmt::format("realisation-{}/rows.csv", seed);
      EXPECT_TRUE(readFile(dir_ / out / rows) == readFile(dir_ / "threads" / rows)) << out << rows;
    }
    const auto s = nlohmann::json::parse(readFile(dir_ / out / "ensemble_summary.json"));
    EXPECT_EQ(s["ranks"], ranks);
    EXPECT_EQ(s["converged"], 5);
  }
  fs::create_directories(dir_ / "taken");
  write("taken/notes.txt", "not a run\n");
  const Invocation refused = granpileOnRanks(2, args + " --out " + (dir_ / "taken").string());
  EXPECT_EQ(refused.status, 2) << refused.stderrText;
  EXPECT_EQ(readFile(dir_ / "taken/notes.txt"), "not a run\n");
}

// An ensemble's files do not depend on the thread count; each realisation is the single run of
// its seed (a cluster's job array gives the same), and the ensemble's mean and standard
// deviation are those of the realisations' own rows.
TEST_F(Disorder, AnEnsembleIsItsRealisationsAveraged) {
  const fs::path scenario = write("grown.toml", kGrown);
  for (const char* threads : {"1", "2"}) {
    const Invocation r =
        granpile(fmt::format("ensemble {} --realisations 4 --seed 11 --threads {} --out {}",
                             scenario.string(), threads, (dir_ / threads).string()));
    ASSERT_EQ(r.status, 0) << r.stderrText;
  }
  EXPECT_TRUE(readFile(dir_ / "1/ensemble_rows.csv") == readFile(dir_ / "2/ensemble_rows.csv"));
  const auto summary = nlohmann::json::parse(readFile(dir_ / "1/ensemble_summary.json"));
  EXPECT_EQ(summary["converged"], 4);
  EXPECT_EQ(summary["seeds"], nlohmann::json({11, 12, 13, 14}));
  ASSERT_EQ(granpile("run " + scenario.string() + " --set disorder.seed=13 --out " +
                     (dir_ / "alone").string())
                .status,
            0);
  EXPECT_TRUE(readFile(dir_ / "alone/rows.csv") == readFile(dir_ / "1/realisation-13/rows.csv"));

  // A job array's single runs merged, in any order, give the same ensemble; a run of another
  // scenario or a seed given twice is refused.
  std::string singles;
  for (const int seed : {13, 11, 14, 12}) {
    const fs::path dir = dir_ / fmt::format("single{}", seed);
    ASSERT_EQ(granpile(fmt::format("run {} --set disorder.seed={} --out {}", scenario.string(),
                                   seed, dir.string()))
                  .status,
              0);
    singles += fmt::format(" {}", dir.string());
  }
  // `granpile ensemble --merge` of the single runs and `extra` folder, into `out`.
  const auto merge = [&](const std::string& extra, const char* out) {
    return granpile(
        fmt::format("ensemble --merge{}{} --out {}", singles, extra, (dir_ / out).string()));
  };
  const Invocation merged = merge("", "merged");
  ASSERT_EQ(merged.status, 0) << merged.stderrText;
  EXPECT_TRUE(readFile(dir_ / "merged/ensemble_rows.csv") ==
              readFile(dir_ / "1/ensemble_rows.csv"));
  EXPECT_EQ(nlohmann::json::parse(readFile(dir_ / "merged/ensemble_summary.json"))["seeds"],
            summary["seeds"]);
  const Invocation twice = merge(" " + (dir_ / "single11").string(), "m2");
  EXPECT_EQ(twice.status, 2);
  EXPECT_THAT(twice.stderrText, testing::HasSubstr("the same disorder.seed 11"));
  ASSERT_EQ(granpile("run " + scenario.string() + " --set pile.L=21 --set disorder.seed=99 --out " +
                     (dir_ / "bigger").string())
                .status,
            0);
  const Invocation other = merge(" " + (dir_ / "bigger").string(), "m3");
  EXPECT_EQ(other.status, 2);
  EXPECT_THAT(other.stderrText, testing::HasSubstr("differs from that of"));
  EXPECT_FALSE(fs::exists(dir_ / "m2"));
  EXPECT_FALSE(fs::exists(dir_ / "m3"));
  // A run that did not end static is listed as failed, and the merge ends with its status (3:
  // its step limit came first).
  ASSERT_EQ(granpile("run " + scenario.string() +
                     " --set disorder.seed=15 --set relax.max_steps=100 --out " +
                     (dir_ / "short").string())
                .status,
            3);
  const Invocation partial = merge(" " + (dir_ / "short").string(), "m4");
  EXPECT_EQ(partial.status, 3);
  const auto failed = nlohmann::json::parse(readFile(dir_ / "m4/ensemble_summary.json"))["failed"];
  EXPECT_EQ(failed,
            nlohmann::json::parse(R"j([{"seed": 15, "reason": "not static (step limit)"}])j"));
  EXPECT_TRUE(readFile(dir_ / "m4/ensemble_rows.csv") == readFile(dir_ / "1/ensemble_rows.csv"));

  std::vector<std::vector<double>> szz;
  for (int seed = 11; seed <= 14; ++seed) {
    szz.push_back(column(readFile(dir_ / fmt::format("1/realisation-{}/rows.csv", seed)), "Szz"));
  }
  const std::string rows = readFile(dir_ / "1/ensemble_rows.csv");
  const std::vector<double> mean = column(rows, "Szz_mean");
  const std::vector<double> sd = column(rows, "Szz_sd");
  const std::vector<double> se = column(rows, "Szz_se");
  ASSERT_EQ(mean.size(), szz[0].size());
  for (std::size_t i = 0; i < mean.size(); ++i) {
    double m = 0.0;
    for (const auto& run : szz) m += run[i] / 4.0;
    double v = 0.0;
    for (const auto& run : szz) v += (run[i] - m) * (run[i] - m) / 3.0;
    EXPECT_NEAR(mean[i], m, 1e-12 * (1.0 + std::abs(m))) << i;
    EXPECT_NEAR(sd[i], std::sqrt(v), 1e-9 * (1.0 + std::sqrt(v))) << i;
    EXPECT_NEAR(se[i], sd[i] / 2.0, 1e-15 + 1e-12 * sd[i]) << i;
  }
}

}  // namespace
}  // namespace granpile::testing_cli
