#include "granpile/relax/md_relax.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granpile/core/errors.hpp"

namespace granpile {
namespace {
// The adaptive global damping: gamma = 1.75 omega for the measured slowest motion (of 1.5, 1.75
// and 2 the best on the L = 100 and 400 piles), kept within these multiples of its start (a pile
// that falls along a negative curvature gets the lowest).
constexpr double kDampingPerOmega = 1.75;
constexpr double kLeastDamping = 0.125;

template <class T>
void requireSize(const std::array<std::vector<T>, 6>& derivatives, std::size_t n,
                 const char* what) {
  for (const auto& r : derivatives) {
    if (r.size() != n) {
      throw InputError(
          fmt::format("state with {} {} cannot continue a run of {}", r.size(), what, n));
    }
  }
}
}  // namespace

MdRelaxer::MdRelaxer(World world, RelaxSettings settings)
    : SteppedRelaxer(std::move(world), std::move(settings)),
      gear_(settings_.dt),
      spin_(settings_.dt) {
  const ParticleStore& p = system_.world.particles;
  damping_.gamma = settings_.md.globalDamping;
  gear_.start(p.position, p.velocity);
  if (system_.rotates) spin_.start(p.angle, p.angularVelocity);
}

double MdRelaxer::gravityAt(double t) const {
  const double g = system_.world.gravity;
  const double ramp = settings_.md.rampTime;
  if (t >= ramp) return g;
  return g * 0.5 * (1.0 - std::cos(std::numbers::pi * t / ramp));
}

void MdRelaxer::advance(long steps) {
  for (long s = 0; s < steps; ++s) {
    gearStep(s > 0, s + 1 < steps);
    ++step_;
  }
}

void MdRelaxer::gearStep(bool predicted, bool predictNext) {
  ParticleStore& p = system_.world.particles;
  if (!predicted) {
    gear_.predict(p.position, p.velocity);
    if (system_.rotates) spin_.predict(p.angle, p.angularVelocity);
  }
  system_.neighbors.update(p);
  // The springs move with the relative velocities of the predicted state over the step.
  const SpringMotion motion{p.velocity, p.angularVelocity, settings_.dt};
  system_.computeForces(gravityAt(time() + settings_.dt), &motion);
  const double gamma = damping_.gamma;
  const auto acceleration = [&](std::size_t i) {
    return p.invMass[i] == 0.0 ? Vec2{} : p.invMass[i] * p.force[i] - gamma * p.velocity[i];
  };
  gear_.correctWith(acceleration, p.position, p.velocity, predictNext);
  if (!system_.rotates) return;
  spin_.correctWith(
      [&](std::size_t i) {
        return p.invInertia[i] == 0.0
                   ? 0.0
                   : p.invInertia[i] * p.torque[i] - gamma * p.angularVelocity[i];
      },
      p.angle, p.angularVelocity, predictNext);
}

StateCheck MdRelaxer::check() {
  StateCheck c = system_.measure(gravityAt(time()));
  c.step = step_;
  c.time = time();
  c.rampDone = time() >= settings_.md.rampTime;
  return c;
}

std::string MdRelaxer::review(StateCheck& c) {
  if (settings_.md.adaptiveDamping && c.rampDone) adaptDamping();
  c.globalDamping = damping_.gamma;
  std::string reason = system_.abortReason(c, settings_.abortOverlap);
  if (!reason.empty()) return reason;
  // A pile already calm by the stop criterion may creep, its kinetic energy rising for tens of
  // thousands of steps at E_kin/E_pot ~ 1e-17: only a rise above that criterion counts. A grain
  // that falls (off a perch, into a hole) gains kinetic energy as the pile loses potential
  // energy: only a rise of the total, which damping and dashpots can only lower, is unstable.
  const double total = c.kineticEnergy + c.potentialEnergy;
  if (c.rampDone && c.step > settings_.checkEvery) {
    const bool rising = c.kineticEnergy > previousKineticEnergy_ && total > previousTotalEnergy_ &&
                        c.keOverPe >= settings_.md.keOverPe;
    keRisingChecks_ = rising ? keRisingChecks_ + 1 : 0;
    if (keRisingChecks_ >= settings_.md.abortKeRisingChecks) {
      return fmt::format(
          "step {}: the kinetic energy rose at {} consecutive checks after the "
          "gravity ramp (relax.abort_ke_rising_checks); {}",
          c.step, keRisingChecks_, kAbortCause);
    }
  }
  previousKineticEnergy_ = c.kineticEnergy;
  previousTotalEnergy_ = total;
  return stagnation(c);
}

bool MdRelaxer::calm(const StateCheck& c) const {
  return c.keOverPe < settings_.md.keOverPe;
}

// At the first check a window after the last measurement: the Rayleigh quotient of the Hessian
// along the displacement dx since then, omega^2 = -dx.dF / dx.M dx with dF the change of the net
// forces (polygons: with the turns, torques and moments of inertia), and gamma halfway (in log) to
// 1.75 omega. The window is a radian of the estimated slowest mode omega_1, over which the fast
// modes average out of dx: omega is that of the slow motion that the damping must follow, well
// below omega_1 once a large pile has collapsed (docs/physics.md).
void MdRelaxer::adaptDamping() {
  const ParticleStore& p = system_.world.particles;
  DampingState& d = damping_;
  if (d.measuredAt >= 0 && step_ - d.measuredAt < settings_.md.dampingWindow) return;
  if (d.measuredAt >= 0) {
    double curvature = 0.0, inertia = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.isFixed(i)) continue;
      const Vec2 dx = p.position[i] - d.position[i];
      curvature -= dot(dx, p.force[i] - d.force[i]);
      inertia += p.mass[i] * lengthSquared(dx);
      if (system_.rotates) {
        const double turn = p.angle[i] - d.angle[i];
        curvature -= turn * (p.torque[i] - d.torque[i]);
        inertia += p.inertia[i] * turn * turn;
      }
    }
    // No motion since the last measurement (inertia 0): nothing to follow, gamma stays.
    if (inertia > 0.0) {
      const double start = settings_.md.globalDamping;
      const double least = kLeastDamping * start;
      const double target =
          curvature > 0.0 ? kDampingPerOmega * std::sqrt(curvature / inertia) : least;
      d.gamma = std::sqrt(d.gamma * std::clamp(target, least, kMostDampingFactor * start));
    }
  }
  d.measuredAt = step_;
  d.position = p.position;
  d.force = p.force;
  if (system_.rotates) {
    d.angle = p.angle;
    d.torque = p.torque;
  }
}

