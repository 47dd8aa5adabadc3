// Friction against closed forms: a disk sliding on a flat support ends rolling at the velocity
// and after the time that Coulomb friction predicts.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granpile/relax/simulation.hpp"

namespace granpile {
namespace {

constexpr double kMass = 1e-5;
constexpr double kRadius = 0.75e-3;
constexpr double kStiffness = 1e4;
constexpr double kGravity = 9.81;

// MD without global damping or a gravity ramp, at `dt`.
RelaxSettings dynamics(double dt) {
  RelaxSettings s;
  s.dt = dt;
  s.skin = 0.2 * kRadius;
  s.maxSteps = 1L << 40;
  return s;
}

// A "flat" support: a fixed disk so large that its surface is flat over the distance the grain
// travels (curvature radius 1e5 r: the normal turns by less than 1e-3 rad).
constexpr double kSupportRadius = 1e5 * kRadius;

struct SlidingRun {
  double rollingVelocity = 0.0;  // m/s, the centre's once rolling
  double rollingSpin = 0.0;      // rad/s
  double slideTime = 0.0;        // s, until the contact point stops slipping
};

// A disk resting on the support at its static overlap, given v0 along +x and spin w0
// (counterclockwise positive).
SlidingRun slideToRolling(double mu, double v0, double w0) {
  World world;
  world.particles.add({0.0, -kSupportRadius}, kSupportRadius, kMass, true, 0);
  const double overlap = kMass * kGravity / kStiffness;
  world.particles.add({0.0, kRadius - overlap}, kRadius, kMass, false, 1);
  world.particles.velocity[1] = {v0, 0.0};
  world.particles.angularVelocity[1] = w0;
  world.law = LinearLaw({kStiffness, 0.2 * 2.0 * std::sqrt(kStiffness * kMass)});
  world.gravity = kGravity;
  world.friction.coefficient = mu;
  // The spring's oscillation after sticking dies out; a sliding contact's force is mu |F_n|
  // whatever the dashpot.
  world.friction.damping =
      0.5 * 2.0 * std::sqrt(world.friction.stiffnessRatio * kStiffness * kMass / 3.0);
  const double dt = 0.02 * std::numbers::pi * std::sqrt(kMass / kStiffness);
  Simulation sim(world, dynamics(dt));
  const ParticleStore& p = sim.world().particles;
  // The contact point's slip velocity v + w r falls linearly while the disk slides: its zero,
  // interpolated between two steps, is the end of sliding.
  const auto slip = [&] { return p.velocity[1].x + p.angularVelocity[1] * kRadius; };
  const double expectedTime = std::abs(v0 + w0 * kRadius) / (3.0 * mu * kGravity);
  SlidingRun run;
  double before = slip();
  while (run.slideTime == 0.0 && sim.time() < 3.0 * expectedTime) {
    sim.step();
    const double now = slip();
    if (std::signbit(now) != std::signbit(before)) {
      run.slideTime = sim.time() - dt * now / (now - before);
    }
    before = now;
  }
  while (sim.time() < 3.0 * expectedTime) sim.step();
  run.rollingVelocity = p.velocity[1].x;
  run.rollingSpin = p.angularVelocity[1];
  return run;
}

TEST(Friction, ASlidingDiskEndsRollingAtTheVelocityAndTimeCoulombPredicts) {
  // Angular momentum about the contact point is conserved: -m r v0 + I w0 = -(3/2) m r v once
  // rolling (w = -v/r), so v = (2 v0 - w0 r)/3; the friction force mu m g decelerates v and
  // turns w at 2 mu g/r until v + w r = 0, after (v0 + w0 r)/(3 mu g).
  struct Case {
    double mu, v0, w0r;
  };
  for (const Case c :
       {Case{0.3, 0.1, 0.0}, Case{0.5, 0.1, 0.05}, Case{0.2, 0.05, -0.02}, Case{0.4, 0.02, 0.08}}) {
    const SlidingRun run = slideToRolling(c.mu, c.v0, c.w0r / kRadius);
    const double v = (2.0 * c.v0 - c.w0r) / 3.0;
    const double t = (c.v0 + c.w0r) / (3.0 * c.mu * kGravity);
    EXPECT_NEAR(run.rollingVelocity, v, 5e-3 * std::abs(v)) << c.mu << " " << c.v0 << " " << c.w0r;
    EXPECT_NEAR(run.rollingSpin * kRadius, -v, 5e-3 * std::abs(v));
    EXPECT_NEAR(run.slideTime, t, 5e-3 * t) << c.mu << " " << c.v0 << " " << c.w0r;
  }
}

}  // namespace
}  // namespace granpile
