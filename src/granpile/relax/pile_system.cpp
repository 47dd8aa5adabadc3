#include "granpile/relax/pile_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "granpile/contact/pair_forces.hpp"
#include "granpile/core/errors.hpp"

namespace granpile {
namespace {
bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.z);
}
}  // namespace

PileSystem::PileSystem(World w, double skin)
    : world(std::move(w)),
      neighbors(skin, world.friction.active()),
      rotates(actsOnPolygons(world.law) || world.friction.active()) {
  const ParticleStore& p = world.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isPolygon(i) != actsOnPolygons(world.law)) {
      throw InputError(fmt::format("particle {} is a {}, but the {} law acts between {}", i,
                                   p.isPolygon(i) ? "polygon" : "disk", nameOf(world.law),
                                   actsOnPolygons(world.law) ? "polygons" : "disks"));
    }
  }
  neighbors.build(p);
  // The domain: the initial bounding box, grown by its larger side in every direction.
  domainLow_ = domainHigh_ = p.position.empty() ? Vec2{} : p.position[0];
  for (const Vec2 x : p.position) {
    domainLow_ = {std::min(domainLow_.x, x.x), std::min(domainLow_.z, x.z)};
    domainHigh_ = {std::max(domainHigh_.x, x.x), std::max(domainHigh_.z, x.z)};
  }
  const double margin =
      std::max({domainHigh_.x - domainLow_.x, domainHigh_.z - domainLow_.z, 4.0 * skin});
  domainLow_ -= Vec2{margin, margin};
  domainHigh_ += Vec2{margin, margin};
}

void PileSystem::computeForcesWith(const ContactLaw& law, const Friction& friction, double g,
                                   const SpringMotion* motion) {
  if (!friction.active()) {
    granpile::computeForces(law, neighbors.pairs(), neighbors.blocks(), g, world.particles);
    return;
  }
  const FrictionStep step{friction, neighbors.springs(), motion ? *motion : SpringMotion{},
                          motion ? neighbors.springs() : std::span<ContactSpring>{}};
  granpile::computeForces(law, neighbors.pairs(), neighbors.blocks(), g, world.particles, &step);
}

std::optional<FrictionStep> PileSystem::readFriction() const {
  if (!world.friction.active()) return std::nullopt;
  return FrictionStep{world.friction, neighbors.springs(), {}, {}};
}

StateCheck PileSystem::measure(double g) {
  ParticleStore& p = world.particles;
  StateCheck c;
  for (std::size_t i = 0; i < p.size() && c.nonFiniteParticle < 0; ++i) {
    if (!finite(p.position[i]) || !finite(p.velocity[i]) || !std::isfinite(p.angle[i]) ||
        !std::isfinite(p.angularVelocity[i]))
      c.nonFiniteParticle = static_cast<long>(i);
  }
  if (c.nonFiniteParticle >= 0) return c;  // the neighbour list cannot sort NaN positions
  neighbors.update(p);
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
    gravitational += p.mass[i] * g * (x.z - world.baseHeight);
    const double weight = p.mass[i] * world.referenceGravity();
    c.maxResidual = std::max(c.maxResidual, length(p.force[i]) / weight);
    if (rotates) {
      c.kineticEnergy += 0.5 * p.inertia[i] * p.angularVelocity[i] * p.angularVelocity[i];
      c.maxTorqueResidual =
          std::max(c.maxTorqueResidual, std::abs(p.torque[i]) / (weight * p.radius[i]));
    }
  }
  const std::optional<FrictionStep> friction = readFriction();
  const ContactMeasures contacts =
      measureContacts(world.law, neighbors.pairs(), p, friction ? &*friction : nullptr);
  c.maxOverlapRatio = contacts.maxOverlapRatio;
  c.maxOverlapPair = contacts.maxOverlapPair;
  c.potentialEnergy = gravitational + contacts.energy;
  // Grains in flight before any contact (no gravity): all of the energy is kinetic.
  c.keOverPe = c.potentialEnergy > 0.0 ? c.kineticEnergy / c.potentialEnergy
               : c.kineticEnergy > 0.0 ? std::numeric_limits<double>::infinity()
                                       : 0.0;
  return c;
}

std::string PileSystem::abortReason(const StateCheck& c, double abortOverlap) const {
  if (c.nonFiniteParticle >= 0) {
    return fmt::format("step {}: particle {} has a non-finite position, velocity or force; {}",
                       c.step, c.nonFiniteParticle, kAbortCause);
  }
  if (c.maxOverlapRatio > abortOverlap) {
    return fmt::format(
        "step {}: particles {} and {} overlap by {:.3g} of their diameter (limit "
        "relax.abort_overlap = {}); {}",
        c.step, c.maxOverlapPair.i, c.maxOverlapPair.j, c.maxOverlapRatio, abortOverlap,
        kAbortCause);
  }
  if (c.escapedParticle >= 0) {
    const Vec2 x = world.particles.position[c.escapedParticle];
    return fmt::format("step {}: particle {} left the domain, at (x, z) = ({:.4g}, {:.4g}) m; {}",
                       c.step, c.escapedParticle, x.x, x.z, kAbortCause);
  }
  return {};
}

std::vector<Contact> PileSystem::contacts() const {
  const std::optional<FrictionStep> friction = readFriction();
  return closedContacts(world.law, neighbors.pairs(), world.particles,
                        friction ? &*friction : nullptr);
}

NeighborState PileSystem::neighborState() const {
  return {{neighbors.pairs().begin(), neighbors.pairs().end()},
          {neighbors.springs().begin(), neighbors.springs().end()},
          neighbors.builtAt(),
          neighbors.builds()};
}

void PileSystem::restoreNeighbors(const NeighborState& s) {
  neighbors.restore(s.pairs, s.builtAt, s.builds, s.springs);
}

}  // namespace granpile
