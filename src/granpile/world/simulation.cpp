#include "granpile/world/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granpile/contact/pair_forces.hpp"
#include "granpile/core/errors.hpp"
#include "granpile/core/parallel.hpp"

namespace granpile {

namespace {
bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.z);
}

// FIRE 2.0's published defaults (Guenole et al. 2020; LAMMPS min_style fire), with the
// semi-implicit Euler integrator, the half step back on P <= 0 and the initial delay.
constexpr long kFireDelay = 20;            // N_delay: steps with P > 0 before dt may grow
constexpr double kFireGrow = 1.1;          // f_inc
constexpr double kFireShrink = 0.5;        // f_dec
constexpr double kFireAlphaStart = 0.25;   // alpha_start
constexpr double kFireAlphaShrink = 0.99;  // f_alpha
constexpr double kFireMaxDt = 10.0;        // dt_max / dt_MD
constexpr double kFireMinDt = 0.02;        // dt_min / dt_MD

// The adaptive global damping: gamma = 1.75 omega for the measured slowest motion (of 1.5, 1.75
// and 2 the best on the L = 100 and 400 piles, docs/performance.md), kept within these multiples
// of its start (a pile that falls along a negative curvature gets the lowest).
constexpr double kDampingPerOmega = 1.75;
constexpr double kLeastDamping = 0.125;
constexpr double kMostDamping = 2.0;
}  // namespace

Simulation::Simulation(World world, RelaxSettings settings)
    : world_(std::move(world)),
      settings_(std::move(settings)),
      gear_(settings_.dt),
      spin_(settings_.dt),
      rotates_(actsOnPolygons(world_.law)),
      neighbors_(settings_.skin),
      acceleration_(settings_.method == RelaxMethod::Fire ? world_.particles.size() : 0),
      angularAcceleration_(rotates_ ? world_.particles.size() : 0),
      elasticLaw_(withoutDamping(world_.law)) {
  const ParticleStore& p = world_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isPolygon(i) != rotates_) {
      throw InputError(fmt::format("particle {} is a {}, but the {} law acts between {}", i,
                                   p.isPolygon(i) ? "polygon" : "disk", nameOf(world_.law),
                                   rotates_ ? "polygons" : "disks"));
    }
  }
  fire_.dt = settings_.dt;
  fire_.alpha = kFireAlphaStart;
  damping_.gamma = settings_.globalDamping;
  // Newton moves the particles without the integrator, whose six arrays held 144 MB at
  // L = 3000.
  if (settings_.method != RelaxMethod::Newton) gear_.start(p.position, p.velocity);
  if (rotates_) spin_.start(p.angle, p.angularVelocity);
  neighbors_.build(world_.particles);
  // The domain: the initial bounding box, grown by its larger side in every direction.
  const auto& pos = world_.particles.position;
  domainLow_ = domainHigh_ = pos.empty() ? Vec2{} : pos[0];
  for (const Vec2 x : pos) {
    domainLow_ = {std::min(domainLow_.x, x.x), std::min(domainLow_.z, x.z)};
    domainHigh_ = {std::max(domainHigh_.x, x.x), std::max(domainHigh_.z, x.z)};
  }
  const double margin =
      std::max({domainHigh_.x - domainLow_.x, domainHigh_.z - domainLow_.z, 4.0 * settings_.skin});
  domainLow_ -= Vec2{margin, margin};
  domainHigh_ += Vec2{margin, margin};
}

double Simulation::gravityAt(double t) const {
  if (t >= settings_.rampTime) return world_.gravity;
  return world_.gravity * 0.5 * (1.0 - std::cos(std::numbers::pi * t / settings_.rampTime));
}

void Simulation::computeForces(double g) {
  granpile::computeForces(world_.law, neighbors_.pairs(), neighbors_.blocks(), g, world_.particles);
}

void Simulation::step() {
  advance(1);
}

void Simulation::advance(long steps) {
  for (long s = 0; s < steps; ++s) {
    if (settings_.method == RelaxMethod::Fire) {
      fireStep();
    } else {
      gearStep(s > 0, s + 1 < steps);
    }
    ++step_;
  }
}

void Simulation::gearStep(bool predicted, bool predictNext) {
  ParticleStore& p = world_.particles;
  if (!predicted) {
    gear_.predict(p.position, p.velocity);
    if (rotates_) spin_.predict(p.angle, p.angularVelocity);
  }
  neighbors_.update(p);
  computeForces(gravityAt(time() + settings_.dt));
  const double gamma = damping_.gamma;
  const auto acceleration = [&](std::size_t i) {
    return p.invMass[i] == 0.0 ? Vec2{} : p.invMass[i] * p.force[i] - gamma * p.velocity[i];
  };
  gear_.correctWith(acceleration, p.position, p.velocity, predictNext);
  if (!rotates_) return;
  spin_.correctWith(
      [&](std::size_t i) {
        return p.invInertia[i] == 0.0
                   ? 0.0
                   : p.invInertia[i] * p.torque[i] - gamma * p.angularVelocity[i];
      },
      p.angle, p.angularVelocity, predictNext);
}

