#pragma once
/// Continuum fields of a granular state by coarse-graining (Goldhirsch, Granular Matter 12, 239
/// (2010); Weinhart et al., Granular Matter 14, 289 (2012)) on a regular grid, with a kernel phi
/// of width w (cg_kernel.hpp):
///
///   density          rho(r) = sum_i m_i phi(r - r_i)                  (mobile grains)
///   packing fraction nu(r)  = sum_i A_i phi(r - r_i)                  (A_i the grain's area)
///   contact stress   sigma_ab(r) = sum_c l_a f_b integral_0^1 phi(r - r_i - s l) ds
///
/// for every contact c of grains i and j (fixed ones included): f the force i exerts on j, l the
/// branch vector r_j - r_i. With this sign compression is positive, as in Eq. 3 (stress.hpp),
/// and the fields obey momentum balance
///
///   div sigma = rho g + b,     b(r) = -sum_k F_k phi(r - r_k)  (k fixed, F_k the contacts' force
///                                                            on it: the support's reaction),
///
/// g = (0, -g), at every point of a static state where every mobile grain's net force vanishes,
/// near the base too: div sigma = sum_c f [phi(r - r_i) - phi(r - r_j)] exactly (the derivative
/// of the line integral along the branch), which `balance` evaluates so, the kernel's analytic
/// derivative along each branch, and then div sigma - rho g - b = -sum_i R_i phi(r - r_i) with
/// R_i the residual net forces. Integrated over the plane b is the weight the base carries.

#include <span>
#include <vector>

#include "granpile/analysis/cg_kernel.hpp"
#include "granpile/analysis/stress.hpp"
#include "granpile/contact/contact.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// A regular grid: nx by nz points, point (ix, iz) at origin + (ix, iz) spacing.
struct CgGrid {
  Vec2 origin;           ///< m
  double spacing = 0.0;  ///< m
  long nx = 0, nz = 0;
  long size() const { return nx * nz; }
  /// Point k = iz nx + ix.
  Vec2 point(long k) const {
    return origin + spacing * Vec2{static_cast<double>(k % nx), static_cast<double>(k / nx)};
  }
  /// The grid over the particles' centres, grown by `margin` on every side.
  static CgGrid covering(const ParticleStore& p, double spacing, double margin);
};

/// A 2D symmetric tensor.
struct Tensor2 {
  double xx = 0.0, zz = 0.0, xz = 0.0;
};

/// The fields at every grid point.
struct CgFields {
  CgGrid grid;
  std::vector<double> density;  ///< rho, kg/m^3 (per unit thickness: kg/m^2 over the thickness)
  std::vector<double> packing;  ///< nu, -
  std::vector<Stress2> stress;  ///< sigma, N/m (a 2D stress: force per length)
  std::vector<Tensor2> fabric;  ///< sum_i phi_i sum_(c of i) n n / sum_i phi_i: the mean fabric
  std::vector<Vec2> support;    ///< b, N/m^2
  /// div sigma - rho g - b (N/m^2): the residual of momentum balance
  std::vector<Vec2> balance;
};

/// The fields of `particles` and their `contacts` under gravity g (m/s^2, along -z): rho per unit
/// area of the plane (kg/m^2) and sigma a 2D stress (N/m), as Eq. 3's. The divergence is taken
/// over the branch's index, d_a sigma_ab with sigma_ab = sum l_a f_b (stress.hpp's order).
/// The grid's horizontal bands are filled in parallel, each from the contacts that reach it in
/// their order, so the fields do not depend on the number of threads.
CgFields coarseGrain(const ParticleStore& particles, std::span<const Contact> contacts,
                     const CgKernel& kernel, const CgGrid& grid, double gravity);

}  // namespace granpile
