#include "granpile/contact/pair_forces.hpp"

#include <algorithm>
#include <type_traits>

#include "granpile/contact/frictional_pairs.hpp"
#include "granpile/core/parallel.hpp"

namespace granpile {

void placePolygons(const ParticleStore& p, PlacedPolygons& out) {
  out.stride = 0;
  for (const ConvexPolygon& s : p.shapes) out.stride = std::max(out.stride, s.size());
  out.vertices.resize(p.size() * out.stride);
  parallelFor(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i) {
    const auto n = static_cast<std::size_t>(i);
    p.polygonOf(n).place(p.position[n], p.angle[n],
                         std::span(out.vertices.data() + n * out.stride, out.stride));
  });
}

void computeForces(const ContactLaw& law, std::span<const IndexPair> pairs,
                   const PairBlocks& blocks, double gravity, ParticleStore& p,
                   const FrictionStep* friction) {
  parallelFor(static_cast<std::ptrdiff_t>(p.size()), [&](std::ptrdiff_t i) {
    p.force[i] = {0.0, -p.mass[i] * gravity};
  });
  // The polygons' placed vertices: one buffer per calling thread, reused step after step.
  // The worker threads must see the caller's buffer: a thread_local named inside the parallel
  // lambda would be each worker's own (empty) one, so they get this reference instead.
  thread_local PlacedPolygons callersBuffer;
  PlacedPolygons& placed = callersBuffer;
  if (actsOnPolygons(law) || friction != nullptr) std::fill(p.torque.begin(), p.torque.end(), 0.0);
  if (actsOnPolygons(law)) placePolygons(p, placed);
  std::visit(
      [&](const auto& l) {
        constexpr bool kPolygons = std::is_same_v<std::decay_t<decltype(l)>, AreaLaw>;
        // Pairs [first, last) of the list.
        const auto scatter = [&](std::size_t first, std::size_t last) {
          if (friction != nullptr) {
            if constexpr (kPolygons) {
              scatterFrictionalForcesWith(l, *friction, pairs, first, last, placed, p);
            } else {
              scatterFrictionalForcesWith(l, *friction, pairs, first, last, p);
            }
          } else if constexpr (kPolygons) {
            scatterForcesWith(l, pairs.subspan(first, last - first), placed, p);
          } else {
            scatterForcesWith(l, pairs.subspan(first, last - first), p);
          }
        };
        if (static_cast<std::ptrdiff_t>(pairs.size()) <= kMinParallelLoop) {
          scatter(0, pairs.size());  // the same order as the blocks, one after another
          return;
        }
        for (std::size_t parity = 0; parity < 2; ++parity) {
          const auto half = static_cast<std::ptrdiff_t>((blocks.count() + 1 - parity) / 2);
          parallelFor(
              half,
              [&](std::ptrdiff_t b) {
                const std::size_t block = 2 * static_cast<std::size_t>(b) + parity;
                scatter(blocks.start[block], blocks.start[block + 1]);
              },
              static_cast<std::ptrdiff_t>(pairs.size()));
        }
      },
      law);
}

namespace {

// Calls fn(contact, energy) for every closed contact of `law`, with the force at the current
// velocities; `friction` is only read.
template <class Fn>
void forEachContact(const ContactLaw& law, std::span<const IndexPair> pairs, const ParticleStore& p,
                    const FrictionStep* friction, Fn&& fn) {
  // The friction forces from the springs as they are: nothing moves them, nothing is stored.
  const std::optional<FrictionStep> reading =
      friction == nullptr ? std::nullopt
                          : std::optional<FrictionStep>(
                                FrictionStep{friction->friction, friction->springs, {}, {}});
  const auto withFriction = [&](Contact c, double energy, std::size_t k, auto&& evaluate) {
    if (reading) {
      const FrictionalForce f = evaluate(reading->springs[k]);
      c.tangentialForce = f.tangent.force;
      c.rollingTorque = f.rolling.force;
      c.slip = f.tangent.slip;
      energy += f.tangent.energy + f.rolling.energy;
    }
    fn(c, energy);
  };
  std::visit(
      [&](const auto& l) {
        if constexpr (std::is_same_v<std::decay_t<decltype(l)>, AreaLaw>) {
          PlacedPolygons placed;
          placePolygons(p, placed);
          for (std::size_t k = 0; k < pairs.size(); ++k) {
            const IndexPair pair = pairs[k];
            const std::optional<PolygonContactGeometry> g = polygonContact(pair, p, placed);
            if (!g) continue;
            const NormalForce f = l.evaluate(g->overlap.area, g->chordLength, g->scale,
                                             contactNormalVelocity(p, pair, *g));
            withFriction(Contact{pair.i, pair.j, g->overlap.centroid, g->normal, g->depth(),
                                 f.magnitude, g->overlap.area},
                         f.energy, k, [&](ContactSpring s) {
                           return frictionalPolygonForce(l, *reading, pair, *g, s, p);
                         });
          }
        } else {
          forEachOverlap(pairs, p, [&](IndexPair pair, Vec2 n, double overlap, std::size_t k) {
            const double vn = dot(p.velocity[pair.j] - p.velocity[pair.i], n);
            const Vec2 point = p.position[pair.i] + (p.radius[pair.i] - 0.5 * overlap) * n;
            const NormalForce f = l.evaluate(overlap, vn);
            withFriction(Contact{pair.i, pair.j, point, n, overlap, f.magnitude, 0.0}, f.energy, k,
                         [&](ContactSpring s) {
                           return frictionalDiskForce(l, *reading, pair, n, overlap, s, p);
                         });
          });
        }
      },
      law);
}

}  // namespace

ContactMeasures measureContacts(const ContactLaw& law, std::span<const IndexPair> pairs,
                                const ParticleStore& p, const FrictionStep* friction) {
  ContactMeasures m;
  forEachContact(law, pairs, p, friction, [&](const Contact& c, double energy) {
    m.energy += energy;
    const double ratio = c.overlap / (2.0 * std::min(p.radius[c.i], p.radius[c.j]));
    if (ratio > m.maxOverlapRatio) {
      m.maxOverlapRatio = ratio;
      m.maxOverlapPair = {c.i, c.j};
    }
  });
  return m;
}

std::vector<Contact> closedContacts(const ContactLaw& law, std::span<const IndexPair> pairs,
                                    const ParticleStore& p, const FrictionStep* friction) {
  std::vector<Contact> out;
  forEachContact(law, pairs, p, friction, [&](const Contact& c, double) { out.push_back(c); });
  return out;
}

}  // namespace granpile
