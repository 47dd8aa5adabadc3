#pragma once
/// The pair loops over a neighbour list, one per shape pair, instantiated per contact law.
///
/// Disks i, j with centres r_i, r_j: n_ij = (r_j - r_i)/r_ij and the overlap
/// delta = r_i + r_j - r_ij. A pair contributes only when delta > 0. The law's magnitude f acts
/// as -f n on i and +f n on j (action = reaction) along the line of centres: no torque.
///
/// Polygons: the bounding circles filter the pairs, then polygon_overlap.hpp gives the area, the
/// centroid c and the normal n from i to j (perpendicular to the chord). The force f n acts on j
/// and -f n on i, both at c, so the torques are (c - r_i) x (-f n) and (c - r_j) x (f n) and the
/// pair's total torque about any point vanishes. The law (AreaLaw) selects this loop once per
/// force evaluation, never per contact.
///
/// Immobile partners need no special case: the integrator never moves them (infinite mass and
/// inertia), which is Eq. (2)'s "mass of the immobile contact partner set to infinity".

#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "granpile/contact/contact.hpp"
#include "granpile/contact/contact_law.hpp"
#include "granpile/core/index_pair.hpp"
#include "granpile/core/pair_blocks.hpp"
#include "granpile/particles/particle_store.hpp"
#include "granpile/shape/polygon_overlap.hpp"

namespace granpile {

/// Calls fn(pair, normal, overlap, k) for every listed pair whose disks overlap, k its index in
/// `pairs`.
template <class Fn>
inline void forEachOverlap(std::span<const IndexPair> pairs, const ParticleStore& p, Fn&& fn) {
  const Vec2* pos = p.position.data();
  const double* rad = p.radius.data();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const IndexPair pair = pairs[k];
    const Vec2 d = pos[pair.j] - pos[pair.i];
    const double reach = rad[pair.i] + rad[pair.j];
    const double dist2 = lengthSquared(d);
    if (dist2 >= reach * reach) continue;
    const double dist = std::sqrt(dist2);
    fn(pair, (1.0 / dist) * d, reach - dist, k);
  }
}

/// Adds the contact forces of `law` for `pairs` to p.force: -f n on i, +f n on j.
template <class Law>
inline void scatterForcesWith(const Law& law, std::span<const IndexPair> pairs, ParticleStore& p) {
  Vec2* force = p.force.data();
  const Vec2* vel = p.velocity.data();
  forEachOverlap(pairs, p, [&](IndexPair pair, Vec2 n, double overlap, std::size_t) {
    const double vn = dot(vel[pair.j] - vel[pair.i], n);
    const Vec2 f = law.evaluate(overlap, vn).magnitude * n;
    force[pair.i] -= f;
    force[pair.j] += f;
  });
}

/// The geometry of one overlapping polygon pair.
struct PolygonContactGeometry {
  PolygonOverlap overlap;  ///< area, centroid (the contact point), chord
  Vec2 normal;             ///< unit normal from i to j (the line of centres if the chord vanishes)
  double chordLength = 0.0;  ///< |chord|, m
  double scale = 0.0;        ///< the law's pair length l, m
  /// The equivalent depth 2A/|chord| (exact for a corner in a side), m.
  double depth() const { return chordLength > 0.0 ? 2.0 * overlap.area / chordLength : 0.0; }
};

/// Every polygon's vertices in the world frame, placed once per force evaluation rather than
/// once per pair.
struct PlacedPolygons {
  std::vector<Vec2> vertices;  ///< particle i's vertices start at i * stride
  std::size_t stride = 0;      ///< the largest vertex count of the shapes
  /// Particle i's vertices.
  std::span<const Vec2> of(const ParticleStore& p, std::size_t i) const {
    return {vertices.data() + i * stride, p.polygonOf(i).size()};
  }
};

/// Places every polygon of `p` into `out` (reusing its storage).
void placePolygons(const ParticleStore& p, PlacedPolygons& out);

