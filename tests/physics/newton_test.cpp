// The Newton static solver: its energy's gradient and Hessian against finite differences, its
// quadratic convergence, the same static state as Gear MD, and a saddle it must leave.

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "granpile/core/parallel.hpp"
#include "granpile/energy/mirror_symmetry.hpp"
#include "granpile/energy/pile_energy.hpp"
#include "granpile/neighbor/verlet_list.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

RunPlan planPaperPile(const std::string& law, const std::vector<std::string>& overrides) {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/" + law + ".toml";
  return planRun(parseScenarioFile(path, overrides));
}

RunOutcome relaxPaperPile(const std::string& law, const std::vector<std::string>& overrides) {
  return runPlan(planPaperPile(law, overrides));
}

class NewtonLaw : public testing::TestWithParam<std::string> {};

TEST_P(NewtonLaw, GradientAndHessianMatchFiniteDifferencesOfTheEnergy) {
  // A loaded state: a small pile relaxed by MD, then nudged so that no force balances exactly.
  RunOutcome md = relaxPaperPile(GetParam(), {"pile.L=10", "relax.residual=1e-3"});
  ParticleStore& p = md.particles;
  VerletList list(md.plan.settings.skin);
  list.build(p);
  const PileEnergy energy(p, md.plan.world.law, md.plan.world.gravity);
  Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(energy.dofs(), -1.0, 1.0) * 2e-9;
  const double weight = p.mass.back() * md.plan.world.gravity;
  const double stiffness = md.plan.derived.linearStiffness;
  const double step = 1e-11;  // m, against overlaps of about 1e-7 m
  // Exact, and with every open candidate pair held closed by a spring (HeldPairs) as Newton's
  // first step from an estimate holds the contacts it expects.
  const std::vector<char> none;
  const std::vector<char> all(list.pairs().size(), 1);
  for (const std::vector<char>* heldMask : {&none, &all}) {
    const HeldPairs held{*heldMask, stiffness};
    const Eigen::VectorXd g = energy.gradient(u, list.pairs(), held);
    HessianPattern pattern = energy.hessianPattern(list.pairs());
    energy.hessian(u, list.pairs(), pattern, held);
    const Eigen::SparseMatrix<double> h = pattern.lower.selfadjointView<Eigen::Lower>();
    for (Eigen::Index k = 0; k < energy.dofs(); ++k) {
      Eigen::VectorXd plus = u, minus = u;
      plus[k] += step;
      minus[k] -= step;
      const double fd =
          (energy.energy(plus, list.pairs(), held) - energy.energy(minus, list.pairs(), held)) /
          (2 * step);
      EXPECT_NEAR(g[k], fd, 1e-5 * weight) << k;
      const Eigen::VectorXd column =
          (energy.gradient(plus, list.pairs(), held) - energy.gradient(minus, list.pairs(), held)) /
          (2 * step);
      for (Eigen::Index r = 0; r < energy.dofs(); ++r) {
        EXPECT_NEAR(h.coeff(r, k), column[r], 1e-4 * stiffness) << r << "," << k;
      }
    }
    EXPECT_GT(h.nonZeros(), 4 * energy.dofs());  // contacts couple the grains
  }
  // Held springs pull the open pairs together: the held energy is higher.
  EXPECT_GT(energy.energy(u, list.pairs(), HeldPairs{all, stiffness}),
            energy.energy(u, list.pairs()));
}

