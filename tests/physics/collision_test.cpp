// Two-grain head-on collisions: restitution of the linear dashpot and of Kuwabara-Kono damping.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granpile/relax/simulation.hpp"

namespace granpile {
namespace {

constexpr double kMass = 1e-5;
constexpr double kRadius = 0.75e-3;

// Grain 1 approaches grain 0 at `speed`; returns the restitution |v'_rel| / |v_rel|.
double restitution(const ContactLaw& law, double speed, double dt) {
  World world;
  world.particles.add({0, 0}, kRadius, kMass, false, 1);
  world.particles.add({2 * kRadius + 1e-6, 0}, kRadius, kMass, false, 1);
  world.particles.velocity[1] = {-speed, 0.0};
  world.law = law;
  world.gravity = 0.0;
  RelaxSettings settings;
  settings.dt = dt;
  settings.skin = 0.5 * kRadius;
  Simulation sim(world, settings);
  const auto& p = sim.world().particles;
  bool touched = false;
  for (long s = 0; s < 1000000; ++s) {
    sim.step();
    const double gap = length(p.position[1] - p.position[0]) - 2 * kRadius;
    if (gap < 0) touched = true;
    if (touched && gap > 0) break;
  }
  EXPECT_TRUE(touched);
  return (p.velocity[1].x - p.velocity[0].x) / speed;
}

TEST(Collision, LinearDashpotRestitutionMatchesAnalyticValue) {
  const double k = 1e4;
  const double mu = 0.02;
  const double reduced = 0.5 * kMass;
  const double gamma = mu / (2 * reduced);
  const double omega = std::sqrt(k / reduced - gamma * gamma);
  const double expected = std::exp(-gamma * std::numbers::pi / omega);
  const double dt = std::numbers::pi / omega / 200.0;
  for (double speed : {0.01, 0.1, 1.0}) {
    // Linear: independent of the impact speed. Gear5's error at 200 steps per contact is tiny;
    // what remains is the contact's end falling between two steps.
    EXPECT_NEAR(restitution(LinearLaw({k, mu}), speed, dt), expected, 2e-3) << speed;
  }
}

TEST(Collision, KuwabaraKonoRestitutionFallsWithImpactSpeed) {
  const HertzLaw law({3e7, 300.0});
  double previous = 1.0;
  for (double speed : {0.001, 0.01, 0.1, 1.0}) {
    // The contact is shorter at higher speed: t_c ~ v^(-1/5); resolve it the same way.
    const double dt = 1e-8 * std::pow(speed, -0.2);
    const double e = restitution(law, speed, dt);
    EXPECT_LT(e, previous) << "at " << speed << " m/s";
    EXPECT_GT(e, 0.0);
    previous = e;
  }
}

}  // namespace
}  // namespace granpile
