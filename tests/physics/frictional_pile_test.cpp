// Frictional piles: the paper's L = 100 pile with mu = 0.5 carries its weight with every grain's
// torque balanced; a contact's history does not depend on when the neighbour list was rebuilt,
// and goes through checkpoints: resumed MD and FIRE runs end bit for bit like whole ones.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "granpile/io/checkpoint.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

RunOutcome frictionalPile(const std::vector<std::string>& overrides) {
  const std::string path =
      std::string(GRANPILE_SOURCE_DIR) + "/scenarios/friction/linear-mu0.5.toml";
  return runPlan(planRun(parseScenarioFile(path, overrides)));
}

TEST(FrictionalPile, CarriesItsWeightWithEveryGrainsTorqueBalanced) {
  const RunOutcome o = frictionalPile({"relax.residual=1e-7"});
  const ParticleStore& p = o.particles;
  ASSERT_TRUE(o.relax.converged());
  EXPECT_LT(o.relax.last.maxTorqueResidual, 1e-7);
  // Force balance of the whole pile: the fixed row carries the weight, to the residual.
  EXPECT_NEAR(o.analysis.bottomLoadOverWeight, 1.0, 1e-6);
  // Sum over row 1 of S_zz dX = the weight row 1 carries, friction or not (docs/physics.md).
  const double row1 = static_cast<double>(std::count(p.layer.begin(), p.layer.end(), 1));
  const double expected = 1.0 - 0.5 * row1 / 1617.0;
  EXPECT_NEAR(o.analysis.row1SumSzzDx, expected, 5e-3 * expected);
  // S_xz - S_zx of a grain is its contact forces' torque over V: the largest of them is the
  // largest torque residual, m g r times it, in units of S (sigma l / (M g)).
  // Monodisperse: S = sigma l / (N m g) with l = L d0, so the unit is r l / (N V).
  const double width = o.plan.pile.bottomCount * o.plan.pile.diameter;
  const double torqueUnit = p.radius[0] * width / (1617.0 * o.analysis.volume[0]);
  EXPECT_GT(o.analysis.maxStressAsymmetry, 0.0);
  EXPECT_NEAR(o.analysis.maxStressAsymmetry, o.relax.last.maxTorqueResidual * torqueUnit,
              1e-6 * o.analysis.maxStressAsymmetry);
  // Friction is mobilised, within the Coulomb limit.
  double largestRatio = 0.0;
  for (const Contact& c : o.contacts) {
    largestRatio = std::max(largestRatio, std::abs(c.tangentialForce) / std::abs(c.normalForce));
  }
  EXPECT_GT(largestRatio, 0.4);  // measured: 0.4992; none at the limit (sliding) once static
  EXPECT_LE(largestRatio, 0.5 * (1.0 + 1e-9));
}

TEST(FrictionalPile, TheAsymmetryFallsWithTheResidual) {
  const RunOutcome coarse = frictionalPile({"relax.residual=1e-4"});
  const RunOutcome fine = frictionalPile({"relax.residual=1e-7"});
  EXPECT_LT(fine.analysis.maxStressAsymmetry, 0.1 * coarse.analysis.maxStressAsymmetry);
}

// An L = 20 frictional pile relaxed by `method` with Verlet skin `skin` (d0); two holes in row
// 1, into which the grains above fall, rolling and sliding on their neighbours.
Simulation smallPile(const std::string& method, double skin) {
  const RunPlan plan = planRun(parseScenarioText(
      "[pile]\nL = 20\nvacancies = [[1, 5], [1, 6]]\n[contact]\nfriction = 0.5\n[relax]\n"
      "method = \"" +
          method + "\"\nskin = " + std::to_string(skin) + "\n",
      "pile.toml"));
  return Simulation(plan.world, plan.settings);
}

TEST(FrictionalPile, AContactsHistoryDoesNotDependOnWhenTheListWasRebuilt) {
  // With fewer pairs than a threaded scatter takes, each grain sums its forces in the order of
  // the pair list, which the skin does not change: the two runs differ only in when their lists
  // were rebuilt, and a spring lost or misplaced at a rebuild would show.
  for (const char* method : {"md", "fire"}) {
    Simulation thin = smallPile(method, 0.02);
    Simulation thick = smallPile(method, 0.4);
    ASSERT_LT(thick.neighbors().pairs().size(), 8192u);
    const RelaxResult a = thin.relax();
    const RelaxResult b = thick.relax();
    ASSERT_TRUE(a.converged()) << method;
    EXPECT_GT(thin.neighbors().builds(), thick.neighbors().builds()) << method;
    EXPECT_EQ(a.last.step, b.last.step) << method;
    EXPECT_EQ(thin.world().particles.position, thick.world().particles.position) << method;
    EXPECT_EQ(thin.world().particles.angle, thick.world().particles.angle) << method;
  }
}

TEST(FrictionalPile, AResumedRunEndsBitForBitLikeTheWholeOne) {
  for (const char* method : {"md", "fire"}) {
    Simulation whole = smallPile(method, 0.05);
    const RelaxResult full = whole.relax();
    ASSERT_TRUE(full.converged()) << method;
    const long cut = full.last.step / 2 / whole.settings().checkEvery * whole.settings().checkEvery;
    Simulation stopped = smallPile(method, 0.05);
    stopped.relax([&](const StateCheck& c) { return c.step < cut; });
    ASSERT_EQ(stopped.steps(), cut) << method;
    const std::filesystem::path file =
        std::filesystem::path(testing::TempDir()) / "frictional-pile.gpck";
    writeCheckpoint(file, Checkpoint{"x", "", {}, stopped.state()});
    const RelaxState saved = readCheckpoint(file).state;
    std::filesystem::remove(file);
    double stored = 0.0;
    for (const ContactSpring& s : saved.neighbors.springs) stored += std::abs(s.tangential);
    EXPECT_GT(stored, 0.0) << method;

    Simulation resumed = smallPile(method, 0.05);
    resumed.restore(saved);
    const RelaxResult rest = resumed.relax();
    EXPECT_EQ(rest.last.step, full.last.step) << method;
    EXPECT_EQ(resumed.world().particles.position, whole.world().particles.position) << method;
    EXPECT_EQ(resumed.world().particles.angularVelocity, whole.world().particles.angularVelocity)
        << method;
  }
}

}  // namespace
}  // namespace granpile
