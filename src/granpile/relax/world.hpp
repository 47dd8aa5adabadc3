#pragma once

#include "granpile/contact/contact_law.hpp"
#include "granpile/contact/friction.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// The physical system: particles, their contact law, and gravity.
struct World {
  ParticleStore particles;        ///< all particles, the fixed bottom row included
  ContactLaw law{LinearLaw({})};  ///< normal contact law
  Friction friction;              ///< tangential friction and rolling resistance (none: mu = 0)
  double gravity = 9.81;          ///< m/s^2, final magnitude of g (acts along -z)
  double baseHeight = 0.0;        ///< m, z of the bottom row's centres: zero of E_pot

  /// The acceleration residuals and stresses are measured in: g, or standard gravity where g is
  /// 0 (a configuration without gravity).
  double referenceGravity() const { return gravity > 0.0 ? gravity : 9.80665; }
};

}  // namespace granpile
