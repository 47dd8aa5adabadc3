#pragma once
/// ParticleStore: the particles' state as structure-of-arrays, indexed 0..size()-1.
///
/// Design note: constant properties (radius, mass, shape, layer) sit apart from the dynamic
/// state (position, angle, velocities, force, torque) so that the force loop streams only what
/// it needs. A particle's index is its id in every output file. Immobile particles have
/// invMass = invInertia = 0: they never move, and forces on them are recorded (for analysis)
/// but never integrated. A particle is a disk of `radius`, or a convex polygon from `shapes`
/// (body frame about its centroid) whose bounding circle has `radius`.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "granpile/core/vec2.hpp"
#include "granpile/shape/convex_polygon.hpp"

namespace granpile {

/// All particles of a system.
struct ParticleStore {
  /// shapeIndex of a disk.
  static constexpr std::uint32_t kDisk = std::numeric_limits<std::uint32_t>::max();

  std::vector<Vec2> position;             ///< m, centre (a polygon's centroid)
  std::vector<double> angle;              ///< rad, counterclockwise rotation of the body frame
  std::vector<Vec2> velocity;             ///< m/s
  std::vector<double> angularVelocity;    ///< rad/s, counterclockwise
  std::vector<Vec2> force;                ///< N, contact forces plus gravity (no global damping)
  std::vector<double> torque;             ///< N m, about the centre, counterclockwise
  std::vector<double> radius;             ///< m, the disk's radius or the polygon's circumradius
  std::vector<double> mass;               ///< kg (the grain's mass even when fixed)
  std::vector<double> invMass;            ///< 1/kg; 0 for immobile particles
  std::vector<double> inertia;            ///< kg m^2, about the centre
  std::vector<double> invInertia;         ///< 1/(kg m^2); 0 for immobile particles
  std::vector<std::uint32_t> shapeIndex;  ///< index into `shapes`, or kDisk
  std::vector<std::int32_t> layer;        ///< pile layer M (0 = fixed bottom row)
  /// The lattice site within the layer, from the left from 0: a vacancy's site is skipped, so
  /// the grains of a holed pile keep the intact pile's numbers.
  std::vector<std::int32_t> site;
  std::vector<ConvexPolygon> shapes;  ///< the polygon shapes in use

  /// Number of particles.
  std::size_t size() const { return position.size(); }
  /// True for an immobile particle.
  bool isFixed(std::size_t i) const { return invMass[i] == 0.0; }
  /// True when particle i is a polygon.
  bool isPolygon(std::size_t i) const { return shapeIndex[i] != kDisk; }
  /// The polygon shape of particle i (isPolygon(i) must hold).
  const ConvexPolygon& polygonOf(std::size_t i) const { return shapes[shapeIndex[i]]; }

  /// Room for n particles: a store grown by doubling holds up to twice what it needs, for as
  /// long as the run.
  void reserve(std::size_t n) {
    position.reserve(n);
    angle.reserve(n);
    velocity.reserve(n);
    angularVelocity.reserve(n);
    force.reserve(n);
    torque.reserve(n);
    radius.reserve(n);
    mass.reserve(n);
    invMass.reserve(n);
    inertia.reserve(n);
    invInertia.reserve(n);
    shapeIndex.reserve(n);
    layer.reserve(n);
    site.reserve(n);
  }
  /// Appends a disk at rest; `fixed` makes it immobile. `siteIndex` -1: the site after the
  /// last particle's when that is in the same layer, else 0.
  void add(Vec2 pos, double r, double m, bool fixed, std::int32_t layerIndex,
           std::int32_t siteIndex = -1) {
    append(pos, 0.0, r, m, 0.5 * m * r * r, fixed, kDisk, layerIndex, siteIndex);
  }
  /// Appends polygon `shapes[shape]` at rest, turned by `turn` (rad).
  void addPolygon(Vec2 pos, double turn, std::uint32_t shape, double m, bool fixed,
                  std::int32_t layerIndex, std::int32_t siteIndex = -1) {
    const ConvexPolygon& s = shapes[shape];
    append(pos, turn, s.circumradius(), m, m * s.inertiaPerMass(), fixed, shape, layerIndex,
           siteIndex);
  }
  /// Gives disk `i` another radius and mass (its moment of inertia follows; a fixed disk stays
  /// fixed).
  void resizeDisk(std::size_t i, double r, double m) {
    const bool fixed = isFixed(i);
    radius[i] = r;
    mass[i] = m;
    inertia[i] = 0.5 * m * r * r;
    invMass[i] = fixed ? 0.0 : 1.0 / m;
    invInertia[i] = fixed ? 0.0 : 1.0 / inertia[i];
  }

 private:
  void append(Vec2 pos, double turn, double r, double m, double momentOfInertia, bool fixed,
              std::uint32_t shape, std::int32_t layerIndex, std::int32_t siteIndex) {
    if (siteIndex < 0)
      siteIndex = !layer.empty() && layer.back() == layerIndex ? site.back() + 1 : 0;
    position.push_back(pos);
    angle.push_back(turn);
    velocity.push_back({});
    angularVelocity.push_back(0.0);
    force.push_back({});
    torque.push_back(0.0);
    radius.push_back(r);
    mass.push_back(m);
    invMass.push_back(fixed ? 0.0 : 1.0 / m);
    inertia.push_back(momentOfInertia);
    invInertia.push_back(fixed ? 0.0 : 1.0 / momentOfInertia);
    shapeIndex.push_back(shape);
    layer.push_back(layerIndex);
    site.push_back(siteIndex);
  }
};

}  // namespace granpile
