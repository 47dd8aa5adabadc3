#pragma once

#include <cstdint>

#include "granpile/core/vec2.hpp"

namespace granpile {

/// One closed contact of a configuration, as analysis and output see it.
struct Contact {
  std::uint32_t i = 0;       ///< first particle (lower index)
  std::uint32_t j = 0;       ///< second particle
  Vec2 point;                ///< m, disks: centre of i + (r_i - overlap/2) n; polygons: the
                             ///< centroid of the overlap area
  Vec2 normal;               ///< unit normal from i to j (polygons: perpendicular to the chord)
  double overlap = 0.0;      ///< m, disks: (d_i + d_j)/2 - r_ij > 0; polygons: 2 A/|chord|
  double normalForce = 0.0;  ///< N, magnitude of the force along n (positive = repulsive)
  double area = 0.0;         ///< m^2, the overlap area of two polygons (0 for disks)
  /// N, the friction force on j along t = perpendicular(n) = (-n_z, n_x) (0 without friction)
  double tangentialForce = 0.0;
  double rollingTorque = 0.0;  ///< N m, the rolling torque on i (j takes its opposite)
  bool slip = false;           ///< |F_t| is at the Coulomb limit mu |F_n|: the contact slides
  /// The force i exerts on j.
  Vec2 force() const { return normalForce * normal + tangentialForce * perpendicular(normal); }
};

}  // namespace granpile
