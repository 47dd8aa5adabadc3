#pragma once
/// Analysis of a relaxed pile: dimensionless stresses, row profiles, force balance and the
/// contact network, as pure functions of the particles and their closed contacts.
///
/// Dimensionless units (paper Sect. 2): S = sigma l/(m g), X = (x - x_left)/l, with l the pile
/// width ((L-1) s + d0 for bottom spacing s; L d0 by default), x_left the left edge of the
/// bottom row, m g the weight of the mobile particles.

#include <span>
#include <vector>

#include "granpile/analysis/stress.hpp"
#include "granpile/contact/contact.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// Lengths and weights that make the pile's results dimensionless.
struct PileFrame {
  double width = 0.0;         ///< l, m
  double xLeft = 0.0;         ///< m, left edge of the bottom row
  double mobileWeight = 0.0;  ///< m g of all mobile particles, N
  double volume = 0.0;        ///< V^(i), m^2 (sqrt(3)/2 d0^2: the triangular-lattice cell)
  /// V^(i) of each particle (analysis.volume = "voronoi", radical_cells.hpp); empty: `volume`
  /// for every one.
  std::vector<double> cellVolumes;
  double diameter = 0.0;  ///< d0, m
};

/// Closed and open contacts of one region of the pile.
struct RegionCounts {
  long horizontalClosed = 0;  ///< closed contacts with |n_z| < 1/2 (within 30 deg of horizontal)
  long horizontalOpen = 0;    ///< lattice neighbours in the same layer that do not touch
  long inclinedClosed = 0;    ///< closed contacts with |n_z| >= 1/2
};

/// Contact network per region. The centre is the triangle under the pile's apex bounded by two
/// 60-degree lines, |x - x_c| tan 60 < z_top - z (z_top: the top layer's centres), the
/// directions along which a diamond lattice carries its load; the shoulders are the rest.
struct NetworkCounts {
  RegionCounts centre;     ///< inside the 60-degree triangle under the apex
  RegionCounts shoulders;  ///< outside it
};

/// Everything the outputs report about a relaxed pile.
struct PileAnalysis {
  std::vector<Stress2> stress;             ///< dimensionless S per particle
  std::vector<PrincipalStress> principal;  ///< principal values of S per particle
  std::vector<double> X;                   ///< dimensionless x per particle
  std::vector<double> volume;              ///< V^(i) of the stress per particle, m^2
  double row1SumSzzDx = 0.0;               ///< sum over layer 1 of S_zz dX, dX = d0/l
  double row1CentreSxxOverSzz = 0.0;       ///< mean S_xx/S_zz over |X - 0.5| < 0.1 in layer 1
  double bottomLoadOverWeight = 0.0;       ///< vertical force on the fixed row / (m g)
  /// The largest |S_xz - S_zx| of a mobile grain: its contact forces' torque, in units of S
  double maxStressAsymmetry = 0.0;
  long slidingContacts = 0;  ///< contacts at the Coulomb limit (Contact::slip)
  NetworkCounts network;     ///< contact network counts
};

/// The frame of a pile: l from the bottom row, m g from the mobile particles' masses.
PileFrame pileFrame(const ParticleStore& particles, double diameter, double gravity);

/// Analyses a relaxed pile; particles must be ordered by layer, then by x (as buildPile30 does).
PileAnalysis analysePile(const ParticleStore& particles, std::span<const Contact> contacts,
                         const PileFrame& frame);

}  // namespace granpile