// The pattern written in compressed form against the entries listed one by one: each grain's
// diagonal block and each candidate pair's block between two mobile grains, lower triangle, every
// entry once, and every slot at its entry. A moved pattern keeps them all.
TEST(HessianPattern, HoldsEachGrainsAndEachCandidatePairsBlockOnceAtItsSlots) {
  const RunPlan plan = planPaperPile("linear", {"pile.L=12"});
  const ParticleStore& p = plan.world.particles;
  VerletList list(plan.settings.skin);
  list.build(p);
  const PileEnergy energy(p, plan.world.law, plan.world.gravity);
  HessianPattern built = energy.hessianPattern(list.pairs());
  const HessianPattern h = std::move(built);  // swapped, not copied (HessianPattern)

  std::vector<long> unknown(p.size(), -1);
  for (long i = 0, next = 0; i < static_cast<long>(p.size()); ++i) {
    if (!p.isFixed(static_cast<std::size_t>(i))) unknown[static_cast<std::size_t>(i)] = 2 * next++;
  }
  using Entry = std::pair<long, long>;  // (row, column)
  std::set<Entry> expected;
  for (long k = 0; k < energy.dofs(); k += 2) expected.insert({{k, k}, {k + 1, k}, {k + 1, k + 1}});
  for (const IndexPair pair : list.pairs()) {
    const long ui = unknown[pair.i], uj = unknown[pair.j];
    if (ui < 0 || uj < 0) continue;
    const long hi = std::max(ui, uj), lo = std::min(ui, uj);
    expected.insert({{hi, lo}, {hi, lo + 1}, {hi + 1, lo}, {hi + 1, lo + 1}});
  }
  std::vector<Entry> stored(static_cast<std::size_t>(h.lower.nonZeros()));
  for (Eigen::Index column = 0; column < h.lower.outerSize(); ++column) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(h.lower, column); it; ++it) {
      stored[static_cast<std::size_t>(&it.value() - h.lower.valuePtr())] = {it.row(), column};
      EXPECT_EQ(it.value(), 0.0);
    }
  }
  EXPECT_EQ(std::set<Entry>(stored.begin(), stored.end()), expected);
  EXPECT_EQ(stored.size(), expected.size());  // no entry twice

  for (long k = 0; k < energy.dofs(); k += 2) {
    const auto& self = h.selfSlot[static_cast<std::size_t>(k / 2)];
    EXPECT_EQ(stored[self[0]], Entry(k, k));
    EXPECT_EQ(stored[self[1]], Entry(k + 1, k));
    EXPECT_EQ(stored[self[2]], Entry(k + 1, k + 1));
  }
  ASSERT_EQ(h.pairSlot.size(), list.pairs().size());
  for (std::size_t k = 0; k < h.pairSlot.size(); ++k) {
    const long ui = unknown[list.pairs()[k].i], uj = unknown[list.pairs()[k].j];
    if (ui < 0 || uj < 0) {
      EXPECT_EQ(h.pairSlot[k][0], -1);
      continue;
    }
    const long hi = std::max(ui, uj), lo = std::min(ui, uj);
    EXPECT_EQ(stored[h.pairSlot[k][0]], Entry(hi, lo));
    EXPECT_EQ(stored[h.pairSlot[k][1]], Entry(hi, lo + 1));
    EXPECT_EQ(stored[h.pairSlot[k][2]], Entry(hi + 1, lo));
    EXPECT_EQ(stored[h.pairSlot[k][3]], Entry(hi + 1, lo + 1));
  }
}

