// Gear5 on oscillators: convergence order, a damped analytic solution, and its stability.

#include "granpile/integrate/gear5.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "granpile/integrate/gear5_stability.hpp"

namespace granpile {
namespace {

// x'' = -omega^2 x - 2 zeta omega x', x(0) = 1, x'(0) = 0, integrated for `periods` periods of
// the undamped oscillator. Returns the final position and velocity; the start sets all
// derivatives exactly so that no start-up error hides the scheme's order.
struct OscillatorEnd {
  double x, v, t;
};

OscillatorEnd integrateOscillator(double omegaDt, double zeta, double periods) {
  const double omega = 1.0;
  const double dt = omegaDt / omega;
  Gear5 gear(dt);
  std::vector<Vec2> x{{1.0, 0.0}}, v{{0.0, 0.0}}, a(1);
  gear.start(x, v);
  // Exact derivatives of the solution at t = 0 from the ODE: x'' = -w^2 x - 2 z w x', etc.
  double d[6] = {1.0, 0.0};
  for (int k = 2; k < 6; ++k) d[k] = -omega * omega * d[k - 2] - 2.0 * zeta * omega * d[k - 1];
  for (int k = 2; k < 6; ++k) gear.setDerivative(k, 0, {d[k], 0.0});
  const long steps = std::lround(periods * 2.0 * std::numbers::pi / dt);
  for (long s = 0; s < steps; ++s) {
    gear.predict(x, v);
    a[0] = {-omega * omega * x[0].x - 2.0 * zeta * omega * v[0].x, 0.0};
    gear.correct(a, x, v);
  }
  return {x[0].x, v[0].x, static_cast<double>(steps) * dt};
}

double undampedError(double omegaDt) {
  const OscillatorEnd end = integrateOscillator(omegaDt, 0.0, 10.0);
  return std::hypot(end.x - std::cos(end.t), end.v + std::sin(end.t));
}

TEST(Gear5, UndampedOscillatorConvergesAtFifthOrderOrBetter) {
  // Least-squares slope of log(error) against log(dt) over a factor 8 in dt.
  const std::vector<double> steps = {0.16, 0.08, 0.04, 0.02};
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (double h : steps) {
    const double lx = std::log(h), ly = std::log(undampedError(h));
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  const double n = static_cast<double>(steps.size());
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  // Gear's six-value scheme is fifth order; on the harmonic oscillator its phase error even
  // falls as dt^6 (measured slope 6.0).
  EXPECT_GE(slope, 5.0);
  EXPECT_LE(slope, 6.5);
}

TEST(Gear5, DampedOscillatorMatchesAnalyticSolution) {
  const double zeta = 0.3;
  const OscillatorEnd end = integrateOscillator(0.02, zeta, 3.0);
  const double wd = std::sqrt(1.0 - zeta * zeta);
  const double expected =
      std::exp(-zeta * end.t) * (std::cos(wd * end.t) + zeta / wd * std::sin(wd * end.t));
  EXPECT_NEAR(end.x, expected, 1e-9);
}

double amplitudeGrowthPerPeriod(double omegaDt) {
  const double periods = 200.0;
  const OscillatorEnd end = integrateOscillator(omegaDt, 0.0, periods);
  return std::pow(std::hypot(end.x, end.v), 1.0 / periods) - 1.0;
}

// The corrector fused with the next predictor (Simulation::advance) does the same arithmetic as
// the two loops one after the other, bit for bit.
TEST(Gear5, CorrectAndPredictGivesTheNumbersOfCorrectThenPredict) {
  const double dt = 0.05;
  std::vector<Vec2> x{{1.0, 0.5}, {-0.3, 2.0}, {0.7, -1.1}}, v{{0.0, 0.2}, {1.0, 0.0}, {-0.4, 0.3}};
  Gear5 apart(dt), fused(dt);
  apart.start(x, v);
  fused.start(x, v);
  std::vector<Vec2> xa = x, va = v, xf = x, vf = v;
  // A nonlinear, velocity-dependent force, so that every derivative takes part.
  const auto accelerationOf = [](const std::vector<Vec2>& pos, const std::vector<Vec2>& vel) {
    return [&](std::size_t i) {
      return -lengthSquared(pos[i]) * pos[i] - 0.3 * vel[i] + Vec2{0.0, -1.0};
    };
  };
  apart.predict(xa, va);
  fused.predict(xf, vf);
  for (int s = 0; s < 200; ++s) {
    apart.correctWith(accelerationOf(xa, va), xa, va);
    apart.predict(xa, va);
    fused.correctWith(accelerationOf(xf, vf), xf, vf, true);
  }
  EXPECT_EQ(apart.scaledDerivatives(), fused.scaledDerivatives());
  EXPECT_EQ(xa, xf);
  EXPECT_EQ(va, vf);
  EXPECT_GT(std::abs(xa[0].x - x[0].x), 0.1);  // it moved
}

TEST(Gear5, StabilityLimitUsedByThePlannerHolds) {
  // At the planner's limit the undamped amplitude grows by < 0.3 % per period; beyond it the
  // scheme becomes unusable quickly.
  EXPECT_LT(amplitudeGrowthPerPeriod(kGearStabilityLimit), 3e-3);
  EXPECT_GT(amplitudeGrowthPerPeriod(0.7), 2e-2);
  // Near the default dt (omega_max dt ~ 0.11) the spurious growth is ~5e-8 per period: over
  // the ~2000 fastest periods of a pile relaxation that is < 1e-4, far below any damping.
  EXPECT_LT(amplitudeGrowthPerPeriod(0.1), 1e-6);
}

// The spectral radius of one step is what the integrator does: on a dashpot strong enough to be
// unstable (zeta = 0.79 at omega dt = 0.11, the stiffest lattice mode of a restitution of 0.2 at
// the old default dt) the amplitude grows by rho per step; within the stable range it decays at
// least as fast as rho says.
TEST(Gear5Stability, SpectralRadiusIsTheGrowthPerStep) {
  long checked = 0;
  for (const double zeta : {0.3, 0.79}) {
    const double omegaDt = 0.11;
    const double rho = gearSpectralRadius(omegaDt, 2.0 * zeta * omegaDt);
    // Between 40 and 60 periods, once the growing (or slowest decaying) mode dominates.
    const OscillatorEnd early = integrateOscillator(omegaDt, zeta, 40.0);
    const OscillatorEnd late = integrateOscillator(omegaDt, zeta, 60.0);
    const double steps = (late.t - early.t) / omegaDt;
    const double growth =
        std::log(std::hypot(late.x, late.v) / std::hypot(early.x, early.v)) / steps;
    if (rho > 1.0) {
      EXPECT_NEAR(growth, std::log(rho), 0.05 * std::log(rho)) << zeta;
    } else {
      EXPECT_LE(growth, 0.95 * std::log(rho)) << zeta;  // it decays at least as fast
      EXPECT_LT(std::hypot(late.x, late.v), 1e-6) << zeta;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  EXPECT_GT(gearSpectralRadius(0.11, 2.0 * 0.79 * 0.11), 1.0);
  EXPECT_LT(gearSpectralRadius(0.11, 2.0 * 0.3 * 0.11), 1.0);
}

// The largest stable step lies on the boundary: stable there, unstable a little above, and never
// beyond the undamped limit.
TEST(Gear5Stability, LargestStableStepIsOnTheBoundary) {
  const double omega = 2.0e5;
  long checked = 0;
  for (const double damping : {0.0, 1e4, 1e5, 4e5, 1e6}) {
    const double dt = largestStableGearStep(omega, damping, kGearStabilityLimit / omega);
    EXPECT_TRUE(gearStepIsStable(omega, damping, dt)) << damping;
    EXPECT_LE(omega * dt, kGearStabilityLimit * (1.0 + 1e-12)) << damping;
    if (omega * dt < 0.99 * kGearStabilityLimit) {
      EXPECT_FALSE(gearStepIsStable(omega, damping, 1.01 * dt)) << damping;
      EXPECT_NEAR(damping * dt, 0.16, 0.06) << damping;  // b dt of about 0.16 at small omega dt
    }
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

}  // namespace
}  // namespace granpile
