#pragma once
/// Whether a static disk pile sits at a minimum of its potential energy, not at a saddle: the
/// exact Hessian of Pi (energy/pile_energy.hpp) over the neighbour list's pairs factorises as
/// positive definite (Sylvester's inertia). MD and FIRE stop where the forces vanish, which a
/// saddle satisfies too; this is their end-of-run check (relax.check_minimum), one factorisation.

#include "granpile/relax/pile_system.hpp"

namespace granpile {

/// True when the Hessian at the system's current positions is positive definite. The system
/// must hold disks under a disk law.
bool isEnergyMinimum(const PileSystem& system);

}  // namespace granpile