// Above kMinParallelLoop pairs the energy and gradient run over a Verlet list's blocks, the even
// ones at once and then the odd ones (core/pair_blocks.hpp). On an L = 150 pile (3 825 grains,
// about 11 000 pairs) they and the Hessian (one part of its values at this size; the test below
// takes two) agree with the same pairs taken in the reverse order (not sorted by i: one block)
// to round-off, and give the same bits on one thread and on two.
TEST(PileEnergy, SumsOverBlocksAsInOrderAndAlikeOnOneAndTwoThreads) {
  const RunPlan plan = planPaperPile("hertz", {"pile.L=150"});
  const ParticleStore& p = plan.world.particles;
  VerletList list(plan.settings.skin);
  list.build(p);
  ASSERT_GT(static_cast<std::ptrdiff_t>(list.pairs().size()), kMinParallelLoop);
  const std::vector<IndexPair> reversed(list.pairs().rbegin(), list.pairs().rend());
  ASSERT_GT(PairBlocks::of(list.pairs(), p.size()).count(), 2U);
  ASSERT_EQ(PairBlocks::of(reversed, p.size()).count(), 1U);
  const PileEnergy energy(p, plan.world.law, plan.world.gravity);
  // Every grain pressed towards the axis and down by up to 1e-3 d0: thousands of contacts load.
  Eigen::VectorXd u(energy.dofs());
  for (Eigen::Index k = 0; k < u.size(); k += 2) {
    u[k] = -1e-3 * plan.pile.diameter * std::sin(0.37 * static_cast<double>(k));
    u[k + 1] = -1e-3 * plan.pile.diameter * std::abs(std::cos(0.21 * static_cast<double>(k)));
  }
  struct Sums {
    double energy;
    Eigen::VectorXd gradient;
    Eigen::SparseMatrix<double> hessian;
  };
  const auto sums = [&](std::span<const IndexPair> pairs) {
    HessianPattern h = energy.hessianPattern(pairs);
    energy.hessian(u, pairs, h);
    return Sums{energy.energy(u, pairs), energy.gradient(u, pairs), h.lower};
  };
  const Sums inOrder = sums(reversed);
  std::vector<Sums> blocked;
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    blocked.push_back(sums(list.pairs()));
  }
  omp_set_num_threads(saved);
  ASSERT_GT(inOrder.hessian.norm(), 0.0);
  EXPECT_NEAR(blocked[0].energy, inOrder.energy, 1e-12 * std::abs(inOrder.energy));
  EXPECT_LT((blocked[0].gradient - inOrder.gradient).norm(), 1e-12 * inOrder.gradient.norm());
  EXPECT_LT((blocked[0].hessian - inOrder.hessian).norm(), 1e-12 * inOrder.hessian.norm());
  EXPECT_EQ(blocked[0].energy, blocked[1].energy);
  EXPECT_EQ(blocked[0].gradient, blocked[1].gradient);
  EXPECT_EQ(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(blocked[0].hessian.valuePtr(),
                                                              blocked[0].hessian.nonZeros())),
            Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(blocked[1].hessian.valuePtr(),
                                                              blocked[1].hessian.nonZeros())));
}

// The Hessian and its mirror block are written by parts of their values, one per thread, each
// entry summed over the pairs in the list's order: a pattern cut for two threads gives the bits of
// one cut for one, on the L = 400 pile (whose mirror block is large enough for two parts) at a
// displacement that loads thousands of contacts.
TEST(PileEnergy, WritesTheHessianAndItsMirrorBlockInTheListsOrderOnAnyNumberOfThreads) {
  const RunPlan plan = planPaperPile("linear", {"pile.L=400"});
  const ParticleStore& p = plan.world.particles;
  VerletList list(plan.settings.skin);
  list.build(p);
  const std::optional<MirrorSymmetry> mirror = MirrorSymmetry::find(p, 0.0);
  ASSERT_TRUE(mirror.has_value());
  const MirrorBasis basis(*mirror, Parity::Symmetric);
  const PileEnergy energy(p, plan.world.law, plan.world.gravity);
  Eigen::VectorXd u(energy.dofs());
  for (Eigen::Index k = 0; k < u.size(); k += 2) {
    u[k] = -1e-3 * plan.pile.diameter * std::sin(0.37 * static_cast<double>(k));
    u[k + 1] = -1e-3 * plan.pile.diameter * std::abs(std::cos(0.21 * static_cast<double>(k)));
  }
  const auto values = [](const HessianPattern& h) {
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(h.lower.valuePtr(), h.lower.nonZeros()));
  };
  std::vector<Eigen::VectorXd> whole, block;
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    HessianPattern h = energy.hessianPattern(list.pairs());
    HessianPattern b = energy.hessianPattern(list.pairs(), basis);
    EXPECT_EQ(h.partPairs.size(), static_cast<std::size_t>(threads));
    EXPECT_EQ(b.partPairs.size(), static_cast<std::size_t>(threads));
    energy.hessian(u, list.pairs(), h);
    energy.hessian(u, list.pairs(), b);
    whole.push_back(values(h));
    block.push_back(values(b));
  }
  omp_set_num_threads(saved);
  ASSERT_GT(whole[0].norm(), 0.0);
  ASSERT_GT(block[0].norm(), 0.0);
  EXPECT_EQ(whole[0], whole[1]);
  EXPECT_EQ(block[0], block[1]);
}

