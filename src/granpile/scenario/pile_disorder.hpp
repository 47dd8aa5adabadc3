#pragma once
/// Size disorder of a pile's disks (Luding, Phys. Rev. E 55, 4720 (1997)): each grain's diameter
/// d_i = d0 (1 + xi_i), drawn from the scenario's seed in the pile's particle order (layer, then
/// x), so that one seed gives one pile on any machine and thread count.

#include <span>
#include <vector>

#include "granpile/particles/particle_store.hpp"
#include "granpile/scenario/scenario_spec.hpp"

namespace granpile {

/// Whether the grains' sizes differ at all (r > 0, or a bidisperse ratio other than 1).
inline bool isDisordered(const DisorderSection& d) {
  return d.distribution == SizeDistribution::Bidisperse ? d.ratio != 1.0 : d.size > 0.0;
}

/// Every particle's target diameter: drawn for the mobile grains (and the fixed row with
/// `disorder.bottom`), d0 for the others. Uniform: xi in [-r/2, r/2]; gaussian: standard
/// deviation r, redrawn outside +-3r; bidisperse: d0 ratio for a share `fraction`, else d0.
std::vector<double> disorderedDiameters(const ParticleStore& particles,
                                        const DisorderSection& disorder, double d0);

/// The least grain mass over m0 that the disorder allows (its time step must suit it).
double lightestMassFactor(const DisorderSection& disorder);

/// Puts the grains at `fraction` of the way from d0 to `target` (0: d0, 1: the target), with
/// their masses by area from `massOfD0` or constant, and their moments of inertia.
void resizeGrains(ParticleStore& particles, std::span<const double> target, double fraction,
                  double d0, double massOfD0, DisorderMass rule);

}  // namespace granpile
