#pragma once
/// The pair loops with friction (friction.hpp): normal force, tangential force and rolling
/// torque of each contact, its springs read from and written back to the listed pair's slot.
///
/// A contact of i and j with normal n (i to j), tangent t = perpendicular(n) and contact point c
/// gets F = F_n n + F_t t on j and -F on i, at c; the torques are (c - r_i) x (-F) + M on i and
/// (c - r_j) x F - M on j, M the rolling torque. Disks: c = r_i + (r_i - delta/2) n, polygons:
/// the centroid of the overlap. The contact points' relative velocity uses the full radii for
/// disks, c for polygons.

#include <cstddef>
#include <span>

#include "granpile/contact/friction.hpp"
#include "granpile/contact/pair_forces.hpp"

namespace granpile {

/// How the springs move in one force evaluation: by `scale` times the relative motion of the
/// contact points that `translation` and `rotation` give: MD's velocities and dt, FIRE's
/// displacements since its last evaluation and 1. Empty spans: they do not move.
struct SpringMotion {
  std::span<const Vec2> translation;
  std::span<const double> rotation;
  double scale = 0.0;
};

/// Friction in one force evaluation: its law, the listed pairs' springs (one per pair of the
/// whole list), their motion, and where the springs after it go (empty: they are only read).
struct FrictionStep {
  const Friction& friction;
  std::span<const ContactSpring> springs;
  SpringMotion motion;
  std::span<ContactSpring> store;
};

/// All forces of one frictional contact.
struct FrictionalForce {
  NormalForce normal;      ///< along n, positive = repulsive
  SpringForce tangent;     ///< F_t along t on j
  SpringForce rolling;     ///< M on i (0 without rolling resistance)
  double stiffness = 0.0;  ///< K_n, N/m
};

/// The relative motion of j's contact point against i's over the step, along t, and the
/// relative turn theta_i - theta_j, from `motion` (0 when it does not write).
struct ContactMotion {
  double slide = 0.0;
  double turn = 0.0;
};
inline ContactMotion contactMotion(const SpringMotion& m, IndexPair pair, Vec2 armI, Vec2 armJ,
                                   Vec2 t) {
  if (m.translation.empty()) return {};
  const Vec2 di = m.translation[pair.i] + m.rotation[pair.i] * perpendicular(armI);
  const Vec2 dj = m.translation[pair.j] + m.rotation[pair.j] * perpendicular(armJ);
  return {m.scale * dot(dj - di, t), m.scale * (m.rotation[pair.i] - m.rotation[pair.j])};
}

/// The forces of a disk contact with spring `spring`: normal law, tangential spring, and
/// (mu_r > 0) the rolling spring.
template <class Law>
[[gnu::always_inline]] inline FrictionalForce frictionalDiskForce(
    const Law& law, const FrictionStep& f, IndexPair pair, Vec2 n, double overlap,
    ContactSpring spring, const ParticleStore& p) {
  const Vec2 t = perpendicular(n);
  const double ri = p.radius[pair.i], rj = p.radius[pair.j];
  const Vec2 dv = p.velocity[pair.j] - p.velocity[pair.i];
  const double vt = dot(dv, t) - (p.angularVelocity[pair.i] * ri + p.angularVelocity[pair.j] * rj);
  FrictionalForce out;
  out.normal = law.evaluate(overlap, dot(dv, n));
  out.stiffness = law.elasticStiffness(overlap);
  const ContactMotion m = contactMotion(f.motion, pair, ri * n, -rj * n, t);
  out.tangent =
      f.friction.tangential(spring.tangential, m.slide, vt, out.stiffness, out.normal.magnitude);
  if (f.friction.rollingCoefficient > 0.0) {
    out.rolling = f.friction.rolling(spring.rolling, m.turn, out.stiffness, ri * rj / (ri + rj),
                                     out.normal.magnitude);
  }
  return out;
}

/// The forces of a polygon contact: the area law along the normal, the tangential spring along
/// the chord, at the overlap's centroid.
inline FrictionalForce frictionalPolygonForce(const AreaLaw& law, const FrictionStep& f,
                                              IndexPair pair, const PolygonContactGeometry& g,
                                              ContactSpring spring, const ParticleStore& p) {
  const Vec2 c = g.overlap.centroid;
  const Vec2 t = perpendicular(g.normal);
  const Vec2 armI = c - p.position[pair.i], armJ = c - p.position[pair.j];
  const Vec2 vi = p.velocity[pair.i] + p.angularVelocity[pair.i] * perpendicular(armI);
  const Vec2 vj = p.velocity[pair.j] + p.angularVelocity[pair.j] * perpendicular(armJ);
  FrictionalForce out;
  out.normal = law.evaluate(g.overlap.area, g.chordLength, g.scale, dot(vj - vi, g.normal));
  out.stiffness = law.params().modulus / g.scale * g.chordLength;
  const ContactMotion m = contactMotion(f.motion, pair, armI, armJ, t);
  out.tangent = f.friction.tangential(spring.tangential, m.slide, dot(vj - vi, t), out.stiffness,
                                      out.normal.magnitude);
  return out;
}

/// Adds a contact's forces at point c to both particles.
inline void applyContactForce(const FrictionalForce& f, IndexPair pair, Vec2 c, Vec2 n,
                              ParticleStore& p) {
  const Vec2 force = f.normal.magnitude * n + f.tangent.force * perpendicular(n);
  p.force[pair.i] -= force;
  p.force[pair.j] += force;
  p.torque[pair.i] += -cross(c - p.position[pair.i], force) + f.rolling.force;
  p.torque[pair.j] += cross(c - p.position[pair.j], force) - f.rolling.force;
}

/// The springs after an evaluation: what the forces left, or nothing for an open contact.
inline void storeSprings(const FrictionStep& f, std::size_t k, const FrictionalForce* force) {
  if (f.store.empty()) return;
  f.store[k] = force == nullptr ? ContactSpring{}
                                : ContactSpring{force->tangent.spring, force->rolling.spring};
}

/// Pairs [first, last) of the whole list `pairs` with a disk law and friction.
template <class Law>
void scatterFrictionalForcesWith(const Law& law, const FrictionStep& f,
                                 std::span<const IndexPair> pairs, std::size_t first,
                                 std::size_t last, ParticleStore& p) {
  for (std::size_t k = first; k < last; ++k) {
    const IndexPair pair = pairs[k];
    const Vec2 d = p.position[pair.j] - p.position[pair.i];
    const double reach = p.radius[pair.i] + p.radius[pair.j];
    const double dist2 = lengthSquared(d);
    if (dist2 >= reach * reach) {
      storeSprings(f, k, nullptr);
      continue;
    }
    const double dist = std::sqrt(dist2);
    const Vec2 n = (1.0 / dist) * d;
    const double overlap = reach - dist;
    const FrictionalForce force = frictionalDiskForce(law, f, pair, n, overlap, f.springs[k], p);
    applyContactForce(force, pair, p.position[pair.i] + (p.radius[pair.i] - 0.5 * overlap) * n, n,
                      p);
    storeSprings(f, k, &force);
  }
}

/// Pairs [first, last) of polygons with the area law and friction.
inline void scatterFrictionalForcesWith(const AreaLaw& law, const FrictionStep& f,
                                        std::span<const IndexPair> pairs, std::size_t first,
                                        std::size_t last, const PlacedPolygons& placed,
                                        ParticleStore& p) {
  for (std::size_t k = first; k < last; ++k) {
    const IndexPair pair = pairs[k];
    const std::optional<PolygonContactGeometry> g = polygonContact(pair, p, placed);
    if (!g) {
      storeSprings(f, k, nullptr);
      continue;
    }
    const FrictionalForce force = frictionalPolygonForce(law, f, pair, *g, f.springs[k], p);
    applyContactForce(force, pair, g->overlap.centroid, g->normal, p);
    storeSprings(f, k, &force);
  }
}

}  // namespace granpile