// One FIRE 2.0 step with the semi-implicit Euler integrator. The state lives in the Gear
// derivatives r0 = x and r1 = dt_MD v, so checkpoints and restore() serve both methods.
void Simulation::fireStep() {
  ParticleStore& p = world_.particles;
  neighbors_.update(p);
  granpile::computeForces(elasticLaw_, neighbors_.pairs(), neighbors_.blocks(), world_.gravity, p);
  double power = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) power += dot(p.force[i], p.velocity[i]);
  if (rotates_) {
    for (std::size_t i = 0; i < p.size(); ++i) power += p.torque[i] * p.angularVelocity[i];
  }
  FireState& f = fire_;
  if (power > 0.0) {
    f.negativeSteps = 0;
    if (++f.positiveSteps > kFireDelay) {
      f.dt = std::min(f.dt * kFireGrow, kFireMaxDt * settings_.dt);
      f.alpha *= kFireAlphaShrink;
    }
  } else {
    f.positiveSteps = 0;
    ++f.negativeSteps;
    if (step_ >= kFireDelay) {
      f.dt = std::max(f.dt * kFireShrink, kFireMinDt * settings_.dt);
      f.alpha = kFireAlphaStart;
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.position[i] -= 0.5 * f.dt * p.velocity[i];  // half a step back, then stop
      p.velocity[i] = {};
    }
    if (rotates_) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.angle[i] -= 0.5 * f.dt * p.angularVelocity[i];
        p.angularVelocity[i] = 0.0;
      }
    }
  }
  // v += dt a, then mix v towards the direction of a, then x += dt v. The norms are the kinetic
  // metric (m v^2 + I omega^2), so that rotations and translations mix in consistent units.
  double vv = 0.0, aa = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    acceleration_[i] = p.invMass[i] * p.force[i];
    p.velocity[i] += f.dt * acceleration_[i];
    vv += p.mass[i] * lengthSquared(p.velocity[i]);
    aa += p.mass[i] * lengthSquared(acceleration_[i]);
  }
  if (rotates_) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      angularAcceleration_[i] = p.invInertia[i] * p.torque[i];
      p.angularVelocity[i] += f.dt * angularAcceleration_[i];
      vv += p.inertia[i] * p.angularVelocity[i] * p.angularVelocity[i];
      aa += p.inertia[i] * angularAcceleration_[i] * angularAcceleration_[i];
    }
  }
  const double mix = aa > 0.0 ? f.alpha * std::sqrt(vv / aa) : 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = (1.0 - f.alpha) * p.velocity[i] + mix * acceleration_[i];
    p.position[i] += f.dt * p.velocity[i];
  }
  gear_.setPositionAndVelocity(p.position, p.velocity);
  if (!rotates_) return;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.angularVelocity[i] = (1.0 - f.alpha) * p.angularVelocity[i] + mix * angularAcceleration_[i];
    p.angle[i] += f.dt * p.angularVelocity[i];
  }
  spin_.setPositionAndVelocity(p.angle, p.angularVelocity);
}

StateCheck Simulation::check() {
  ParticleStore& p = world_.particles;
  StateCheck c;
  c.step = step_;
  c.time = time();
  c.rampDone = time() >= settings_.rampTime;
  for (std::size_t i = 0; i < p.size() && c.nonFiniteParticle < 0; ++i) {
    if (!finite(p.position[i]) || !finite(p.velocity[i]) || !std::isfinite(p.angle[i]) ||
        !std::isfinite(p.angularVelocity[i]))
      c.nonFiniteParticle = static_cast<long>(i);
  }
  if (c.nonFiniteParticle >= 0) return c;  // the neighbour list cannot sort NaN positions
  neighbors_.update(p);
  const double g = gravityAt(time());
  computeForces(g);
  double gravitational = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isFixed(i)) continue;
    if ((!finite(p.force[i]) || !std::isfinite(p.torque[i])) && c.nonFiniteParticle < 0)
      c.nonFiniteParticle = static_cast<long>(i);
    const Vec2 x = p.position[i];
    if (c.escapedParticle < 0 &&
        (x.x < domainLow_.x || x.z < domainLow_.z || x.x > domainHigh_.x || x.z > domainHigh_.z)) {
      c.escapedParticle = static_cast<long>(i);
    }
    c.kineticEnergy += 0.5 * p.mass[i] * lengthSquared(p.velocity[i]);
    gravitational += p.mass[i] * g * (x.z - world_.baseHeight);
    c.maxResidual = std::max(c.maxResidual, length(p.force[i]) / (p.mass[i] * world_.gravity));
    if (rotates_) {
      c.kineticEnergy += 0.5 * p.inertia[i] * p.angularVelocity[i] * p.angularVelocity[i];
      c.maxTorqueResidual = std::max(
          c.maxTorqueResidual, std::abs(p.torque[i]) / (p.mass[i] * world_.gravity * p.radius[i]));
    }
  }
  const ContactMeasures contacts = measureContacts(world_.law, neighbors_.pairs(), p);
  c.maxOverlapRatio = contacts.maxOverlapRatio;
  c.maxOverlapPair = contacts.maxOverlapPair;
  c.potentialEnergy = gravitational + contacts.energy;
  c.keOverPe = c.potentialEnergy > 0.0 ? c.kineticEnergy / c.potentialEnergy : 0.0;
  return c;
}