/// The geometry of polygons pair.i and pair.j, or nothing where they do not overlap.
inline std::optional<PolygonContactGeometry> polygonContact(IndexPair pair, const ParticleStore& p,
                                                            const PlacedPolygons& placed) {
  const Vec2 d = p.position[pair.j] - p.position[pair.i];
  const double reach = p.radius[pair.i] + p.radius[pair.j];
  if (lengthSquared(d) >= reach * reach) return std::nullopt;
  PolygonContactGeometry g;
  g.overlap = overlapPolygons(placed.of(p, pair.i), placed.of(p, pair.j));
  if (g.overlap.area == 0.0) return std::nullopt;
  g.chordLength = length(g.overlap.chord);
  g.normal = g.chordLength > 0.0 ? g.overlap.normal() : (1.0 / length(d)) * d;
  g.scale = AreaLaw::lengthScale(p.radius[pair.i], p.radius[pair.j]);
  return g;
}

/// Calls fn(pair, geometry) for every listed pair of polygons that overlap.
template <class Fn>
inline void forEachPolygonOverlap(std::span<const IndexPair> pairs, const ParticleStore& p,
                                  const PlacedPolygons& placed, Fn&& fn) {
  for (const IndexPair pair : pairs) {
    if (const std::optional<PolygonContactGeometry> g = polygonContact(pair, p, placed)) {
      fn(pair, *g);
    }
  }
}

/// Relative normal velocity of j with respect to i at the polygon contact point.
inline double contactNormalVelocity(const ParticleStore& p, IndexPair pair,
                                    const PolygonContactGeometry& g) {
  const Vec2 c = g.overlap.centroid;
  const Vec2 vi =
      p.velocity[pair.i] + p.angularVelocity[pair.i] * perpendicular(c - p.position[pair.i]);
  const Vec2 vj =
      p.velocity[pair.j] + p.angularVelocity[pair.j] * perpendicular(c - p.position[pair.j]);
  return dot(vj - vi, g.normal);
}

/// The polygon loop: adds AreaLaw's forces and their torques to p.force and p.torque.
inline void scatterForcesWith(const AreaLaw& law, std::span<const IndexPair> pairs,
                              const PlacedPolygons& placed, ParticleStore& p) {
  forEachPolygonOverlap(pairs, p, placed, [&](IndexPair pair, const PolygonContactGeometry& g) {
    const double vn = contactNormalVelocity(p, pair, g);
    const Vec2 f = law.evaluate(g.overlap.area, g.chordLength, g.scale, vn).magnitude * g.normal;
    const Vec2 c = g.overlap.centroid;
    p.force[pair.i] -= f;
    p.force[pair.j] += f;
    p.torque[pair.i] -= cross(c - p.position[pair.i], f);
    p.torque[pair.j] += cross(c - p.position[pair.j], f);
  });
}

struct FrictionStep;

/// Sets p.force to gravity m g (0, -1) plus every contact force of `law`, and (for polygons, or
/// with `friction`) p.torque to their torques; with `friction` its springs move and, where it
/// writes, are stored (frictional_pairs.hpp). Threads scatter the even blocks of `blocks`, then
/// the odd ones (pair_blocks.hpp), so the result does not depend on the number of threads.
void computeForces(const ContactLaw& law, std::span<const IndexPair> pairs,
                   const PairBlocks& blocks, double gravity, ParticleStore& p,
                   const FrictionStep* friction = nullptr);

/// What a state check needs from the contacts.
struct ContactMeasures {
  double energy = 0.0;           ///< J, total elastic energy
  double maxOverlapRatio = 0.0;  ///< largest overlap (polygons: depth) / smaller diameter
  IndexPair maxOverlapPair;      ///< the pair with that overlap
};

/// Elastic energy (with `friction`, its springs' too) and the largest relative overlap of the
/// listed contacts; `friction` is only read.
ContactMeasures measureContacts(const ContactLaw& law, std::span<const IndexPair> pairs,
                                const ParticleStore& p, const FrictionStep* friction = nullptr);

/// The closed contacts (overlap > 0) with their geometry and forces; `friction` is only read.
std::vector<Contact> closedContacts(const ContactLaw& law, std::span<const IndexPair> pairs,
                                    const ParticleStore& p, const FrictionStep* friction = nullptr);

}  // namespace granpile