std::set<std::pair<std::uint32_t, std::uint32_t>> contactSet(const RunOutcome& o) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (const Contact& c : o.contacts) s.emplace(c.i, c.j);
  return s;
}

// The largest distance, m, between a particle's final positions in two runs of the same pile.
double largestShift(const RunOutcome& a, const RunOutcome& b) {
  double largest = 0.0;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    largest = std::max(largest, length(a.particles.position[i] - b.particles.position[i]));
  }
  return largest;
}

// L = 40 starts from the lattice; L = 100 from the static pile L = 50 (itself from L = 25), with
// relax.coarse_start = false from the lattice, with CHOLMOD's supernodal factorisation instead of
// the simplicial one that "auto" takes at this size, and on all the unknowns instead of the
// symmetric half (relax.mirror_symmetry = false): every run must land on MD's state.
TEST_P(NewtonLaw, ReachesMdsStaticStateQuadraticallyAndAtAMinimum) {
  struct Start {
    const char* size;
    const char* option;
    std::vector<int> coarsePiles;
  };
  std::map<std::string, RunOutcome> mdOf;  // by size
  for (const Start& start : {Start{"pile.L=40", "relax.coarse_start=true", {}},
                             Start{"pile.L=100", "relax.coarse_start=true", {25, 50}},
                             Start{"pile.L=100", "relax.coarse_start=false", {}},
                             Start{"pile.L=100", "relax.factorisation=\"supernodal\"", {25, 50}},
                             Start{"pile.L=100", "relax.mirror_symmetry=false", {25, 50}}}) {
    const std::string label = std::string(start.size) + " " + start.option;
    if (!mdOf.contains(start.size)) {
      mdOf.emplace(start.size, relaxPaperPile(GetParam(), {start.size, "relax.residual=1e-8",
                                                           "relax.ke_over_pe=1e-20"}));
    }
    const RunOutcome& md = mdOf.at(start.size);
    // To 1e-12, not the 1e-10 of the targets: the linear solves loosen only below a residual of
    // sqrt(10 x target) (newton_relax.cpp), 3e-6 here, so the steps whose order is measured
    // below are solved to 1e-2 of the residual: Newton's own.
    const RunOutcome nt = relaxPaperPile(
        GetParam(), {start.size, start.option, "relax.residual=1e-12", "relax.method=\"newton\""});
    ASSERT_TRUE(md.relax.converged()) << label;
    ASSERT_TRUE(nt.relax.converged()) << label << " " << nt.relax.reason;
    std::vector<int> coarsePiles;
    for (const CoarsePileSolve& c : nt.coarsePiles) {
      EXPECT_TRUE(c.converged) << label << " L = " << c.bottomCount;
      coarsePiles.push_back(c.bottomCount);
    }
    EXPECT_EQ(coarsePiles, start.coarsePiles) << label;
    EXPECT_TRUE(nt.relax.newton->minimumVerified) << label;
    EXPECT_EQ(nt.relax.newton->mirrorSymmetric,
              std::string(start.option) != "relax.mirror_symmetry=false")
        << label;
    EXPECT_LT(nt.relax.last.maxResidual, 1e-12) << label;
    EXPECT_EQ(contactSet(md), contactSet(nt)) << label;
    double peak = 0.0;
    for (const Stress2& s : md.analysis.stress) peak = std::max(peak, s.zz);
    for (std::size_t i = 0; i < md.particles.size(); ++i) {
      if (md.particles.layer[i] != 1) continue;
      EXPECT_NEAR(md.analysis.stress[i].zz, nt.analysis.stress[i].zz, 1e-4 * peak) << i;
      EXPECT_NEAR(md.analysis.stress[i].xx, nt.analysis.stress[i].xx, 1e-4 * peak) << i;
      EXPECT_NEAR(md.analysis.stress[i].xz, nt.analysis.stress[i].xz, 1e-4 * peak) << i;
    }
    // The order estimated from the last three residuals above round-off,
    // p = log(r3/r2)/log(r2/r1), is 2 for r_(k+1) = C r_k^2: Newton's order where the Hessian is
    // Lipschitz (linear law, measured 3.9 to 19). Hertz's stiffness 1.5 k delta^(1/2) is only
    // Hoelder continuous with exponent 1/2 at a contact that barely touches (at L = 100 the
    // smallest overlap is 1e-4 of the median), and the order is then 1 + 1/2 (measured 1.62
    // from the coarse start, 1.97 from the lattice).
    const double least = GetParam() == "hertz" ? 1.45 : 1.8;
    const std::vector<double>& r = nt.relax.newton->residuals;
    std::size_t last = r.size() - 1;
    while (last > 2 && r[last] < 1e-12) --last;
    const double order = std::log(r[last] / r[last - 1]) / std::log(r[last - 1] / r[last - 2]);
    std::printf("%s %s: %ld Newton iterations, order %.2f from %.2e %.2e %.2e\n",
                GetParam().c_str(), label.c_str(), nt.relax.last.step, order, r[last - 2],
                r[last - 1], r[last]);
    EXPECT_GT(order, least) << label;
  }
}

