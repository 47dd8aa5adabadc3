// Polygons in motion: undamped collisions of two 12-gons conserve momentum, angular momentum
// and energy; a 12-gon settles on a fixed row with no residual torque.

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <numbers>

#include "granpile/relax/simulation.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 0.75e-3;           // circumradius
constexpr double kDensity = 2500.0 * 1.5e-3;  // kg/m^2 of plate: density times thickness

ConvexPolygon twelveGon() {
  return ConvexPolygon::regular(12, 2 * kRadius, PolygonSize::Circumscribed, 0.0);
}

void addTwelveGon(ParticleStore& p, Vec2 at, double angle, bool fixed) {
  if (p.shapes.empty()) p.shapes.push_back(twelveGon());
  p.addPolygon(at, angle, 0, kDensity * p.shapes[0].area(), fixed, fixed ? 0 : 1);
}

struct Totals {
  Vec2 momentum;
  double angularMomentum = 0.0;  // about the origin: orbital plus spin
  double kineticEnergy = 0.0;
};

Totals totals(const ParticleStore& p) {
  Totals t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    t.momentum += p.mass[i] * p.velocity[i];
    t.angularMomentum +=
        p.mass[i] * cross(p.position[i], p.velocity[i]) + p.inertia[i] * p.angularVelocity[i];
    t.kineticEnergy += 0.5 * p.mass[i] * lengthSquared(p.velocity[i]) +
                       0.5 * p.inertia[i] * p.angularVelocity[i] * p.angularVelocity[i];
  }
  return t;
}

// E such that a head-on corner contact at `speed` reaches an approach of about 1e-3 d.
constexpr double kModulus = 2e6;

struct Collision {
  Totals before, after;
  double maxEnergyError = 0.0;  // largest |E_kin + U - E_0| / E_0 during the contact
  bool touched = false;
};

// Polygon 1 comes from the right at `speed`, `offset` above the line of centres, with `spin`.
Collision collide(double speed, double offset, double spin, double dt) {
  World world;
  addTwelveGon(world.particles, {0, 0}, 0.0, false);
  addTwelveGon(world.particles, {2 * kRadius + 2e-6, offset}, 0.0, false);
  world.particles.velocity[1] = {-speed, 0.0};
  world.particles.angularVelocity[1] = spin;
  world.law = AreaLaw({kModulus, 0.0});
  world.gravity = 0.0;
  RelaxSettings settings;
  settings.dt = dt;
  settings.skin = 0.5 * kRadius;
  Simulation sim(world, settings);
  const ParticleStore& p = sim.world().particles;
  Collision c;
  c.before = totals(p);
  for (long s = 0; s < 2000000; ++s) {
    sim.step();
    const auto contacts = sim.contacts();
    if (!contacts.empty()) {
      c.touched = true;
      const StateCheck check = sim.check();
      c.maxEnergyError =
          std::max(c.maxEnergyError,
                   std::abs(check.kineticEnergy + check.potentialEnergy - c.before.kineticEnergy) /
                       c.before.kineticEnergy);
    } else if (c.touched) {
      break;
    }
  }
  c.after = totals(p);
  return c;
}

// The contact lasts about t_c ~ (m/(E c/l))^(1/3) / v^(1/3) for f = (E c/l) delta^2.
constexpr double kSpeed = 0.05;
constexpr double kDt = 2e-8;

TEST(PolygonCollision, HeadOnCornersConserveEnergyToTheIntegratorsAccuracy) {
  const Collision coarse = collide(kSpeed, 0.0, 0.0, 2 * kDt);
  const Collision fine = collide(kSpeed, 0.0, 0.0, kDt);
  ASSERT_TRUE(fine.touched);
  // Undamped and along the line of centres: the polygons leave with the energy they came with
  // (E_kin + U holds throughout: A and the chord depend on the approach alone).
  const double drift =
      std::abs(fine.after.kineticEnergy - fine.before.kineticEnergy) / fine.before.kineticEnergy;
  const double coarseDrift = std::abs(coarse.after.kineticEnergy - coarse.before.kineticEnergy) /
                             coarse.before.kineticEnergy;
  EXPECT_LT(fine.maxEnergyError, 1e-6);
  EXPECT_LT(drift, 1e-6);
  // Halving dt shrinks the error as a third-order scheme does (measured: 8.0 = 2^3).
  EXPECT_GT(coarse.maxEnergyError / fine.maxEnergyError, 6.0)
      << coarse.maxEnergyError << " " << fine.maxEnergyError << " drift " << coarseDrift << " "
      << drift;
  EXPECT_LT(coarseDrift, 1e-6);
}

TEST(PolygonCollision, ObliqueCollisionWithSpinConservesMomentumAndAngularMomentum) {
  const Collision c = collide(kSpeed, 0.4 * kRadius, 30.0, kDt);
  ASSERT_TRUE(c.touched);
  const double p0 = length(c.before.momentum);
  EXPECT_NEAR(c.after.momentum.x, c.before.momentum.x, 1e-13 * p0);
  EXPECT_NEAR(c.after.momentum.z, c.before.momentum.z, 1e-13 * p0);
  const double l0 = std::abs(c.before.angularMomentum);
  EXPECT_NEAR(c.after.angularMomentum, c.before.angularMomentum, 1e-9 * l0)
      << (c.after.angularMomentum - c.before.angularMomentum) / l0;
  // The force is not a gradient field for turning polygons, but the energy changes very little
  // (measured: 1.3e-10 of E_kin).
  EXPECT_NEAR(c.after.kineticEnergy, c.before.kineticEnergy, 1e-8 * c.before.kineticEnergy);
}

