// Newton's start from a smaller pile: the static displacements of pile L/2, scaled by s = 2 and
// read at x/2, estimate those of pile L to a few per cent, and its closed contacts predict
// those of pile L.

#include "granpile/scenario/coarse_start.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>

#include "granpile/contact/pair_forces.hpp"
#include "granpile/relax/simulation.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

RunPlan newtonPlan(const std::string& law, int bottomCount) {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/" + law + ".toml";
  return planRun(parseScenarioFile(path, {"pile.L=" + std::to_string(bottomCount),
                                          "relax.method=\"newton\"", "relax.residual=1e-10"}));
}

// The contacts pile L/2 predicts closed against those of the static pile L: nearly all of them.
void expectClosedContactsPredicted(const Simulation& exact, const std::vector<IndexPair>& predicted,
                                   int bottomCount) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> closed;
  for (const Contact& c :
       closedContacts(exact.world().law, exact.neighbors().pairs(), exact.world().particles)) {
    closed.emplace(c.i, c.j);
  }
  long hits = 0;
  for (const IndexPair q : predicted) hits += closed.contains({q.i, q.j}) ? 1 : 0;
  const double found = static_cast<double>(hits) / static_cast<double>(closed.size());
  const double right = static_cast<double>(hits) / static_cast<double>(predicted.size());
  std::printf("L = %d: %zu closed, %zu predicted: %.2f %% of them found, %.2f %% right\n",
              bottomCount, closed.size(), predicted.size(), 100.0 * found, 100.0 * right);
  // Measured 98.7-98.9 % found and 98.4-98.9 % right at L = 100, 99.5 % and 99.2-99.5 % at
  // L = 200: the misses lie where the contact network of pile L differs from a scaled pile L/2.
  EXPECT_GT(found, 0.97) << "L = " << bottomCount;
  EXPECT_GT(right, 0.97) << "L = " << bottomCount;
}

class CoarseStart : public testing::TestWithParam<std::string> {};

TEST_P(CoarseStart, EstimatesTheStaticStateFromThePileOfHalfTheSize) {
  for (const int bottomCount : {100, 200}) {
    const RunPlan lattice = newtonPlan(GetParam(), bottomCount);
    RunPlan estimate = lattice;
    const std::vector<CoarsePileSolve> solves = startFromSmallerPile(estimate);
    ASSERT_FALSE(solves.empty());
    EXPECT_EQ(solves.back().bottomCount, bottomCount / 2);
    EXPECT_FALSE(estimate.newtonStart.fromLattice);
    // The smallest pile starts from the lattice, whose first step holds the touching pairs;
    // at these sizes every estimate's Hessian is positive definite, and nothing is held.
    for (const CoarsePileSolve& c : solves) {
      EXPECT_EQ(c.heldAtStart, c.bottomCount == solves.front().bottomCount) << c.bottomCount;
    }
    // Pile L/2 ends at a verified minimum (pile L starts from no saddle); the piles below it
    // are not checked.
    for (const CoarsePileSolve& c : solves) {
      EXPECT_EQ(c.minimumVerified, c.bottomCount == bottomCount / 2) << c.bottomCount;
    }
    // Each smaller pile keeps (design overlap / d0) L^2, up to an overlap of 1e-2 d0.
    for (const CoarsePileSolve& c : solves) {
      const double ratio = static_cast<double>(bottomCount) / c.bottomCount;
      EXPECT_DOUBLE_EQ(c.maxOverlap, std::min(1e-2, 1e-4 * ratio * ratio)) << c.bottomCount;
    }
    Simulation exact(lattice.world, lattice.settings);
    ASSERT_TRUE(exact.relax().converged());
    expectClosedContactsPredicted(exact, estimate.newtonStart.closedAtStart, bottomCount);
    const ParticleStore& p = lattice.world.particles;
    double largest = 0.0;
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 u = exact.world().particles.position[i] - p.position[i];
      const Vec2 guess = estimate.world.particles.position[i] - p.position[i];
      largest = std::max(largest, length(u));
      worst = std::max(worst, length(guess - u));
    }
    // The piles are alike only up to their discreteness (the apex, the steps of the slopes, the
    // layer counts floor((L-1)/3)), so the estimate is off by a few per cent, less for larger
    // piles: measured 4.5 % (linear) and 3.5 % (Hertz) of the largest displacement at L = 100,
    // 0.56 % and 0.42 % at L = 200. Matching the heights or the base widths instead of L did
    // worse (7.1 % and 4.9 % for the linear law at L = 100).
    EXPECT_LT(worst, (bottomCount == 100 ? 0.06 : 0.01) * largest)
        << "L = " << bottomCount << ": largest displacement " << largest;
    std::printf("%s L = %d: estimate off by %.2f %% of the largest displacement\n",
                GetParam().c_str(), bottomCount, 100.0 * worst / largest);
  }
}

TEST(CoarseStartOff, LeavesTheLatticeWhenSwitchedOffOrTooSmall) {
  RunPlan off = planRun(
      parseScenarioFile(std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/linear.toml",
                        {"pile.L=100", "relax.method=\"newton\"", "relax.coarse_start=false"}));
  const std::vector<Vec2> before = off.world.particles.position;
  EXPECT_TRUE(startFromSmallerPile(off).empty());
  EXPECT_EQ(off.world.particles.position, before);
  EXPECT_TRUE(off.newtonStart.fromLattice);
  RunPlan small = newtonPlan("linear", 49);  // L/2 = 24 is below the smallest coarse pile
  EXPECT_TRUE(startFromSmallerPile(small).empty());
  RunPlan md = planRun(parseScenarioFile(
      std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/linear.toml", {"pile.L=100"}));
  EXPECT_TRUE(startFromSmallerPile(md).empty());
}

TEST(CoarseStartStopped, LeavesTheLatticeAndSaysWhichPilesStopped) {
  RunPlan plan = newtonPlan("linear", 100);
  const std::vector<Vec2> before = plan.world.particles.position;
  std::vector<int> asked;
  const std::vector<CoarsePileSolve> solves =
      startFromSmallerPile(plan, [&](int bottomCount, const StateCheck&) {
        asked.push_back(bottomCount);
        return false;  // as after SIGINT
      });
  ASSERT_EQ(solves.size(), 2U);
  EXPECT_EQ(solves[0].bottomCount, 25);
  EXPECT_EQ(solves[1].bottomCount, 50);
  EXPECT_FALSE(solves[0].converged);
  EXPECT_FALSE(solves[1].converged);
  EXPECT_EQ(asked, (std::vector<int>{25, 50}));  // each stopped at its first check
  EXPECT_EQ(plan.world.particles.position, before);
  EXPECT_TRUE(plan.newtonStart.fromLattice);
}

INSTANTIATE_TEST_SUITE_P(Laws, CoarseStart, testing::Values("linear", "hertz"));

}  // namespace
}  // namespace granpile