// Empty when the state looks sane; otherwise what is wrong, where, and the likely cause.
std::string Simulation::abortReason(const StateCheck& c) {
  constexpr std::string_view kCause =
      "the time step is probably too large for the stiffness, or the damping too small";
  if (c.nonFiniteParticle >= 0) {
    return fmt::format("step {}: particle {} has a non-finite position, velocity or force; {}",
                       c.step, c.nonFiniteParticle, kCause);
  }
  if (c.maxOverlapRatio > settings_.abortOverlap) {
    return fmt::format(
        "step {}: particles {} and {} overlap by {:.3g} of their diameter (limit "
        "relax.abort_overlap = {}); {}",
        c.step, c.maxOverlapPair.i, c.maxOverlapPair.j, c.maxOverlapRatio, settings_.abortOverlap,
        kCause);
  }
  if (c.escapedParticle >= 0) {
    const Vec2 x = world_.particles.position[c.escapedParticle];
    return fmt::format("step {}: particle {} left the domain, at (x, z) = ({:.4g}, {:.4g}) m; {}",
                       c.step, c.escapedParticle, x.x, x.z, kCause);
  }
  // FIRE's kinetic energy is fictitious and rises by design while it accelerates downhill. A
  // pile already calm by the stop criterion may creep, its kinetic energy rising for tens of
  // thousands of steps at E_kin/E_pot ~ 1e-17 (L = 1000): only a rise above that criterion counts.
  if (settings_.method == RelaxMethod::Md && c.rampDone && c.step > settings_.checkEvery) {
    const bool rising =
        c.kineticEnergy > previousKineticEnergy_ && c.keOverPe >= settings_.keOverPe;
    keRisingChecks_ = rising ? keRisingChecks_ + 1 : 0;
    if (keRisingChecks_ >= settings_.abortKeRisingChecks) {
      return fmt::format(
          "step {}: the kinetic energy rose at {} consecutive checks after the "
          "gravity ramp (relax.abort_ke_rising_checks); {}",
          c.step, keRisingChecks_, kCause);
    }
  }
  previousKineticEnergy_ = c.kineticEnergy;
  return {};
}

// At the first check a window after the last measurement: the Rayleigh quotient of the Hessian
// along the displacement dx since then, omega^2 = -dx.dF / dx.M dx with dF the change of the net
// forces (polygons: with the turns, torques and moments of inertia), and gamma halfway (in log) to
// 1.75 omega. The window is a radian of the estimated slowest mode omega_1, over which the fast
// modes average out of dx: omega is that of the slow motion that the damping must follow, which
// at L = 1000 falls to about 0.4 omega_1 once the pile has collapsed (docs/performance.md).
void Simulation::adaptDamping() {
  const ParticleStore& p = world_.particles;
  DampingState& d = damping_;
  if (d.measuredAt >= 0 && step_ - d.measuredAt < settings_.dampingWindow) return;
  if (d.measuredAt >= 0) {
    double curvature = 0.0, inertia = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.isFixed(i)) continue;
      const Vec2 dx = p.position[i] - d.position[i];
      curvature -= dot(dx, p.force[i] - d.force[i]);
      inertia += p.mass[i] * lengthSquared(dx);
      if (rotates_) {
        const double turn = p.angle[i] - d.angle[i];
        curvature -= turn * (p.torque[i] - d.torque[i]);
        inertia += p.inertia[i] * turn * turn;
      }
    }
    // No motion since the last measurement (inertia 0): nothing to follow, gamma stays.
    if (inertia > 0.0) {
      const double least = kLeastDamping * settings_.globalDamping;
      const double target =
          curvature > 0.0 ? kDampingPerOmega * std::sqrt(curvature / inertia) : least;
      d.gamma =
          std::sqrt(d.gamma * std::clamp(target, least, kMostDamping * settings_.globalDamping));
    }
  }
  d.measuredAt = step_;
  d.position = p.position;
  d.force = p.force;
  if (rotates_) {
    d.angle = p.angle;
    d.torque = p.torque;
  }
}

