// The paper's L = 100 piles (e = 0 and e = 1/2) relaxed with the shipped scenarios: force
// balance, the row-1 stress integral, S_xx/S_zz = 1/3 in the centre, and the contact network.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include "granpile/io/checkpoint.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

class PaperPile : public testing::TestWithParam<std::string> {
 protected:
  static RunOutcome run(const std::string& name) {
    const std::string path =
        std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/" + name + ".toml";
    return runPlan(planRun(parseScenarioFile(path)));
  }
};

TEST_P(PaperPile, ReachesTheStaticStateWithThePapersStresses) {
  const RunOutcome o = run(GetParam());
  const ParticleStore& p = o.particles;
  ASSERT_EQ(p.size(), 1717u);

  // Static: the paper's energy criterion and every net force below 1e-3 of a grain's weight.
  EXPECT_TRUE(o.relax.converged());
  EXPECT_LT(o.relax.last.keOverPe, 1e-8);
  EXPECT_LT(o.relax.last.maxResidual, 1e-3);

  // The fixed row carries the whole weight.
  EXPECT_NEAR(o.analysis.bottomLoadOverWeight, 1.0, 1e-4);

  // Sum over row 1 of S_zz dX = the weight row 1 carries: all mobile weight minus half of its
  // own (docs/physics.md derives this from Eq. 3).
  const double row1 = static_cast<double>(std::count(p.layer.begin(), p.layer.end(), 1));
  const double expected = 1.0 - 0.5 * row1 / 1617.0;
  EXPECT_NEAR(o.analysis.row1SumSzzDx, expected, 5e-3 * expected);

  // S_xx/S_zz = tan^2 30 = 1/3 in the centre of row 1.
  EXPECT_NEAR(o.analysis.row1CentreSxxOverSzz, 1.0 / 3.0, 0.02);

  // The network: horizontal contacts open in the centre, closed at the shoulders.
  const RegionCounts& c = o.analysis.network.centre;
  const RegionCounts& s = o.analysis.network.shoulders;
  const double centreOpen = static_cast<double>(c.horizontalOpen) /
                            static_cast<double>(c.horizontalOpen + c.horizontalClosed);
  const double shouldersClosed = static_cast<double>(s.horizontalClosed) /
                                 static_cast<double>(s.horizontalOpen + s.horizontalClosed);
  EXPECT_GT(centreOpen, 0.8);
  EXPECT_GT(shouldersClosed, 0.95);

  // The stiffness derived from max_overlap = 1e-4 d0 gives about that overlap.
  double maxOverlap = 0.0;
  for (const Contact& k : o.contacts) maxOverlap = std::max(maxOverlap, k.overlap);
  EXPECT_GT(maxOverlap / 1.5e-3, 0.7e-4);
  EXPECT_LT(maxOverlap / 1.5e-3, 1.3e-4);

  // Disks are torque-free: symmetric stress tensors.
  for (const Stress2& t : o.analysis.stress) EXPECT_NEAR(t.xz, t.zx, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Laws, PaperPile, testing::Values("linear", "hertz"));

}  // namespace
}  // namespace granpile

namespace granpile {
namespace {

// Row-1 S_zz of the linear L = 100 pile, relaxed to a residual of 1e-7 of a grain's weight.
std::vector<double> row1Szz(double maxOverlap) {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/linear.toml";
  const RunOutcome o = runPlan(planRun(parseScenarioFile(
      path, {"contact.max_overlap=" + std::to_string(maxOverlap), "relax.residual=1e-7"})));
  EXPECT_TRUE(o.relax.converged());
  std::vector<double> out;
  for (std::size_t i = 0; i < o.particles.size(); ++i) {
    if (o.particles.layer[i] == 1) out.push_back(o.analysis.stress[i].zz);
  }
  return out;
}

TEST(PaperPile, StressesNoLongerDependOnStiffnessAtSmallOverlaps) {
  // Four times stiffer contacts (design overlap 1e-4 d0 -> 2.5e-5 d0) change the dimensionless
  // stresses by less than 1e-3 of their maximum (measured: 1e-4).
  const std::vector<double> soft = row1Szz(1e-4);
  const std::vector<double> stiff = row1Szz(2.5e-5);
  ASSERT_EQ(soft.size(), stiff.size());
  const double peak = *std::max_element(stiff.begin(), stiff.end());
  for (std::size_t k = 0; k < soft.size(); ++k) EXPECT_NEAR(soft[k], stiff[k], 1e-3 * peak) << k;
}

}  // namespace
}  // namespace granpile

