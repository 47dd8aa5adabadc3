// The overlap of two convex polygons: hand-worked cases, an independent computation for random
// pairs, the transport theorem behind the chord, and the delta^2 law of a corner in a side.

#include "granpile/shape/polygon_overlap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "granpile/shape/convex_polygon.hpp"

namespace granpile {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Vec2> placed(const ConvexPolygon& p, Vec2 at, double angle) {
  std::vector<Vec2> v(p.size());
  p.place(at, angle, v);
  return v;
}

std::vector<Vec2> rectangle(double x0, double z0, double x1, double z1) {
  return {{x0, z0}, {x1, z0}, {x1, z1}, {x0, z1}};
}

void expectNear(Vec2 actual, Vec2 expected, double tol, const char* what) {
  EXPECT_NEAR(actual.x, expected.x, tol) << what;
  EXPECT_NEAR(actual.z, expected.z, tol) << what;
}

TEST(PolygonOverlap, TwoSquaresByHand) {
  // [0,1]^2 and [0.7,1.7]x[0.2,1.2] share [0.7,1]x[0.2,1]; b's boundary inside a runs from the
  // crossing (0.7, 1) down and right to the crossing (1, 0.2).
  const PolygonIntersection r =
      intersectPolygons(rectangle(0, 0, 1, 1), rectangle(0.7, 0.2, 1.7, 1.2));
  EXPECT_NEAR(r.overlap.area, 0.3 * 0.8, 1e-15);
  expectNear(r.overlap.centroid, {0.85, 0.6}, 1e-15, "centroid");
  expectNear(r.overlap.chord, {0.3, -0.8}, 1e-15, "chord");
  ASSERT_EQ(r.crossings.size(), 2u);
  const bool order = r.crossings[0].x < r.crossings[1].x;
  expectNear(r.crossings[order ? 0 : 1], {0.7, 1.0}, 1e-15, "crossing 1");
  expectNear(r.crossings[order ? 1 : 0], {1.0, 0.2}, 1e-15, "crossing 2");
  EXPECT_EQ(r.vertices.size(), 4u);
  // Side by side with collinear top and bottom sides: the normal is horizontal.
  const PolygonOverlap flat = overlapPolygons(rectangle(0, 0, 1, 1), rectangle(0.9, 0, 1.9, 1));
  EXPECT_NEAR(flat.area, 0.1, 1e-15);
  expectNear(flat.normal(), {1.0, 0.0}, 1e-15, "collinear sides");
}

TEST(PolygonOverlap, TwoHexagonsByHand) {
  const double radius = 1.0;
  const double delta = 0.05;
  // Corner to corner (vertices on the x axis): a rhombus with diagonals delta and
  // delta tan 60, around the midpoint.
  const ConvexPolygon corner = ConvexPolygon::regular(6, 2 * radius, PolygonSize::Circumscribed, 0);
  const double d = 2 * radius - delta;
  PolygonIntersection r = intersectPolygons(placed(corner, {0, 0}, 0), placed(corner, {d, 0}, 0));
  EXPECT_NEAR(r.overlap.area, 0.5 * delta * delta * std::tan(kPi / 3), 1e-15);
  expectNear(r.overlap.centroid, {0.5 * d, 0}, 1e-15, "corner centroid");
  expectNear(r.overlap.normal(), {1, 0}, 1e-14, "corner normal");
  EXPECT_NEAR(length(r.overlap.chord), delta * std::tan(kPi / 3), 1e-14);
  ASSERT_EQ(r.crossings.size(), 2u);
  EXPECT_NEAR(r.crossings[0].x, 0.5 * d, 1e-15);
  EXPECT_NEAR(std::abs(r.crossings[0].z), 0.5 * delta * std::tan(kPi / 3), 1e-15);

  // Side to side (turned by 30 degrees): a rectangle delta x R with a tent of height
  // (delta/2) tan 30 on its top and bottom sides.
  const double inradius = radius * std::cos(kPi / 6);
  const double ds = 2 * inradius - delta;
  r = intersectPolygons(placed(corner, {0, 0}, kPi / 6), placed(corner, {ds, 0}, kPi / 6));
  EXPECT_NEAR(r.overlap.area, delta * radius + 0.5 * delta * delta * std::tan(kPi / 6), 1e-15);
  expectNear(r.overlap.centroid, {0.5 * ds, 0}, 1e-15, "side centroid");
  expectNear(r.overlap.normal(), {1, 0}, 1e-14, "side normal");
  ASSERT_EQ(r.crossings.size(), 2u);
  EXPECT_NEAR(std::abs(r.crossings[0].z), 0.5 * radius + 0.5 * delta * std::tan(kPi / 6), 1e-15);
}

TEST(PolygonOverlap, TwelveGonCornerInAFlatSideByHand) {
  // A corner of a 12-gon (interior angle 150 degrees: its sides rise 15 degrees from the wall)
  // pressed delta into a wall: a triangle of depth delta and half-width delta cot 15, whose
  // centroid lies delta/3 inside the wall, below the corner.
  const double radius = 0.75e-3;
  const double delta = 1e-2 * radius;
  const ConvexPolygon gon = ConvexPolygon::regular(12, 2 * radius, PolygonSize::Circumscribed, 0);
  const std::vector<Vec2> a = placed(gon, {0.3e-3, radius - delta}, -kPi / 2);  // corner down
  const double area = delta * delta / std::tan(kPi / 12);
  const auto check = [&](const std::vector<Vec2>& wall, const char* what) {
    const PolygonIntersection r = intersectPolygons(wall, a);
    EXPECT_NEAR(r.overlap.area, area, 1e-12 * area) << what;
    expectNear(r.overlap.centroid, {0.3e-3, -delta / 3}, 1e-16, what);
    expectNear(r.overlap.normal(), {0, 1}, 1e-12, what);  // from the wall up into the 12-gon
    EXPECT_EQ(r.crossings.size(), 2u) << what;
  };
  check(rectangle(-1e-2, -1e-2, 1e-2, 0), "square wall");
  // The wall as a side of a second 12-gon: turned by 15 degrees, its top side is flat at z = 0.
  const double inradius = radius * std::cos(kPi / 12);
  check(placed(gon, {0.3e-3, -inradius}, kPi / 12), "12-gon side");
}

// An independent computation of the intersection: the convex hull of a's vertices inside b,
// b's inside a, and every crossing of two sides, measured by the shoelace formula.
PolygonOverlap referenceOverlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  const auto inside = [](Vec2 p, const std::vector<Vec2>& poly) {
    for (std::size_t k = 0; k < poly.size(); ++k) {
      if (cross(poly[(k + 1) % poly.size()] - poly[k], p - poly[k]) < 0) return false;
    }
    return true;
  };
  std::vector<Vec2> points;
  for (const Vec2 p : a) {
    if (inside(p, b)) points.push_back(p);
  }
  for (const Vec2 p : b) {
    if (inside(p, a)) points.push_back(p);
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec2 p = a[i], r = a[(i + 1) % a.size()] - p;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec2 q = b[j], s = b[(j + 1) % b.size()] - q;
      const double denom = cross(r, s);
      if (denom == 0) continue;
      const double t = cross(q - p, s) / denom, u = cross(q - p, r) / denom;
      if (t >= 0 && t <= 1 && u >= 0 && u <= 1) points.push_back(p + t * r);
    }
  }
  PolygonOverlap out;
  if (points.size() < 3) return out;
  Vec2 mean;
  for (const Vec2 p : points) mean += (1.0 / static_cast<double>(points.size())) * p;
  std::sort(points.begin(), points.end(), [&](Vec2 l, Vec2 r) {
    return std::atan2(l.z - mean.z, l.x - mean.x) < std::atan2(r.z - mean.z, r.x - mean.x);
  });
  // Fan of triangles from the mean point.
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec2 p = points[k] - mean, q = points[(k + 1) % points.size()] - mean;
    const double tri = 0.5 * cross(p, q);
    out.area += tri;
    out.centroid += (tri / 3.0) * (p + q);
  }
  out.centroid = mean + (1.0 / out.area) * out.centroid;
  return out;
}

