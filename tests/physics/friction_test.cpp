// Friction against closed forms: a disk sliding on a flat support ends rolling at the velocity
// and after the time that Coulomb friction predicts; a 12-gon on an incline stays below the
// friction angle and slides with the acceleration g (sin - mu cos) above it; a disk with
// rolling resistance stays below its rolling angle and rolls above it.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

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

// A grain resting on an inclined support, started at rest, over `time`: its displacement along
// `slope` every 100 steps.
struct Travel {
  std::vector<double> time, distance;
  double farthest() const {
    double most = 0.0;
    for (const double d : distance) most = std::max(most, std::abs(d));
    return most;
  }
  // The acceleration of a least-squares parabola through the samples after `from`: it averages
  // out the grain's rocking on its contact.
  double acceleration(double from) const {
    double n = 0, t1 = 0, t2 = 0, t3 = 0, t4 = 0, s0 = 0, s1 = 0, s2 = 0;
    for (std::size_t k = 0; k < time.size(); ++k) {
      if (time[k] < from) continue;
      const double t = time[k] - from, d = distance[k];
      n += 1;
      t1 += t;
      t2 += t * t;
      t3 += t * t * t;
      t4 += t * t * t * t;
      s0 += d;
      s1 += t * d;
      s2 += t * t * d;
    }
    // Normal equations of d = c0 + c1 t + c2 t^2 by Cramer's rule; a = 2 c2.
    const auto det = [](double a, double b, double c, double d, double e, double f, double g,
                        double h, double i) {
      return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    };
    const double all = det(n, t1, t2, t1, t2, t3, t2, t3, t4);
    return 2.0 * det(n, t1, s0, t1, t2, s1, t2, t3, s2) / all;
  }
};

Travel travel(World world, Vec2 slope, double time) {
  Simulation sim(std::move(world), dynamics(2e-6));
  const Vec2 start = sim.world().particles.position[1];
  Travel out;
  while (sim.time() < time) {
    sim.step();
    if (sim.steps() % 100 != 0) continue;
    out.time.push_back(sim.time());
    out.distance.push_back(dot(sim.world().particles.position[1] - start, slope));
  }
  return out;
}

constexpr double kDegree = std::numbers::pi / 180.0;

// A 12-gon of circumradius r on a side of a fixed rectangle inclined at `degrees`, one of its
// sides flat on it, pressed in by its own weight.
World twelveGonOnIncline(double degrees, double mu) {
  const double theta = degrees * kDegree;
  const Vec2 normal{-std::sin(theta), std::cos(theta)};
  World world;
  ParticleStore& p = world.particles;
  const double half = 60.0 * kRadius, thick = 5.0 * kRadius;
  const std::vector<Vec2> slab = {{-half, -thick}, {half, -thick}, {half, thick}, {-half, thick}};
  p.shapes.push_back(ConvexPolygon::fromVertices(slab));
  p.shapes.push_back(ConvexPolygon::regular(12, 2.0 * kRadius, PolygonSize::Circumscribed, 0.0));
  p.addPolygon(-thick * normal, theta, 0, 1.0, true, 0);
  const double mass = 2500.0 * 1.5e-3 * p.shapes[1].area();
  // E/l A = m g cos(theta) at a depth of 1e-4 d, A = side * depth.
  const double side = 2.0 * kRadius * std::sin(15.0 * kDegree);
  const double scale = AreaLaw::lengthScale(p.shapes[0].circumradius(), kRadius);
  const double depth = 1.5e-7;
  const double modulus = mass * kGravity * scale / (side * depth);
  const double inscribed = kRadius * std::cos(15.0 * kDegree);
  // Turned by 15 degrees a side faces -z; by theta more it faces the slab.
  p.addPolygon((inscribed - depth * std::cos(theta)) * normal, (15.0 * kDegree) + theta, 1, mass,
               false, 1);
  const double stiffness = modulus / scale * side;
  world.law = AreaLaw({modulus, 0.5 * 2.0 * std::sqrt(stiffness * mass) * scale / side});
  world.gravity = kGravity;
  world.friction.coefficient = mu;
  return world;
}

// Down the slope inclined at `degrees`.
Vec2 downhill(double degrees) {
  return {-std::cos(degrees * kDegree), -std::sin(degrees * kDegree)};
}

TEST(Friction, ATwelveGonStaysBelowTheFrictionAngleAndSlidesAboveIt) {
  // mu = 0.2: the friction angle is 11.31 degrees, below the 15 at which a 12-gon tips over.
  // Loaded at once, the grain rocks on its side by a few thousandths of d, and stays there.
  const double mu = 0.2, time = 0.05;
  const double friction = std::atan(mu) / kDegree;
  const double below = friction - 2.0, above = friction + 2.0;
  EXPECT_LT(travel(twelveGonOnIncline(below, mu), downhill(below), time).farthest(),
            0.01 * 2.0 * kRadius);
  const Travel slides = travel(twelveGonOnIncline(above, mu), downhill(above), time);
  const double theta = above * kDegree;
  const double a = kGravity * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(slides.acceleration(0.01), a, 2e-3 * a);  // measured: 4.5e-4
}

// A disk on the flat support (a fixed disk of radius 1e5 r) where its surface is inclined at
// `degrees`, with friction mu = 1 (no sliding) and rolling resistance mu_r.
World diskOnIncline(double degrees, double rolling) {
  const double theta = degrees * kDegree;
  const Vec2 normal{-std::sin(theta), std::cos(theta)};
  World world;
  world.particles.add({0.0, 0.0}, kSupportRadius, kMass, true, 0);
  const double overlap = kMass * kGravity * std::cos(theta) / kStiffness;
  world.particles.add((kSupportRadius + kRadius - overlap) * normal, kRadius, kMass, false, 1);
  world.law = LinearLaw({kStiffness, 0.2 * 2.0 * std::sqrt(kStiffness * kMass)});
  world.gravity = kGravity;
  world.friction.coefficient = 1.0;
  world.friction.rollingCoefficient = rolling;
  return world;
}

TEST(Friction, ADiskWithRollingResistanceStaysBelowItsRollingAngleAndRollsAboveIt) {
  // Torque balance about the centre: m g sin(theta) r <= mu_r R* m g cos(theta), R* = r for a
  // flat support, so it rolls above tan(theta) = mu_r. Rolling with the torque at its limit,
  // the centre accelerates at (2/3) g (sin - mu_r cos).
  // Below it the rolling spring gives by about 2e-5 d.
  const double rolling = 0.1, time = 0.05;
  const double limit = std::atan(rolling) / kDegree;
  const double below = limit - 2.0, above = limit + 2.0;
  EXPECT_LT(travel(diskOnIncline(below, rolling), downhill(below), time).farthest(),
            1e-4 * 2.0 * kRadius);
  const Travel rolls = travel(diskOnIncline(above, rolling), downhill(above), time);
  const double theta = above * kDegree;
  const double a = 2.0 / 3.0 * kGravity * (std::sin(theta) - rolling * std::cos(theta));
  EXPECT_NEAR(rolls.acceleration(0.01), a, 2e-3 * a);  // measured: 5e-5
}

}  // namespace
}  // namespace granpile
