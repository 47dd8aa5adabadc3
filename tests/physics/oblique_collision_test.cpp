// Oblique collisions of two equal disks with the linear Cundall-Strack model: against an
// independent integration of the same two bodies, against the closed form of gross sliding, and
// the conservation of momentum and angular momentum.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granpile/relax/simulation.hpp"

namespace granpile {
namespace {

constexpr double kMass = 1e-5;
constexpr double kRadius = 0.75e-3;
constexpr double kStiffness = 1e4;
constexpr double kSpeed = 0.1;        // m/s, the impact speed
constexpr double kRestitution = 0.5;  // of a head-on impact

// The normal dashpot of restitution e for the reduced mass m/2.
double dashpot() {
  const double l = std::log(kRestitution);
  const double zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  return zeta * 2.0 * std::sqrt(kStiffness * 0.5 * kMass);
}

double contactTime() {
  const double reduced = 0.5 * kMass;
  const double gamma = dashpot() / (2.0 * reduced);
  return std::numbers::pi / std::sqrt(kStiffness / reduced - gamma * gamma);
}

struct Body {
  Vec2 x, v;
  double w = 0.0;
};

// After the collision: each disk's velocity and spin.
struct Outcome {
  Body a, b;
};

// Disk b comes at disk a (at rest) with speed kSpeed, `angle` from the line of centres.
Outcome start(double angle) {
  Outcome o;
  o.b.x = {2.0 * kRadius + 1e-7, 0.0};
  o.b.v = {-kSpeed * std::cos(angle), kSpeed * std::sin(angle)};
  return o;
}

// The same two bodies, integrated on their own: velocity Verlet at t_c/20000, the spring
// moved by v_t dt with the velocities of the step's start, as in LAMMPS's nve/sphere.
Outcome reference(double angle, double mu, double ratio) {
  Outcome o = start(angle);
  const double inertia = 0.5 * kMass * kRadius * kRadius;
  const double dt = contactTime() / 20000.0;
  double spring = 0.0;
  bool touched = false;
  const auto forces = [&](Vec2& f, double& tauA, double& tauB, double h) {
    const Vec2 d = o.b.x - o.a.x;
    const double dist = length(d);
    const double overlap = 2.0 * kRadius - dist;
    f = {};
    tauA = tauB = 0.0;
    if (overlap <= 0.0) {
      spring = 0.0;
      return false;
    }
    const Vec2 n = (1.0 / dist) * d, t{-n.z, n.x};
    const Vec2 dv = o.b.v - o.a.v;
    const double vt = dot(dv, t) - (o.a.w + o.b.w) * kRadius;
    const double fn = kStiffness * overlap - dashpot() * dot(dv, n);
    spring += vt * h;
    const double kt = ratio * kStiffness;
    double ft = -kt * spring;
    if (std::abs(ft) > mu * std::abs(fn)) {
      ft = std::copysign(mu * std::abs(fn), ft);
      spring = -ft / kt;
    }
    f = fn * n + ft * t;  // on b
    const double lever = kRadius - 0.5 * overlap;
    tauA = -ft * lever;
    tauB = -ft * lever;
    return true;
  };
  Vec2 f;
  double tauA = 0.0, tauB = 0.0;
  forces(f, tauA, tauB, 0.0);
  for (long s = 0; s < 10000000; ++s) {
    o.a.v -= (0.5 * dt / kMass) * f;
    o.b.v += (0.5 * dt / kMass) * f;
    o.a.w += 0.5 * dt * tauA / inertia;
    o.b.w += 0.5 * dt * tauB / inertia;
    o.a.x += dt * o.a.v;
    o.b.x += dt * o.b.v;
    const bool inContact = forces(f, tauA, tauB, dt);
    o.a.v -= (0.5 * dt / kMass) * f;
    o.b.v += (0.5 * dt / kMass) * f;
    o.a.w += 0.5 * dt * tauA / inertia;
    o.b.w += 0.5 * dt * tauB / inertia;
    if (inContact) touched = true;
    if (touched && !inContact) break;
  }
  EXPECT_TRUE(touched);
  return o;
}

// granpile's MD at t_c/stepsPerContact (50: the default time step): the collision and its
// outcome once the disks are apart.
Outcome granpile(double angle, double mu, double ratio, double stepsPerContact = 50.0) {
  const Outcome o = start(angle);
  World world;
  world.particles.add(o.a.x, kRadius, kMass, false, 1);
  world.particles.add(o.b.x, kRadius, kMass, false, 1);
  world.particles.velocity[1] = o.b.v;
  world.law = LinearLaw({kStiffness, dashpot()});
  world.gravity = 0.0;
  world.friction.coefficient = mu;
  world.friction.stiffnessRatio = ratio;
  RelaxSettings settings;
  settings.dt = contactTime() / stepsPerContact;
  settings.skin = 0.5 * kRadius;
  Simulation sim(world, settings);
  const ParticleStore& p = sim.world().particles;
  bool touched = false;
  for (long s = 0; s < 100 * static_cast<long>(stepsPerContact); ++s) {
    sim.step();
    const double gap = length(p.position[1] - p.position[0]) - 2.0 * kRadius;
    if (gap < 0.0) touched = true;
    if (touched && gap > 0.0) break;
  }
  EXPECT_TRUE(touched);
  return {{p.position[0], p.velocity[0], p.angularVelocity[0]},
          {p.position[1], p.velocity[1], p.angularVelocity[1]}};
}

constexpr double kDegree = std::numbers::pi / 180.0;

// The largest difference of the velocities and the spins times r from the reference, over the
// grid of the friction, stiffness ratio and impact angle.
double largestDeviation(double stepsPerContact) {
  double largest = 0.0;
  for (const double mu : {0.1, 0.5, 1.0}) {
    for (const double ratio : {2.0 / 7.0, 1.0 / 3.0}) {
      for (const double degrees : {15.0, 30.0, 45.0, 60.0, 75.0}) {
        const Outcome want = reference(degrees * kDegree, mu, ratio);
        const Outcome got = granpile(degrees * kDegree, mu, ratio, stepsPerContact);
        for (const auto& [g, w] : {std::pair{got.a, want.a}, std::pair{got.b, want.b}}) {
          largest = std::max({largest, std::abs(g.v.x - w.v.x), std::abs(g.v.z - w.v.z),
                              std::abs(g.w - w.w) * kRadius});
        }
      }
    }
  }
  return largest;
}

TEST(ObliqueCollision, MatchesAnIndependentIntegrationOfTheTwoBodies) {
  // The onset of contact (the dashpot's jump) and the switches between sticking and sliding are
  // kinks of the force in time, so both integrations converge at first order: 20 times finer
  // steps, about 20 times closer.
  // Measured: 9.4e-3 and 4.7e-4 of the impact speed, the largest on the spins.
  EXPECT_LT(largestDeviation(50.0), 1.5e-2 * kSpeed);
  EXPECT_LT(largestDeviation(1000.0), 1e-3 * kSpeed);
}

TEST(ObliqueCollision, ConservesMomentumAndAngularMomentum) {
  const double inertia = 0.5 * kMass * kRadius * kRadius;
  for (const double degrees : {15.0, 45.0, 75.0}) {
    const Outcome before = start(degrees * kDegree);
    const Outcome after = granpile(degrees * kDegree, 0.5, 2.0 / 7.0);
    const Vec2 p0 = kMass * (before.a.v + before.b.v), p1 = kMass * (after.a.v + after.b.v);
    EXPECT_NEAR(p1.x, p0.x, 1e-12 * kMass * kSpeed);
    EXPECT_NEAR(p1.z, p0.z, 1e-12 * kMass * kSpeed);
    // About the origin: the pair's forces act at one point, so their torques cancel and only
    // the integration errors of positions, velocities and spins remain (measured: 2e-8 of it;
    // a wrong lever arm or sign would be of order 1).
    const auto angular = [&](const Outcome& o) {
      return kMass * (cross(o.a.x, o.a.v) + cross(o.b.x, o.b.v)) + inertia * (o.a.w + o.b.w);
    };
    EXPECT_NEAR(angular(after), angular(before), 1e-7 * std::abs(angular(before)));
  }
}

// The head-on motion of the linear spring-dashpot at approach speed vn, in closed form:
// delta(t) = (vn/w) exp(-gamma t) sin(w t) over the contact time pi/w.
struct NormalMotion {
  double vn, reduced = 0.5 * kMass, c = dashpot(), gamma, w;
  explicit NormalMotion(double speed)
      : vn(speed), gamma(c / (2.0 * reduced)), w(std::sqrt(kStiffness / reduced - gamma * gamma)) {}
  double overlap(double t) const { return vn / w * std::exp(-gamma * t) * std::sin(w * t); }
  double rate(double t) const {
    return vn * std::exp(-gamma * t) * (std::cos(w * t) - gamma / w * std::sin(w * t));
  }
  double force(double t) const { return kStiffness * overlap(t) + c * rate(t); }
  // F_n turns attractive at t*, where delta' is least.
  double attractiveFrom() const {
    return (std::numbers::pi - std::atan(c * w / (kStiffness - c * gamma))) / w;
  }
  // integral |F_n| dt over the contact: (m/2) (vn (1 - e) + 2 |delta'(t*)|).
  double absoluteImpulse() const {
    const double e = std::exp(-gamma * std::numbers::pi / w);
    return reduced * (vn * (1.0 - e) + 2.0 * std::abs(rate(attractiveFrom())));
  }
  // integral F_n dt from 0 to t.
  double impulseUntil(double t) const { return reduced * (vn - rate(t)); }
};

// The tangential impulse of a contact that sticks from its onset until the spring's force
// k_t xi reaches mu F_n, then slides to its end: the sticking spring is a harmonic oscillator of
// the tangential mass m/6 (two masses, two moments of inertia at lever r), xi = (vt/wt)
// sin(wt t); sliding takes mu integral |F_n| dt from there.
double grossSlidingImpulse(double vn, double vt, double mu, double ratio) {
  const NormalMotion normal(vn);
  const double mass = kMass / 6.0, kt = ratio * kStiffness, wt = std::sqrt(kt / mass);
  const auto excess = [&](double t) {
    return kt * vt / wt * std::sin(wt * t) - mu * normal.force(t);
  };
  double lo = 0.0, hi = normal.attractiveFrom();
  for (int k = 0; k < 200; ++k) (excess(0.5 * (lo + hi)) < 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const double stick = mass * vt * (1.0 - std::cos(wt * hi));
  return stick + mu * (normal.absoluteImpulse() - normal.impulseUntil(hi));
}

TEST(ObliqueCollision, GrossSlidingTakesMuTimesTheNormalImpulse) {
  // The relative tangential velocity falls by J_t/(m/6), each disk turns by 2 J_t/(m r), and
  // the normal restitution is e. Along the normal at separation; the pair turns by a few
  // thousandths of a radian while in contact, which this closed form leaves out.
  for (const auto& [mu, degrees] :
       {std::pair{0.1, 45.0}, std::pair{0.1, 75.0}, std::pair{0.5, 75.0}}) {
    const double angle = degrees * kDegree;
    const Outcome o = granpile(angle, mu, 2.0 / 7.0, 1000.0);
    const double vn = kSpeed * std::cos(angle), vt = kSpeed * std::sin(angle);
    const double j = grossSlidingImpulse(vn, vt, mu, 2.0 / 7.0);
    const Vec2 n = (1.0 / length(o.b.x - o.a.x)) * (o.b.x - o.a.x);
    const Vec2 dv = o.b.v - o.a.v;
    const auto where = testing::Message() << "mu " << mu << ", " << degrees << " degrees";
    EXPECT_NEAR(dot(dv, n), kRestitution * vn, 2e-3 * vn) << where;
    const double slip = dot(dv, perpendicular(n)) - (o.a.w + o.b.w) * kRadius;
    EXPECT_NEAR(slip, vt - 6.0 * j / kMass, 1e-2 * vt) << where;
    EXPECT_NEAR(o.a.w * kRadius, 2.0 * j / kMass, 1e-2 * 2.0 * j / kMass) << where;
    EXPECT_NEAR(o.b.w, o.a.w, 1e-9 * std::abs(o.a.w)) << where;
  }
}

}  // namespace
}  // namespace granpile
