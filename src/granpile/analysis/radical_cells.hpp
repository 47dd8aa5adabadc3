#pragma once
/// Each grain's radical Voronoi cell, the stress volume V^(i) of analysis.volume = "voronoi":
/// the cells of the power diagram of the disks, the points x nearer in power,
/// |x - c_i|^2 - r_i^2, to grain i than to any other grain.
///
/// CGAL's 2D regular triangulation of the centres weighted by r_i^2 (the power diagram's dual,
/// Debian's libcgal-dev) gives each cell its neighbours; the cell is then the square of
/// half-width d_i about the grain cut by the radical lines of those neighbours. Inside a packing
/// every cell lies within that square (a hexagon of apothem about r_i), so the square only ends
/// the cells that the diagram leaves unbounded, those on the pile's surface, one diameter from
/// their grain. A grain whose cell is empty (hidden by larger neighbours, which a packing of
/// disks that barely overlap does not have) gets the area of that square.

#include <vector>

#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// The area of every particle's cell, m^2, in the particles' order (fixed ones included: their
/// cells bound the others from below). Particles must be disks.
std::vector<double> radicalCellAreas(const ParticleStore& particles);

}  // namespace granpile