RelaxState MdRelaxer::state() const {
  MdState md{gear_.scaledDerivatives(), {},        keRisingChecks_, previousKineticEnergy_,
             previousTotalEnergy_,      progress_, damping_};
  if (system_.rotates) md.spin = spin_.scaledDerivatives();
  return {step_, system_.neighborState(), std::move(md)};
}

void MdRelaxer::restore(const RelaxState& s) {
  const MdState* md = std::get_if<MdState>(&s.method);
  if (md == nullptr) throw InputError("the state is not that of an MD run");
  ParticleStore& p = system_.world.particles;
  requireSize(md->gear, p.size(), "particles");
  if (system_.rotates) requireSize(md->spin, p.size(), "angles");
  const DampingState& d = md->damping;
  const std::size_t angles = system_.rotates ? p.size() : 0;
  if (d.measuredAt >= 0 && (d.position.size() != p.size() || d.force.size() != p.size() ||
                            d.angle.size() != angles || d.torque.size() != angles)) {
    throw InputError(fmt::format("damping state for {} particles cannot continue a run of {}",
                                 d.position.size(), p.size()));
  }
  step_ = s.step;
  gear_.restore(md->gear, p.position, p.velocity);
  if (system_.rotates) spin_.restore(md->spin, p.angle, p.angularVelocity);
  system_.restoreNeighbors(s.neighbors);
  keRisingChecks_ = md->keRisingChecks;
  previousKineticEnergy_ = md->previousKineticEnergy;
  previousTotalEnergy_ = md->previousTotalEnergy;
  progress_ = md->progress;
  damping_ = d;
}

}  // namespace granpile
