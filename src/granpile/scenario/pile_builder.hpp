#pragma once
/// The paper's 30-degree pile on a triangular lattice (Luding & Matuttis, Sect. 2).
///
/// Layer M = 0 holds L immobile disks at z = 0, centred on x = 0, with centre spacing
/// `bottomSpacing`. Layer M = 1..H-1 holds L_M = L - 3M mobile disks with spacing d0, centred on
/// the same axis and raised d0 sin 60 per layer, H = floor((L-1)/3) + 1. Layer 1 sits as low as it
/// can without overlapping the bottom row (d0 sin 60 for the default spacing d0), so every
/// overlap starts at zero. N = H (L - 3(H-1)/2).
///
/// With `polygon` set the grains are regular polygons of diameter d0 (inscribed or
/// circumscribed), all turned by the same angle, on the same lattice, the fixed row included.
/// Layer 1 is then placed by bisection on the exact overlap, and a lattice on which the polygons
/// would overlap their neighbours is refused.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "granpile/particles/particle_store.hpp"
#include "granpile/shape/convex_polygon.hpp"
#include "granpile/shape/polygon_overlap.hpp"

namespace granpile {

/// The grains of a polygon pile.
struct PolygonGrain {
  int sides = 12;                                 ///< vertices of the regular polygon
  PolygonSize size = PolygonSize::Circumscribed;  ///< which diameter is d0
  double angle = 0.0;  ///< rad, direction of one vertex, counterclockwise from +x
};

/// Geometry and material of a pile30; plain data, validated by the scenario layer.
struct Pile30Spec {
  int bottomCount = 100;          ///< L, particles in the fixed bottom row
  double diameter = 1.5e-3;       ///< d0, m
  double density = 2500.0;        ///< kg/m^3
  double thickness = 1.5e-3;      ///< m, out-of-plane extent: mass = density (pi d0^2/4) thickness
  double bottomSpacing = 1.5e-3;  ///< m, centre spacing of the fixed row
  std::optional<PolygonGrain> polygon{};  ///< polygons instead of disks
  /// Lattice sites left empty: [layer M >= 1, index from the left from 0].
  std::vector<std::array<long, 2>> vacancies{};
};

/// H = floor((L-1)/3) + 1: the number of layers, the fixed one included.
int pileLayerCount(int bottomCount);
/// N = H (L - 3(H-1)/2): all particles, the fixed row included.
std::int64_t pileParticleCount(int bottomCount);
/// Mass of one grain, kg: density times the disk's or polygon's area times the thickness.
double grainMass(const Pile30Spec& spec);
/// The polygon of a polygon pile, in its body frame (no turn: the particles carry the angle).
ConvexPolygon pileGrainShape(const PolygonGrain& grain, double diameter);
/// The overlap of two of the pile's polygons (turned by grain.angle) placed `depth` closer
/// along the unit `direction` than where they touch.
PolygonOverlap latticeOverlap(const PolygonGrain& grain, double diameter, Vec2 direction,
                              double depth);

/// Throws InputError when the pile's polygons would overlap a lattice neighbour; no-op for
/// disks.
void checkPolygonLattice(const Pile30Spec& spec);

/// Builds the pile at rest, without its vacancies; particles are ordered by layer, then by x.
/// Throws InputError when polygons would overlap their lattice neighbours.
ParticleStore buildPile30(const Pile30Spec& spec);

}  // namespace granpile
