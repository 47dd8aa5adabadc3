// Newton's steps on a region of a pile (relax/local_relax.hpp): H's principal block against the
// whole H, the region balanced with every other grain where it was, and a pile pushed off its
// static state and let go everywhere coming back to it.

#include "granpile/relax/local_relax.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "granpile/energy/pile_energy.hpp"
#include "granpile/neighbor/verlet_list.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

// The mobile grain nearest to the middle of the pile.
std::size_t middleGrain(const ParticleStore& p) {
  double zMax = 0.0;
  for (const Vec2 q : p.position) zMax = std::max(zMax, q.z);
  std::size_t best = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isFixed(i)) continue;
    if (lengthSquared(p.position[i] - Vec2{0.0, 0.4 * zMax}) <
        lengthSquared(p.position[best] - Vec2{0.0, 0.4 * zMax})) {
      best = i;
    }
  }
  return best;
}

// A static L = 40 linear pile (Newton), its energy from there (u = 0 is static) and its list.
struct StaticPile {
  StaticPile()
      : outcome(runPlan(planRun(
            parseScenarioFile(std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/linear.toml",
                              {"pile.L=40", "relax.method=\"newton\"", "relax.residual=1e-12"})))),
        energy(outcome.particles, outcome.plan.world.law, outcome.plan.world.gravity),
        list(outcome.plan.settings.skin) {
    list.build(outcome.particles);
  }
  const ParticleStore& particles() const { return outcome.particles; }
  double weight() const { return particles().mass.back() * outcome.plan.world.gravity; }
  LocalRelaxSettings settings(double radius) const {
    const double dt = outcome.plan.settings.dt;
    return {radius, outcome.plan.world.gravity, 1e-9,
            50,     outcome.plan.settings.skin, 1e-8 / (dt * dt)};
  }
  // Zero but for the grain nearest to the middle of the pile (`grain`), pushed by a sixth of the
  // largest overlap: its forces no longer balance.
  Eigen::VectorXd pushed() const {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(energy.dofs());
    u.segment<2>(energy.unknownOf(grain)) = Eigen::Vector2d(2e-8, -1e-8);
    return u;
  }
  double diameter() const { return 2.0 * particles().radius[grain]; }
  RunOutcome outcome;
  PileEnergy energy;
  VerletList list;
  std::size_t grain = middleGrain(outcome.particles);
};

std::vector<std::size_t> pairsOf(std::span<const IndexPair> pairs, std::size_t grain) {
  std::vector<std::size_t> found;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (pairs[k].i == grain || pairs[k].j == grain) found.push_back(k);
  }
  return found;
}

TEST(PileEnergy, LocalHessianIsThePrincipalBlockOfTheWholeHessian) {
  const StaticPile pile;
  const PileEnergy& energy = pile.energy;
  const std::span<const IndexPair> pairs = pile.list.pairs();
  // A loaded state where no force balances: every unknown nudged.
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(energy.dofs(), -1.0, 1.0) * 1e-9;
  HessianPattern whole = energy.hessianPattern(pairs);
  energy.hessian(u, pairs, whole);
  const Eigen::SparseMatrix<double> wholeH = whole.lower.selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd h(wholeH);
  // The grains left of the axis, numbered from the last one down.
  const ParticleStore& p = pile.particles();
  std::vector<int> localGrain(p.size(), -1);
  std::vector<long> unknownOf;
  for (std::size_t i = p.size(); i-- > 0;) {
    if (energy.unknownOf(i) < 0 || p.position[i].x >= 0.0) continue;
    localGrain[i] = static_cast<int>(unknownOf.size());
    unknownOf.push_back(energy.unknownOf(i));
  }
  ASSERT_GT(unknownOf.size(), 50U);
  const auto grains = static_cast<int>(unknownOf.size());
  const Eigen::SparseMatrix<double> localH =
      energy.localHessian(u, pairs, localGrain, grains).selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd local(localH);
  ASSERT_EQ(local.rows(), 2 * grains);
  const double scale = h.cwiseAbs().maxCoeff();
  for (int a = 0; a < 2 * grains; ++a) {
    for (int b = 0; b < 2 * grains; ++b) {
      EXPECT_NEAR(local(a, b), h(unknownOf[a / 2] + a % 2, unknownOf[b / 2] + b % 2), 1e-12 * scale)
          << a << "," << b;
    }
  }
}

TEST(LocalRelax, BalancesTheRegionAndHoldsEveryOtherGrain) {
  const StaticPile pile;
  const ParticleStore& p = pile.particles();
  const std::span<const IndexPair> pairs = pile.list.pairs();
  const std::size_t grain = pile.grain;
  const Eigen::VectorXd pushed = pile.pushed();
  Eigen::VectorXd u = pushed;
  const double before = pile.energy.energy(u, pairs);
  const double d0 = pile.diameter();
  const LocalRelaxResult r = relaxAround(pile.energy, pairs, pairsOf(pairs, grain), p.position,
                                         pile.settings(3.0 * d0), u);
  EXPECT_GT(r.grains, 20);
  EXPECT_LT(r.grains, static_cast<long>(p.size()) / 2);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_LT(pile.energy.energy(u, pairs), before);
  // Every grain within the radius of the pushed grain or a partner balances; every other stays.
  const Eigen::VectorXd g = pile.energy.gradient(u, pairs);
  long moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const long ki = pile.energy.unknownOf(i);
    if (ki < 0) continue;
    const bool inRegion = u.segment<2>(ki) != pushed.segment<2>(ki);
    moved += inRegion ? 1 : 0;
    if (lengthSquared(p.position[i] - p.position[grain]) > std::pow(4.5 * d0, 2)) {
      EXPECT_FALSE(inRegion) << i;
    }
    if (inRegion) {
      EXPECT_LT(std::hypot(g[ki], g[ki + 1]), 1e-9 * pile.weight()) << i;
    }
  }
  EXPECT_GT(moved, 20);
}

TEST(LocalRelax, WithTheWholePileAsItsRegionReturnsToTheStaticState) {
  const StaticPile pile;
  const std::span<const IndexPair> pairs = pile.list.pairs();
  Eigen::VectorXd u = pile.pushed();
  const LocalRelaxResult r =
      relaxAround(pile.energy, pairs, pairsOf(pairs, pile.grain), pile.particles().position,
                  pile.settings(100.0 * pile.diameter()), u);
  EXPECT_EQ(r.grains, pile.energy.dofs() / 2);
  EXPECT_LT(r.residual, 1e-9);
  // The static state the pile was pushed from (overlaps of about 1e-7 m).
  EXPECT_LT(u.cwiseAbs().maxCoeff(), 1e-13);
}

}  // namespace
}  // namespace granpile
