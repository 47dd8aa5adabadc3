#include "granpile/scenario/pile_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "granpile/core/errors.hpp"

namespace granpile {

int pileLayerCount(int bottomCount) {
  return (bottomCount - 1) / 3 + 1;
}

std::int64_t pileParticleCount(int bottomCount) {
  const std::int64_t h = pileLayerCount(bottomCount);
  // H (L - 3(H-1)/2), written so that it stays in integers.
  return h * (2 * static_cast<std::int64_t>(bottomCount) - 3 * (h - 1)) / 2;
}

ConvexPolygon pileGrainShape(const PolygonGrain& grain, double diameter) {
  return ConvexPolygon::regular(grain.sides, diameter, grain.size, 0.0);
}

double grainMass(const Pile30Spec& spec) {
  const double area = spec.polygon ? pileGrainShape(*spec.polygon, spec.diameter).area()
                                   : std::numbers::pi * 0.25 * spec.diameter * spec.diameter;
  return spec.density * area * spec.thickness;
}

namespace {

// Two of the pile's polygons, the second displaced by `offset`.
PolygonOverlap pairOverlap(const ConvexPolygon& shape, double angle, Vec2 offset) {
  std::array<Vec2, ConvexPolygon::kMaxVertices> a;
  std::array<Vec2, ConvexPolygon::kMaxVertices> b;
  shape.place({}, angle, a);
  shape.place(offset, angle, b);
  return overlapPolygons(std::span(a.data(), shape.size()), std::span(b.data(), shape.size()));
}

// Smallest t in [0, hi] with no overlap at offset t u, by bisection: for convex bodies the
// overlap shrinks monotonically as they move apart along a ray.
double touchingDistance(const ConvexPolygon& shape, double angle, Vec2 u, Vec2 base, double hi) {
  double lo = 0.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (pairOverlap(shape, angle, base + mid * u).area > 0.0 ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

PolygonOverlap latticeOverlap(const PolygonGrain& grain, double diameter, Vec2 direction,
                              double depth) {
  const ConvexPolygon shape = pileGrainShape(grain, diameter);
  const double touch =
      touchingDistance(shape, grain.angle, direction, {}, 2.0 * shape.circumradius());
  return pairOverlap(shape, grain.angle, (touch - depth) * direction);
}

namespace {

double rowX(int k, int count, double spacing) {
  return (k - 0.5 * (count - 1)) * spacing;
}

// Lowest height of layer 1 above the bottom row at which no grain of layer 1 overlaps one of
// layer 0: for each pair closer than their bounding diameter horizontally, the height that
// makes them touch (closed form for disks, bisection for polygons).
double firstLayerHeight(const Pile30Spec& spec, const std::optional<ConvexPolygon>& shape) {
  const int l1 = spec.bottomCount - 3;
  const double d = shape ? 2.0 * shape->circumradius() : spec.diameter;
  double height = 0.0;
  for (int k = 0; k < l1; ++k) {
    const double x = rowX(k, l1, spec.diameter);
    const double nearest = std::round(x / spec.bottomSpacing + 0.5 * (spec.bottomCount - 1));
    for (double b = nearest - 2; b <= nearest + 2; ++b) {
      if (b < 0 || b >= spec.bottomCount) continue;
      const double dx = x - rowX(static_cast<int>(b), spec.bottomCount, spec.bottomSpacing);
      if (std::abs(dx) >= d) continue;
      height =
          std::max(height, shape ? touchingDistance(*shape, spec.polygon->angle, {0, 1}, {dx, 0}, d)
                                 : std::sqrt(d * d - dx * dx));
    }
  }
  return height;
}

}  // namespace

void checkPolygonLattice(const Pile30Spec& spec) {
  if (!spec.polygon) return;
  const ConvexPolygon shape = pileGrainShape(*spec.polygon, spec.diameter);
  const double d = spec.diameter;
  const double rise = d * std::sqrt(3.0) / 2.0;
  const struct {
    Vec2 offset;
    const char* what;
  } neighbours[] = {{{d, 0}, "in a layer"},
                    {{0.5 * d, rise}, "in the next layer"},
                    {{-0.5 * d, rise}, "in the next layer"},
                    {{spec.bottomSpacing, 0}, "in the fixed row"}};
  for (const auto& n : neighbours) {
    const PolygonOverlap o = pairOverlap(shape, spec.polygon->angle, n.offset);
    // Depth 2A/chord; polygons that touch exactly overlap by round-off only.
    const double chord = length(o.chord);
    if (o.area > 0.0 && !(chord > 0.0 && 2.0 * o.area / chord < 1e-9 * d)) {
      throw InputError(fmt::format(
          "{}-gons of {} diameter d0 = {} m turned by {:.6g} degrees overlap their "
          "neighbours {} (area {:.3g} m^2); choose pile.polygon_size = \"circumscribed\" or a "
          "pile.angle at which they touch at most",
          spec.polygon->sides,
          spec.polygon->size == PolygonSize::Inscribed ? "inscribed" : "circumscribed", d,
          spec.polygon->angle * 180.0 / std::numbers::pi, n.what, o.area));
    }
  }
}

ParticleStore buildPile30(const Pile30Spec& spec) {
  GRANPILE_ASSERT(spec.bottomCount >= 4, "a pile needs L >= 4");
  const int layers = pileLayerCount(spec.bottomCount);
  const double radius = 0.5 * spec.diameter;
  const double mass = grainMass(spec);
  const double rise = spec.diameter * std::sqrt(3.0) / 2.0;
  std::optional<ConvexPolygon> shape;
  if (spec.polygon) {
    shape = pileGrainShape(*spec.polygon, spec.diameter);
    checkPolygonLattice(spec);
  }
  const double first = firstLayerHeight(spec, shape);

  ParticleStore p;
  p.reserve(static_cast<std::size_t>(pileParticleCount(spec.bottomCount)));
  if (shape) p.shapes.push_back(*shape);
  const auto add = [&](Vec2 at, bool fixed, int layer, int site) {
    if (shape) {
      p.addPolygon(at, spec.polygon->angle, 0, mass, fixed, layer, site);
    } else {
      p.add(at, radius, mass, fixed, layer, site);
    }
  };
  for (int k = 0; k < spec.bottomCount; ++k)
    add({rowX(k, spec.bottomCount, spec.bottomSpacing), 0.0}, true, 0, k);
  for (int m = 1; m < layers; ++m) {
    const int count = spec.bottomCount - 3 * m;
    const double z = first + (m - 1) * rise;
    for (int k = 0; k < count; ++k) {
      const std::array<long, 2> site = {m, k};
      if (std::find(spec.vacancies.begin(), spec.vacancies.end(), site) != spec.vacancies.end()) {
        continue;
      }
      add({rowX(k, count, spec.diameter), z}, false, m, k);
    }
  }
  return p;
}

}  // namespace granpile