// The local steps near a few changed contacts (relax/local_relax.hpp), which run in large piles
// only, switched on for an L = 100 pile from the lattice: the same static state, still symmetric
// and a minimum.
TEST_P(NewtonLaw, StepsNearChangedContactsReachTheSameStaticState) {
  const std::vector<std::string> options{"pile.L=100", "relax.residual=1e-12",
                                         "relax.method=\"newton\"", "relax.coarse_start=false"};
  const RunOutcome plain = relaxPaperPile(GetParam(), options);
  RunPlan plan = planPaperPile(GetParam(), options);
  plan.settings.newton.localMinGrains = 0;
  const RunOutcome local = runPlan(plan);
  ASSERT_TRUE(plain.relax.converged()) << plain.relax.reason;
  ASSERT_TRUE(local.relax.converged()) << local.relax.reason;
  EXPECT_EQ(plain.relax.newton->localIterations, 0);
  EXPECT_GT(local.relax.newton->localIterations, 0);
  EXPECT_TRUE(local.relax.newton->minimumVerified);
  EXPECT_TRUE(local.relax.newton->mirrorSymmetric);
  EXPECT_LT(local.relax.last.maxResidual, 1e-12);
  EXPECT_EQ(contactSet(plain), contactSet(local));
  EXPECT_LT(largestShift(plain, local), 1e-15);  // m, against overlaps of about 1e-7 m
}

// The directions from single-precision factors refined by conjugate gradients
// (NewtonSettings::singleMinUnknowns, for large piles only) switched on for an L = 100 pile
// from the lattice: the same static state as with CHOLMOD's double-precision factors, a minimum
// checked in double precision.
TEST_P(NewtonLaw, SinglePrecisionFactorsReachTheSameStaticState) {
  const std::vector<std::string> options{"pile.L=100", "relax.residual=1e-12",
                                         "relax.method=\"newton\"", "relax.coarse_start=false",
                                         "relax.factorisation=\"supernodal\""};
  const RunOutcome plain = relaxPaperPile(GetParam(), options);
  RunPlan plan = planPaperPile(GetParam(), options);
  plan.settings.newton.singleMinUnknowns = 0;
  const RunOutcome single = runPlan(plan);
  ASSERT_TRUE(plain.relax.converged()) << plain.relax.reason;
  ASSERT_TRUE(single.relax.converged()) << single.relax.reason;
  EXPECT_GT(single.relax.newton->cgIterations,
            plain.relax.newton->cgIterations);  // the refinements
  EXPECT_TRUE(single.relax.newton->minimumVerified);
  EXPECT_LT(single.relax.last.maxResidual, 1e-12);
  EXPECT_EQ(contactSet(plain), contactSet(single));
  EXPECT_LT(largestShift(plain, single), 1e-15);  // m, against overlaps of about 1e-7 m
}