std::vector<Vec2> convexHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(),
            [](Vec2 l, Vec2 r) { return l.x < r.x || (l.x == r.x && l.z < r.z); });
  std::vector<Vec2> hull;
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t start = hull.size();
    for (const Vec2 q : p) {
      while (hull.size() >= start + 2 &&
             cross(hull.back() - hull[hull.size() - 2], q - hull[hull.size() - 2]) <= 0) {
        hull.pop_back();
      }
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(p.begin(), p.end());
  }
  return hull;
}

TEST(PolygonOverlap, RandomPairsAgreeWithAnIndependentComputation) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int overlapping = 0;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<ConvexPolygon> shapes;
    for (int k = 0; k < 2; ++k) {
      std::vector<Vec2> cloud(3 + trial % 20);
      for (Vec2& q : cloud) q = {unit(rng) * 1e-3, unit(rng) * 0.6e-3};
      shapes.push_back(ConvexPolygon::fromVertices(convexHull(cloud)));
    }
    const Vec2 offset{unit(rng) * 1.2e-3, unit(rng) * 1.2e-3};
    const std::vector<Vec2> a = placed(shapes[0], {0.2, -0.1}, unit(rng) * kPi);
    const std::vector<Vec2> b = placed(shapes[1], Vec2{0.2, -0.1} + offset, unit(rng) * kPi);
    const PolygonOverlap got = overlapPolygons(a, b);
    const PolygonOverlap want = referenceOverlap(a, b);
    if (want.area < 1e-12) {
      EXPECT_LT(got.area, 1e-12) << trial;
      continue;
    }
    ++overlapping;
    EXPECT_NEAR(got.area, want.area, 1e-9 * want.area) << trial;
    const double size = std::sqrt(want.area);
    EXPECT_NEAR(got.centroid.x, want.centroid.x, 1e-9 * size) << trial;
    EXPECT_NEAR(got.centroid.z, want.centroid.z, 1e-9 * size) << trial;
    // Seen from b, the same region with the opposite chord: the normals are opposite. The
    // chord is a difference of coordinates: its round-off scales with the polygons' size.
    const PolygonOverlap back = overlapPolygons(b, a);
    EXPECT_NEAR(back.area, got.area, 1e-12 * got.area) << trial;
    EXPECT_NEAR(back.chord.x, -got.chord.x, 1e-12 * 1e-3) << trial;
    EXPECT_NEAR(back.chord.z, -got.chord.z, 1e-12 * 1e-3) << trial;
  }
  EXPECT_GT(overlapping, 200);
}

