// A grain resting on a fixed one: its static overlap is the law's closed form.

#include <gtest/gtest.h>

#include <cmath>

#include "granpile/relax/simulation.hpp"

namespace granpile {
namespace {

double restingOverlap(const ContactLaw& law, double mass, double g) {
  World world;
  const double r = 0.75e-3;
  world.particles.add({0, 0}, r, mass, true, 0);
  world.particles.add({0, 2 * r}, r, mass, false, 1);
  world.law = law;
  world.gravity = g;
  RelaxSettings settings;
  settings.dt = 2e-7;
  settings.md.globalDamping = 5e3;
  settings.md.rampTime = 1e-3;
  settings.residual = 1e-8;  // round-off floor is about 1e-10 here
  settings.md.keOverPe = 1e-20;
  settings.skin = 0.1 * r;
  Simulation sim(world, settings);
  const RelaxResult result = sim.relax();
  EXPECT_TRUE(result.converged()) << "steps " << result.last.step << " residual "
                                  << result.last.maxResidual << " KE/PE " << result.last.keOverPe;
  const auto contacts = sim.contacts();
  EXPECT_EQ(contacts.size(), 1u);
  return contacts.empty() ? 0.0 : contacts[0].overlap;
}

TEST(RestingDisk, LinearOverlapIsWeightOverStiffness) {
  const double m = 6.6e-6, g = 9.81, k = 8e3;
  EXPECT_NEAR(restingOverlap(LinearLaw({k, 0.01}), m, g), m * g / k, 1e-7 * m * g / k);
}

TEST(RestingDisk, HertzOverlapIsTwoThirdsPower) {
  const double m = 6.6e-6, g = 9.81, k = 2e7;
  const double expected = std::pow(m * g / k, 2.0 / 3.0);
  EXPECT_NEAR(restingOverlap(HertzLaw({k, 100.0}), m, g), expected, 1e-7 * expected);
}

// A grain on a fixed one with a linear, undamped contact is one mode of omega^2 = k/m: the
// adaptive damping must measure it along any motion and settle at gamma = 1.75 omega, from a
// start too low or too high.
TEST(RestingDisk, AdaptiveDampingSettlesAtItsFactorOfTheContactFrequency) {
  const double r = 0.75e-3, m = 6.6e-6, k = 8e3;
  const double omega = std::sqrt(k / m);
  for (const double start : {1.0 * omega, 4.0 * omega}) {
    World world;
    world.particles.add({0, 0}, r, m, true, 0);
    world.particles.add({0, 2 * r}, r, m, false, 1);
    world.law = LinearLaw({k, 0.0});
    world.gravity = 9.81;
    RelaxSettings settings;
    settings.dt = 2e-7;
    settings.md.globalDamping = start;
    settings.md.adaptiveDamping = true;
    settings.md.dampingWindow = 100;  // 0.7 rad of the mode
    settings.md.rampTime = 1e-3;
    settings.residual = 1e-8;
    settings.md.keOverPe = 1e-20;
    settings.skin = 0.1 * r;
    Simulation sim(world, settings);
    const RelaxResult result = sim.relax();
    EXPECT_TRUE(result.converged()) << "start " << start;
    EXPECT_NEAR(result.last.globalDamping, 1.75 * omega, 1e-6 * omega) << "start " << start;
  }
}

}  // namespace
}  // namespace granpile