INSTANTIATE_TEST_SUITE_P(Laws, NewtonLaw, testing::Values("linear", "hertz"));

// A disk (index 3) balanced on top of a fixed one (index 0), with two more fixed disks at
// (+-d, `sideHeight`); linear contacts soft enough (overlap 1 % of d) to keep it on the fixed disk
// as it rolls, and the force m g on it from the start.
constexpr double kRadius = 0.75e-3, kDiameter = 2 * kRadius, kMass = 6.6e-6, kStiffness = 4.0;
constexpr double kBalancedHeight = kDiameter - kMass * 9.81 / kStiffness;

World balancedDisk(double sideHeight) {
  World world;
  world.particles.add({0, 0}, kRadius, kMass, true, 0);
  world.particles.add({-kDiameter, sideHeight}, kRadius, kMass, true, 0);
  world.particles.add({kDiameter, sideHeight}, kRadius, kMass, true, 0);
  world.particles.add({0, kBalancedHeight}, kRadius, kMass, false, 1);
  world.law = LinearLaw({kStiffness, 0.0});
  world.gravity = 9.81;
  return world;
}

RelaxSettings smallNewtonSettings() {
  RelaxSettings settings;
  settings.method = RelaxMethod::Newton;
  settings.dt = 1e-6;
  settings.residual = 1e-10;
  settings.skin = 0.5 * kRadius;
  settings.maxSteps = 200;
  return settings;
}

// With either factorisation, which must each see the saddle's negative curvature.
class NewtonSaddle : public testing::TestWithParam<Factorisation> {};

// The balanced disk is in equilibrium, but a saddle of the energy: rolling sideways lowers it,
// and it rolls about 7 degrees down the fixed disk onto one of the two at (+-d, d/2). The system is
// its own mirror image, and the saddle is a minimum among the symmetric states: with the mirror,
// the symmetric block of H is positive definite and the antisymmetric one (the rolling) is not.
TEST_P(NewtonSaddle, LeavesASaddleForAMinimum) {
  const double d = kDiameter;
  for (const bool mirror : {true, false}) {
    RelaxSettings settings = smallNewtonSettings();
    settings.newton.factorisation = GetParam();
    settings.newton.mirror = mirror;
    Simulation sim(balancedDisk(0.5 * d), settings);
    const double before = sim.world().particles.position[3].z;
    const RelaxResult result = sim.relax();
    ASSERT_TRUE(result.converged()) << result.reason;
    EXPECT_TRUE(result.newton->minimumVerified) << mirror;
    EXPECT_GE(result.newton->negativeCurvatureEscapes, 1) << mirror;
    EXPECT_FALSE(result.newton->mirrorSymmetric) << mirror;  // it left the symmetric states
    const Vec2 x = sim.world().particles.position[3];
    EXPECT_GT(std::abs(x.x), 0.1 * d) << mirror;  // it rolled onto a neighbour (sin 7.4 deg)
    EXPECT_LT(std::abs(x.x), 0.15 * d) << mirror;
    EXPECT_LT(x.z, before) << mirror;  // and lost height
    EXPECT_EQ(sim.contacts().size(), 2u) << mirror;
  }
}

INSTANTIATE_TEST_SUITE_P(Factorisations, NewtonSaddle,
                         testing::Values(Factorisation::Simplicial, Factorisation::Supernodal),
                         [](const testing::TestParamInfo<Factorisation>& kind) {
                           return kind.param == Factorisation::Simplicial ? "simplicial"
                                                                          : "supernodal";
                         });

