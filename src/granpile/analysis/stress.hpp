#pragma once
/// Per-particle stress (Eq. 3 of Luding & Matuttis) and its principal axes (Eq. 4).
///
///   sigma_ab^(i) = (1/V^(i)) sum_c s_a f_b,
/// s = contact point - centre of i, f = the whole force (normal and tangential) that i exerts on
/// its partner at c. With this sign a compressed particle has positive normal stresses
/// (granular-mechanics convention). sigma_xz - sigma_zx = (1/V) sum_c s x f is the torque of the
/// contact forces on i over V: zero for a grain in torque balance without rolling torques.

#include <span>
#include <vector>

#include "granpile/contact/contact.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// A 2D stress tensor; xz and zx kept apart (equal for torque-free disks).
struct Stress2 {
  double xx = 0.0;  ///< sum s_x f_x / V
  double zz = 0.0;  ///< sum s_z f_z / V
  double xz = 0.0;  ///< sum s_x f_z / V
  double zx = 0.0;  ///< sum s_z f_x / V
};

/// Principal values and orientation of a stress tensor (paper Sect. 2).
struct PrincipalStress {
  double plus = 0.0;    ///< sigma+ = (xx + zz)/2
  double minus = 0.0;   ///< sigma- = (xx - zz)/2
  double star = 0.0;    ///< sigma* = xz (the symmetric part (xz + zx)/2)
  double max = 0.0;     ///< sigma+ + sqrt(sigma-^2 + sigma*^2)
  double min = 0.0;     ///< sigma+ - sqrt(sigma-^2 + sigma*^2)
  double phiDeg = 0.0;  ///< Eq. 4: angle of the major axis, counterclockwise from horizontal
};

/// Eq. 3 for every particle; V^(i) is `cellVolumes[i]`, or where that is empty `volume` for all
/// (sqrt(3)/2 d0^2 by default).
std::vector<Stress2> particleStress(const ParticleStore& particles,
                                    std::span<const Contact> contacts, double volume,
                                    std::span<const double> cellVolumes = {});

/// sigma+, sigma-, sigma*, the eigenvalues and phi = arctan((max - xx)/xz), in (-90, 90].
/// For xz = 0 the axes are the coordinate axes: phi = 0 when xx >= zz, else 90.
PrincipalStress principalAxes(const Stress2& s);

}  // namespace granpile