namespace granpile {
namespace {

long stepsToStatic(const std::vector<std::string>& overrides) {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/hertz.toml";
  const RunOutcome o = runPlan(planRun(parseScenarioFile(path, overrides)));
  EXPECT_TRUE(o.relax.converged());
  return o.relax.last.step;
}

// The default (gamma from gamma_0, adapted after the ramp) against a fixed gamma a factor 10 off
// gamma_0; the adaptation started from that bad gamma must also beat it.
TEST(AutomaticDamping, BeatsAFixedDampingTenTimesTooHighOrTooLow) {
  const std::vector<std::string> pile = {"pile.L=40"};
  const RunPlan plan = planRun(parseScenarioText("[pile]\nL = 40\n[contact]\ne = 0.5\n", "x"));
  ASSERT_TRUE(plan.settings.md.adaptiveDamping);
  const double gamma = plan.settings.md.globalDamping;
  const long automatic = stepsToStatic(pile);
  for (double factor : {0.1, 10.0}) {
    std::vector<std::string> fixed = pile;
    fixed.push_back("relax.global_damping=" + std::to_string(factor * gamma));
    const long fixedSteps = stepsToStatic(fixed);
    EXPECT_LT(automatic, fixedSteps) << "gamma x " << factor;
    fixed.emplace_back("relax.adaptive_damping=true");
    EXPECT_LT(stepsToStatic(fixed), fixedSteps) << "adapted from gamma x " << factor;
  }
}

// The adaptive damping's state (gamma and its last measurement) goes through a checkpoint file:
// a run stopped after gamma has changed and resumed from the file ends bit for bit like the
// whole run.
TEST(AutomaticDamping, ARunStoppedAfterTheDampingChangedResumesBitForBitFromItsCheckpoint) {
  const RunPlan plan = planRun(parseScenarioText("[pile]\nL = 40\n[contact]\ne = 0.5\n", "x"));
  const RelaxSettings& r = plan.settings;
  Simulation whole(plan.world, r);
  const RelaxResult full = whole.relax();
  ASSERT_TRUE(full.converged());
  const long cut = full.last.step / 2 / r.checkEvery * r.checkEvery;
  ASSERT_GT(static_cast<double>(cut),
            r.md.rampTime / r.dt + 3.0 * static_cast<double>(r.md.dampingWindow));

  Simulation stopped(plan.world, r);
  stopped.relax([&](const StateCheck& c) { return c.step < cut; });
  ASSERT_EQ(stopped.steps(), cut);
  const std::filesystem::path file =
      std::filesystem::path(testing::TempDir()) / "adaptive-damping.gpck";
  writeCheckpoint(file, Checkpoint{"x", "", {}, stopped.state()});
  const RelaxState saved = readCheckpoint(file).state;
  std::filesystem::remove(file);
  const DampingState& damping = std::get<MdState>(saved.method).damping;
  EXPECT_NE(damping.gamma, r.md.globalDamping);
  EXPECT_GE(damping.measuredAt, 0);

  Simulation resumed(plan.world, r);
  resumed.restore(saved);
  const RelaxResult rest = resumed.relax();
  EXPECT_EQ(rest.last.step, full.last.step);
  EXPECT_EQ(rest.last.globalDamping, full.last.globalDamping);
  EXPECT_EQ(resumed.world().particles.position, whole.world().particles.position);
  EXPECT_EQ(resumed.world().particles.velocity, whole.world().particles.velocity);
}

TEST(DerivedKeRisingWindow, CoversAPeriodOfTheSlowestModeAndAtLeastFiftyChecks) {
  for (const int size : {40, 1000}) {
    const RunPlan plan =
        planRun(parseScenarioText(fmt::format("[pile]\nL = {}\n", size), "pile.toml"));
    const RelaxSettings& r = plan.settings;
    const double periodChecks = 2.0 * std::numbers::pi / plan.derived.slowestFrequency /
                                (static_cast<double>(r.checkEvery) * r.dt);
    EXPECT_GE(r.md.abortKeRisingChecks, 50) << size;
    EXPECT_GE(static_cast<double>(r.md.abortKeRisingChecks), periodChecks) << size;
    EXPECT_LE(static_cast<double>(r.md.abortKeRisingChecks), std::max(50.0, periodChecks + 1.0))
        << size;
  }
  const RunPlan given = planRun(
      parseScenarioText("[pile]\nL = 1000\n[relax]\nabort_ke_rising_checks = 7\n", "pile.toml"));
  EXPECT_EQ(given.settings.md.abortKeRisingChecks, 7);
}

}  // namespace
}  // namespace granpile

namespace granpile {
namespace {

// Every restitution in (0, 1] and every damping ratio in [0, 1) settles with the derived time
// step: a strong dashpot makes the Gear step unstable at t_c/50 (gear5_stability.hpp), so the
// planner shortens dt for it, and leaves the paper's default damping at t_c/50.
TEST(DerivedTimeStep, EveryRestitutionAndDampingRatioSettles) {
  long checked = 0;
  for (const std::string damping :
       {"contact.restitution=1", "contact.restitution=0.5", "contact.restitution=0.2",
        "contact.restitution=0.05", "contact.restitution=0.01", "contact.damping_ratio=0",
        "contact.damping_ratio=0.5", "contact.damping_ratio=0.9", "contact.damping_ratio=0.99"}) {
    const RunPlan plan = planRun(parseScenarioText("", "x", {"pile.L=40", damping}));
    const RunOutcome o = runPlan(plan);
    EXPECT_TRUE(o.relax.converged()) << damping << ": " << o.relax.reason;
    EXPECT_LE(plan.settings.dt, plan.derived.contactTime / 50.0 * (1.0 + 1e-12)) << damping;
    ++checked;
  }
  EXPECT_EQ(checked, 9);
  const RunPlan paper = planRun(parseScenarioText("", "x"));
  EXPECT_EQ(paper.settings.dt, paper.derived.contactTime / 50.0);
}

}  // namespace
}  // namespace granpile