// The balanced disk again, now between two fixed disks at its height that it touches at zero
// overlap. Rolling sideways closes one of them, so the balance is stable (the energy rises both
// ways), but the Hessian of the closed contact alone has the rolling mode's negative curvature,
// -f/r: the escape finds no step that lowers the energy, and the run ends at once (the same
// state would give the same direction again), static, not verified, with the reason.
TEST(NewtonEscape, EndsAtOnceWhereNoStepAlongTheNegativeCurvatureLowersTheEnergy) {
  const World world = balancedDisk(kBalancedHeight);
  const RelaxSettings settings = smallNewtonSettings();
  VerletList list(settings.skin);
  list.update(world.particles);
  const PileEnergy energy(world.particles, world.law, world.gravity);
  const Eigen::VectorXd balanced = Eigen::VectorXd::Zero(energy.dofs());
  for (const double step : {1e-9, 1e-7, 1e-5}) {  // m, sideways
    for (const double sign : {1.0, -1.0}) {
      Eigen::VectorXd rolled = balanced;
      rolled[0] = sign * step;
      EXPECT_GT(energy.energy(rolled, list.pairs()), energy.energy(balanced, list.pairs()))
          << sign * step;
    }
  }
  Simulation sim(world, settings);
  const RelaxResult result = sim.relax();
  EXPECT_EQ(result.ending, RelaxEnding::Aborted);
  EXPECT_NE(result.reason.find("not a verified minimum"), std::string::npos) << result.reason;
  EXPECT_FALSE(result.newton->minimumVerified);
  EXPECT_EQ(result.newton->negativeCurvatureEscapes, 1);
  EXPECT_LT(result.last.maxResidual, settings.residual);
  EXPECT_EQ(sim.world().particles.position[3].x, 0.0);  // still balanced
  EXPECT_EQ(sim.contacts().size(), 1u);
}

// A Newton run stopped after two iterations leaves a checkpoint state at its iterate, and resumed
// from it ends at the uninterrupted run's static state, in fewer iterations than that run took
// from its smaller piles (before, the state held the pile it started from, and a resumed run
// began again from the untouched lattice).
TEST(NewtonCheckpoint, ResumesFromTheIterateItStoppedAt) {
  const RunPlan plan =
      planPaperPile("hertz", {"pile.L=100", "relax.residual=1e-10", "relax.method=\"newton\""});
  const RunOutcome whole = runPlan(plan);
  ASSERT_EQ(whole.relax.ending, RelaxEnding::Static);
  const RunOutcome stopped =
      runPlan(plan, [](const StateCheck& c, const Simulation&) { return c.step < 2; });
  ASSERT_EQ(stopped.relax.ending, RelaxEnding::Stopped);
  const auto& iterate = std::get<NewtonState>(stopped.finalState.method).position;
  EXPECT_EQ(iterate, stopped.particles.position);
  EXPECT_NE(iterate, plan.world.particles.position);
  const RunOutcome resumed = runPlan(plan, {}, &stopped.finalState);
  ASSERT_EQ(resumed.relax.ending, RelaxEnding::Static);
  EXPECT_TRUE(resumed.relax.newton->minimumVerified);
  EXPECT_LT(resumed.relax.last.step - 2, whole.relax.last.step);
  EXPECT_EQ(contactSet(resumed), contactSet(whole));
  EXPECT_LT(largestShift(resumed, whole), 1e-9 * plan.pile.diameter);
}