TEST(PolygonOverlap, ChordIsMinusTheAreaGradientForTranslationsOfB) {
  // Transport theorem: dA/du_b = -|chord| n = -perpendicular(chord), for every overlap.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const ConvexPolygon gon = ConvexPolygon::regular(12, 1.0, PolygonSize::Circumscribed, 0.0);
  const ConvexPolygon tri = ConvexPolygon::regular(3, 1.3, PolygonSize::Circumscribed, 0.0);
  int overlapping = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const double a0 = unit(rng) * kPi, a1 = unit(rng) * kPi;
    const Vec2 at{0.7 * unit(rng), 0.7 * unit(rng)};
    const auto area = [&](Vec2 shift) {
      return overlapPolygons(placed(gon, {0, 0}, a0), placed(tri, at + shift, a1)).area;
    };
    const PolygonOverlap o = overlapPolygons(placed(gon, {0, 0}, a0), placed(tri, at, a1));
    if (o.area == 0.0) continue;
    ++overlapping;
    const double h = 1e-7;
    const Vec2 gradient{(area({h, 0}) - area({-h, 0})) / (2 * h),
                        (area({0, h}) - area({0, -h})) / (2 * h)};
    expectNear(gradient, -1.0 * perpendicular(o.chord), 1e-7, "gradient");
  }
  EXPECT_GT(overlapping, 10);
}

TEST(PolygonOverlap, CornerPressedIntoASideGivesAnAreaGrowingAsDeltaSquared) {
  const double radius = 0.75e-3;
  const ConvexPolygon gon = ConvexPolygon::regular(12, 2 * radius, PolygonSize::Circumscribed, 0);
  const std::vector<Vec2> wall = placed(gon, {0, -radius * std::cos(kPi / 12)}, kPi / 12);
  // Least-squares slope of log A against log delta over two decades.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (double delta = 1e-7; delta < 1.1e-5; delta *= 1.5) {
    const double x = std::log(delta);
    const double y =
        std::log(overlapPolygons(wall, placed(gon, {0, radius - delta}, -kPi / 2)).area);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_NEAR(slope, 2.0, 1e-6);
}

TEST(PolygonOverlap, SeparatedOrTouchingPolygonsShareNothing) {
  EXPECT_EQ(overlapPolygons(rectangle(0, 0, 1, 1), rectangle(2, 0, 3, 1)).area, 0.0);
  EXPECT_EQ(overlapPolygons(rectangle(0, 0, 1, 1), rectangle(1, 0, 2, 1)).area, 0.0);
  EXPECT_EQ(overlapPolygons(rectangle(0, 0, 1, 1), rectangle(1, 1, 2, 2)).area, 0.0);
  // One inside the other: the whole inner polygon, with no chord (no boundary crossing).
  const PolygonOverlap inner = overlapPolygons(rectangle(0, 0, 4, 4), rectangle(1, 1, 2, 3));
  EXPECT_NEAR(inner.area, 2.0, 1e-15);
  EXPECT_EQ(inner.normal(), Vec2{});
}

}  // namespace
}  // namespace granpile
