// FIRE 2.0 must find the static state damped Gear MD finds (disks, and 12-gons with their
// rotations), and continue bit for bit from a saved state.

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

RunOutcome relaxPaperPile(const std::string& law, const std::vector<std::string>& overrides) {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/" + law + ".toml";
  return runPlan(planRun(parseScenarioFile(path, overrides)));
}

std::set<std::pair<std::uint32_t, std::uint32_t>> contactSet(const RunOutcome& o) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (const Contact& c : o.contacts) s.emplace(c.i, c.j);
  return s;
}

struct FireCase {
  std::string law;
  int bottomCount;
};

class FireVersusMd : public testing::TestWithParam<FireCase> {};

TEST_P(FireVersusMd, SameStaticState) {
  const FireCase c = GetParam();
  const std::vector<std::string> common = {"pile.L=" + std::to_string(c.bottomCount),
                                           "relax.residual=1e-8", "relax.ke_over_pe=1e-20"};
  std::vector<std::string> fire = common;
  fire.push_back("relax.method=\"fire\"");
  const RunOutcome md = relaxPaperPile(c.law, common);
  const RunOutcome fi = relaxPaperPile(c.law, fire);
  ASSERT_TRUE(md.relax.converged());
  ASSERT_TRUE(fi.relax.converged());
  // FIRE needs an order of magnitude fewer steps (measured 900 against 11000 at L = 100).
  EXPECT_LT(fi.relax.last.step, md.relax.last.step);

  EXPECT_EQ(contactSet(md), contactSet(fi));
  const double d0 = md.plan.pile.diameter;
  double peak = 0.0;
  for (std::size_t i = 0; i < md.particles.size(); ++i) {
    EXPECT_NEAR(md.particles.position[i].x, fi.particles.position[i].x, 1e-9 * d0) << i;
    EXPECT_NEAR(md.particles.position[i].z, fi.particles.position[i].z, 1e-9 * d0) << i;
    EXPECT_NEAR(md.particles.angle[i], fi.particles.angle[i], 1e-9) << i;
    peak = std::max(peak, md.analysis.stress[i].zz);
  }
  for (std::size_t i = 0; i < md.particles.size(); ++i) {
    EXPECT_NEAR(md.analysis.stress[i].zz, fi.analysis.stress[i].zz, 1e-6 * peak) << i;
    EXPECT_NEAR(md.analysis.stress[i].xx, fi.analysis.stress[i].xx, 1e-6 * peak) << i;
    EXPECT_NEAR(md.analysis.stress[i].xz, fi.analysis.stress[i].xz, 1e-6 * peak) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Piles, FireVersusMd,
                         testing::Values(FireCase{"linear", 40}, FireCase{"hertz", 40},
                                         FireCase{"polygon", 40}, FireCase{"linear", 100},
                                         FireCase{"hertz", 100}),
                         [](const auto& testInfo) {
                           return testInfo.param.law + "_L" +
                                  std::to_string(testInfo.param.bottomCount);
                         });

TEST(Fire, ContinuesBitForBitFromASavedState) {
  const RunPlan plan = planRun(parseScenarioText(
      "[pile]\nL = 40\n[contact]\ne = 0.5\n[relax]\nmethod = \"fire\"\n", "fire.toml"));
  Simulation whole(plan.world, plan.settings);
  for (int s = 0; s < 150; ++s) whole.step();
  const RelaxState saved = whole.state();
  for (int s = 0; s < 150; ++s) whole.step();

  Simulation resumed(plan.world, plan.settings);
  resumed.restore(saved);
  for (int s = 0; s < 150; ++s) resumed.step();
  EXPECT_EQ(whole.world().particles.position, resumed.world().particles.position);
  EXPECT_EQ(whole.world().particles.velocity, resumed.world().particles.velocity);
}

}  // namespace
}  // namespace granpile