// An estimate that left a gap where it expects a contact: a disk held just above the groove of
// two fixed ones. With no contact closed its Hessian is zero (not positive definite), so the
// first step holds the expected contacts closed and lands next to the static state, where
// 2 k delta cos(theta) = m g with cos(theta) = z / (2 r - delta) and z^2 + r^2 = (2 r - delta)^2.
TEST(NewtonHeld, ClosesTheGapsWhereAnEstimateExpectsContacts) {
  const double r = 0.75e-3, m = 6.6e-6, k = 4.0, g = 9.81;
  World world;
  world.particles.add({-r, 0}, r, m, true, 0);
  world.particles.add({r, 0}, r, m, true, 0);
  world.particles.add({0, std::sqrt(3.0) * r + 1e-2 * r}, r, m, false, 1);
  world.law = LinearLaw({k, 0.0});
  world.gravity = g;
  RelaxSettings settings;
  settings.method = RelaxMethod::Newton;
  settings.dt = std::numbers::pi / (50.0 * std::sqrt(2.0 * k / m));  // held stiffness = k
  settings.residual = 1e-10;
  settings.skin = 0.5 * r;
  settings.maxSteps = 200;
  NewtonStart newtonStart;
  newtonStart.fromLattice = false;
  double delta = m * g / (std::sqrt(3.0) * k);
  for (int n = 0; n < 20; ++n) {
    delta = m * g / (2.0 * k * std::sqrt(1.0 - std::pow(r / (2.0 * r - delta), 2)));
  }
  const double height = std::sqrt(std::pow(2.0 * r - delta, 2) - r * r);
  std::vector<double> afterFirstStep;
  for (const bool expectContacts : {false, true}) {
    if (expectContacts) newtonStart.closedAtStart = {{0, 2}, {1, 2}};
    Simulation sim(world, settings, newtonStart);
    const RelaxResult result = sim.relax();
    ASSERT_TRUE(result.converged()) << result.reason;
    EXPECT_TRUE(result.newton->minimumVerified);
    const Vec2 x = sim.world().particles.position[2];
    EXPECT_NEAR(x.x, 0.0, 1e-12 * r);
    EXPECT_NEAR(x.z, height, 1e-9 * delta);
    ASSERT_EQ(sim.contacts().size(), 2u);
    EXPECT_EQ(result.newton->heldAtStart, expectContacts);
    ASSERT_GE(result.newton->residuals.size(), 2u);
    afterFirstStep.push_back(result.newton->residuals[1]);
    std::printf("%s: %ld Newton iterations, residual %.2e after the first\n",
                expectContacts ? "holding the expected contacts" : "from the gap", result.last.step,
                result.newton->residuals[1]);
  }
  // Measured 0.47 from the gap, 8.9e-3 holding: the held step is linear in the displacement,
  // which turns the contact normals by about (gap + delta) / r = 2.6 %.
  EXPECT_LT(afterFirstStep[1], 2e-2);
  EXPECT_LT(afterFirstStep[1], 0.05 * afterFirstStep[0]);
}

// The factorisation's halves (supernodal_halves.hpp) are the grains left and right of the pile's
// axis: in the symmetric paper pile, the mirror image of every left grain is a right one, so
// the halves are mirror images and take the same work (the axis' own grains go right).
TEST(PileEnergySides, SplitThePaperPileIntoMirrorHalves) {
  const RunPlan plan = planPaperPile("linear", {"pile.L=40"});
  const ParticleStore& p = plan.world.particles;
  const PileEnergy energy(p, plan.world.law, plan.world.gravity);
  const std::vector<std::int8_t> sides = energy.sides();
  ASSERT_EQ(static_cast<Eigen::Index>(sides.size()), energy.dofs());
  std::map<std::pair<long, long>, int> sideAt;  // by position in units of 1e-3 d
  const auto key = [&](Vec2 x) {
    return std::make_pair(std::lround(1e3 * x.x / plan.pile.diameter),
                          std::lround(1e3 * x.z / plan.pile.diameter));
  };
  std::size_t k = 0;  // the unknowns are the mobile grains' x and z, in particle order
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isFixed(i)) continue;
    ASSERT_EQ(sides[2 * k], sides[2 * k + 1]);
    sideAt[key(p.position[i])] = sides[2 * k];
    ++k;
  }
  int left = 0, onAxis = 0;
  for (const auto& [at, side] : sideAt) {
    const auto mirror = sideAt.find({-at.first, at.second});
    ASSERT_NE(mirror, sideAt.end());
    if (at.first == 0) {
      EXPECT_EQ(side, 1);
      ++onAxis;
    } else {
      EXPECT_EQ(side, at.first < 0 ? 0 : 1);
      EXPECT_NE(mirror->second, side);
      left += side == 0 ? 1 : 0;
    }
  }
  EXPECT_GT(left, 0);
  EXPECT_EQ(2 * left + onAxis, static_cast<int>(sideAt.size()));
}

}  // namespace
}  // namespace granpile
