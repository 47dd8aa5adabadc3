#include "granpile/relax/fire_relax.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "granpile/contact/pair_forces.hpp"
#include "granpile/core/errors.hpp"

namespace granpile {
namespace {
// FIRE 2.0's published defaults (Guenole et al. 2020; LAMMPS min_style fire), with the
// semi-implicit Euler integrator, the half step back on P <= 0 and the initial delay.
constexpr long kFireDelay = 20;            // N_delay: steps with P > 0 before dt may grow
constexpr double kFireGrow = 1.1;          // f_inc
constexpr double kFireShrink = 0.5;        // f_dec
constexpr double kFireAlphaStart = 0.25;   // alpha_start
constexpr double kFireAlphaShrink = 0.99;  // f_alpha
constexpr double kFireMaxDt = 10.0;        // dt_max / dt_MD
constexpr double kFireMinDt = 0.02;        // dt_min / dt_MD
}  // namespace

FireRelaxer::FireRelaxer(World world, RelaxSettings settings)
    : SteppedRelaxer(std::move(world), std::move(settings)),
      elasticLaw_(withoutDamping(system_.world.law)),
      elasticFriction_(withoutDamping(system_.world.friction)),
      moved_(system_.world.friction.active() ? system_.world.particles.size() : 0),
      turned_(moved_.size()),
      acceleration_(system_.world.particles.size()),
      angularAcceleration_(system_.rotates ? system_.world.particles.size() : 0) {
  fire_.dt = settings_.dt;
  fire_.alpha = kFireAlphaStart;
}

void FireRelaxer::advance(long steps) {
  for (long s = 0; s < steps; ++s) {
    fireStep();
    ++step_;
  }
}

void FireRelaxer::stepBack() {
  ParticleStore& p = system_.world.particles;
  FireParameters& f = fire_;
  f.positiveSteps = 0;
  ++f.negativeSteps;
  if (step_ >= kFireDelay) {
    f.dt = std::max(f.dt * kFireShrink, kFireMinDt * settings_.dt);
    f.alpha = kFireAlphaStart;
  }
  moveBy(-0.5 * f.dt);  // half a step back, then stop
  std::fill(p.velocity.begin(), p.velocity.end(), Vec2{});
  std::fill(p.angularVelocity.begin(), p.angularVelocity.end(), 0.0);
}

void FireRelaxer::fireStep() {
  ParticleStore& p = system_.world.particles;
  const bool rotates = system_.rotates;
  system_.neighbors.update(p);
  const SpringMotion motion{moved_, turned_, 1.0};
  system_.computeForcesWith(elasticLaw_, elasticFriction_, system_.world.gravity, &motion);
  std::fill(moved_.begin(), moved_.end(), Vec2{});
  std::fill(turned_.begin(), turned_.end(), 0.0);
  double power = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) power += dot(p.force[i], p.velocity[i]);
  if (rotates) {
    for (std::size_t i = 0; i < p.size(); ++i) power += p.torque[i] * p.angularVelocity[i];
  }
  FireParameters& f = fire_;
  if (power > 0.0) {
    f.negativeSteps = 0;
    if (++f.positiveSteps > kFireDelay) {
      f.dt = std::min(f.dt * kFireGrow, kFireMaxDt * settings_.dt);
      f.alpha *= kFireAlphaShrink;
    }
  } else {
    stepBack();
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
  if (rotates) {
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
  }
  if (rotates) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.angularVelocity[i] = (1.0 - f.alpha) * p.angularVelocity[i] + mix * angularAcceleration_[i];
    }
  }
  moveBy(f.dt);
}

void FireRelaxer::moveBy(double dt) {
  ParticleStore& p = system_.world.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += dt * p.velocity[i];
  if (system_.rotates) {
    for (std::size_t i = 0; i < p.size(); ++i) p.angle[i] += dt * p.angularVelocity[i];
  }
  for (std::size_t i = 0; i < moved_.size(); ++i) {
    moved_[i] += dt * p.velocity[i];
    turned_[i] += dt * p.angularVelocity[i];
  }
}

StateCheck FireRelaxer::check() {
  StateCheck c = system_.measure(system_.world.gravity);
  c.step = step_;
  c.time = time();
  c.rampDone = true;  // under full gravity from the start
  return c;
}

std::string FireRelaxer::review(StateCheck& c) {
  const std::string reason = system_.abortReason(c, settings_.abortOverlap);
  return reason.empty() ? stagnation(c) : reason;
}

RelaxState FireRelaxer::state() const {
  const ParticleStore& p = system_.world.particles;
  FireState fire{p.position, p.velocity, {}, {}, moved_, turned_, fire_, progress_};
  if (system_.rotates) {
    fire.angle = p.angle;
    fire.angularVelocity = p.angularVelocity;
  }
  return {step_, system_.neighborState(), std::move(fire)};
}

void FireRelaxer::restore(const RelaxState& s) {
  const FireState* fire = std::get_if<FireState>(&s.method);
  if (fire == nullptr) throw InputError("the state is not that of a FIRE run");
  ParticleStore& p = system_.world.particles;
  const std::size_t angles = system_.rotates ? p.size() : 0;
  if (fire->position.size() != p.size() || fire->velocity.size() != p.size() ||
      fire->angle.size() != angles || fire->angularVelocity.size() != angles ||
      fire->moved.size() != moved_.size() || fire->turned.size() != moved_.size()) {
    throw InputError(fmt::format("state for {} particles cannot continue a run of {}",
                                 fire->position.size(), p.size()));
  }
  step_ = s.step;
  p.position = fire->position;
  p.velocity = fire->velocity;
  if (system_.rotates) {
    p.angle = fire->angle;
    p.angularVelocity = fire->angularVelocity;
  }
  moved_ = fire->moved;
  turned_ = fire->turned;
  system_.restoreNeighbors(s.neighbors);
  fire_ = fire->parameters;
  progress_ = fire->progress;
}

}  // namespace granpile