RelaxResult Simulation::relax(const CheckCallback& onCheck) {
  if (settings_.method == RelaxMethod::Newton) return relaxByNewton(onCheck);
  RelaxResult result;
  while (true) {
    // To the next multiple of checkEvery, or to maxSteps.
    advance(std::max(1L, std::min(settings_.checkEvery - step_ % settings_.checkEvery,
                                  settings_.maxSteps - step_)));
    const bool last = step_ >= settings_.maxSteps;
    result.last = check();
    if (settings_.adaptiveDamping && result.last.rampDone) adaptDamping();
    result.last.globalDamping = damping_.gamma;
    result.reason = abortReason(result.last);
    if (!result.reason.empty()) {
      result.ending = RelaxEnding::Aborted;
      if (onCheck) onCheck(result.last);
      return result;
    }
    if (onCheck && !onCheck(result.last)) {
      result.ending = RelaxEnding::Stopped;
      return result;
    }
    const StateCheck& c = result.last;
    // FIRE's velocities are fictitious: only the force residual says it is static.
    const bool calm = settings_.method == RelaxMethod::Fire || c.keOverPe < settings_.keOverPe;
    if (c.rampDone && calm && c.maxResidual < settings_.residual &&
        c.maxTorqueResidual < settings_.residual) {
      result.ending = RelaxEnding::Static;
      return result;
    }
    if (last) {
      result.ending = RelaxEnding::StepLimit;
      return result;
    }
  }
}

std::vector<Contact> Simulation::contacts() const {
  return closedContacts(world_.law, neighbors_.pairs(), world_.particles);
}

SimulationState Simulation::state() const {
  SimulationState s;
  s.step = step_;
  if (settings_.method == RelaxMethod::Newton) {
    // Newton's state is the iterate, at rest, so that a resumed run continues from it rather
    // than from the pile it started from.
    s.gear[0] = world_.particles.position;
    for (std::size_t k = 1; k < s.gear.size(); ++k) s.gear[k].assign(s.gear[0].size(), Vec2{});
  } else {
    s.gear = gear_.scaledDerivatives();
  }
  if (rotates_) s.spin = spin_.scaledDerivatives();
  s.pairs.assign(neighbors_.pairs().begin(), neighbors_.pairs().end());
  s.listBuiltAt = neighbors_.builtAt();
  s.listBuilds = neighbors_.builds();
  s.keRisingChecks = keRisingChecks_;
  s.previousKineticEnergy = previousKineticEnergy_;
  s.fire = fire_;
  s.damping = damping_;
  return s;
}

void Simulation::restore(const SimulationState& s) {
  ParticleStore& p = world_.particles;
  for (const auto& r : s.gear) {
    if (r.size() != p.size()) {
      throw SimulationError(
          fmt::format("state for {} particles cannot continue a run of {}", r.size(), p.size()));
    }
  }
  if (rotates_) {
    for (const auto& r : s.spin) {
      if (r.size() != p.size()) {
        throw SimulationError(fmt::format(
            "state with {} angles cannot continue a run of {} polygons", r.size(), p.size()));
      }
    }
  }
  const std::size_t angles = rotates_ ? p.size() : 0;
  if (s.damping.measuredAt >= 0 &&
      (s.damping.position.size() != p.size() || s.damping.force.size() != p.size() ||
       s.damping.angle.size() != angles || s.damping.torque.size() != angles)) {
    throw SimulationError(fmt::format("damping state for {} particles cannot continue a run of {}",
                                      s.damping.position.size(), p.size()));
  }
  step_ = s.step;
  if (settings_.method == RelaxMethod::Newton) {
    std::copy(s.gear[0].begin(), s.gear[0].end(), p.position.begin());
    std::fill(p.velocity.begin(), p.velocity.end(), Vec2{});
  } else {
    gear_.restore(s.gear, p.position, p.velocity);
  }
  if (rotates_) spin_.restore(s.spin, p.angle, p.angularVelocity);
  neighbors_.restore(s.pairs, s.listBuiltAt, s.listBuilds);
  keRisingChecks_ = s.keRisingChecks;
  previousKineticEnergy_ = s.previousKineticEnergy;
  fire_ = s.fire;
  damping_ = s.damping;
}

}  // namespace granpile