// A 12-gon in the gap between two fixed 12-gons that touch, all with a side facing each
// lattice neighbour (inscribed diameter d, turned by 15 degrees), the mobile one turned a
// further `tilt` and dropped from d/100 above its lattice place (so that it starts free).
struct Settled {
  RelaxResult result;
  ParticleStore particles;
  std::vector<Contact> contacts;
};

Settled settle(double tilt) {
  World world;
  const double d = 2 * kRadius;
  ParticleStore& p = world.particles;
  p.shapes.push_back(ConvexPolygon::regular(12, d, PolygonSize::Inscribed, 0.0));
  const double m = kDensity * p.shapes[0].area();
  p.addPolygon({-0.5 * d, 0}, kPi / 12, 0, m, true, 0);
  p.addPolygon({0.5 * d, 0}, kPi / 12, 0, m, true, 0);
  p.addPolygon({0, d * (std::sqrt(3.0) / 2 + 0.01)}, kPi / 12 + tilt, 0, m, false, 1);
  world.law = AreaLaw({2e5, 0.05});
  world.gravity = 9.81;
  RelaxSettings settings;
  settings.dt = 2e-7;
  settings.md.globalDamping = 2e3;
  settings.md.rampTime = 1e-3;
  settings.residual = 1e-10;
  settings.md.keOverPe = 1e-18;
  settings.skin = 0.1 * kRadius;
  settings.maxSteps = 3000000;
  // The fall, and the overdamped turn back of a grain that lands on a corner, are slow and
  // speed up at first.
  settings.md.abortKeRisingChecks = 100000;
  Simulation sim(world, settings);
  Settled s{sim.relax(), {}, sim.contacts()};
  s.particles = sim.world().particles;
  return s;
}

TEST(PolygonSettling, TwelveGonComesToRestOnAFixedRowWithoutTorque) {
  for (double tilt : {0.0, 0.05, -0.05, -0.1}) {
    const Settled s = settle(tilt);
    ASSERT_TRUE(s.result.converged())
        << tilt << ": " << s.result.reason << " residual " << s.result.last.maxResidual
        << " torque " << s.result.last.maxTorqueResidual;
    EXPECT_LT(s.result.last.maxTorqueResidual, 1e-10) << tilt;
    // Flat side on flat side is stable: the grain turns back to face its neighbours, and
    // rests on both, which carry its weight between them equally (mirror symmetry).
    EXPECT_NEAR(s.particles.angle[2], kPi / 12, 1e-6) << tilt;
    EXPECT_NEAR(s.particles.position[2].x, 0.0, 1e-9 * kRadius) << tilt;
    ASSERT_EQ(s.contacts.size(), 2u) << tilt;
    const double weight = s.particles.mass[2] * 9.81;
    EXPECT_NEAR(s.contacts[0].normalForce, s.contacts[1].normalForce, 1e-9 * weight) << tilt;
    double lift = 0.0;
    for (const Contact& c : s.contacts) lift += c.normalForce * c.normal.z;
    EXPECT_NEAR(lift, weight, 1e-9 * weight) << tilt;
  }
}

// 12-gon piles large enough for the threaded scatter (over 8192 pairs).
RunPlan polygonPile(int bottomCount) {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/polygon.toml";
  return planRun(parseScenarioFile(path, {"pile.L=" + std::to_string(bottomCount)}));
}

// Also advance(n), whose corrector and next predictor share one loop, against n single steps.
TEST(PolygonPileSteps, OneAndTwoThreadsARestoredStateAndFusedStepsAgreeBitForBit) {
  const RunPlan plan = polygonPile(160);
  const auto run = [&](int threads, const RelaxState* from, int steps, bool fused) {
    omp_set_num_threads(threads);
    Simulation sim(plan.world, plan.settings);
    if (from != nullptr) sim.restore(*from);
    if (fused) {
      sim.advance(steps);
    } else {
      for (int s = 0; s < steps; ++s) sim.step();
    }
    return std::make_pair(sim.world().particles, sim.state());
  };
  const int saved = omp_get_max_threads();
  const auto [one, oneState] = run(1, nullptr, 200, false);
  const auto [two, twoState] = run(2, nullptr, 200, false);
  const auto [half, halfState] = run(2, nullptr, 100, false);
  const auto [resumed, resumedState] = run(1, &halfState, 100, false);
  const auto [fused, fusedState] = run(2, nullptr, 200, true);
  omp_set_num_threads(saved);
  ASSERT_GT(oneState.neighbors.pairs.size(), 8192u);
  EXPECT_EQ(std::get<MdState>(oneState.method).gear, std::get<MdState>(fusedState.method).gear);
  EXPECT_EQ(std::get<MdState>(oneState.method).spin, std::get<MdState>(fusedState.method).spin);
  for (const ParticleStore* p : {&two, &resumed, &fused}) {
    EXPECT_EQ(one.position, p->position);
    EXPECT_EQ(one.angle, p->angle);
    EXPECT_EQ(one.angularVelocity, p->angularVelocity);
    EXPECT_EQ(one.torque, p->torque);
  }
  double turned = 0.0;  // the pile did move and turn in those steps
  for (std::size_t i = 0; i < one.size(); ++i) {
    turned = std::max(turned, std::abs(one.angularVelocity[i]));
  }
  EXPECT_GT(turned, 0.0);
}

}  // namespace
}  // namespace granpile
