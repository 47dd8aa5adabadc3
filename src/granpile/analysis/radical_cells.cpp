#include "granpile/analysis/radical_cells.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <utility>

namespace granpile {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase =
    CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel,
                                                CGAL::Regular_triangulation_vertex_base_2<Kernel>>;
using FaceBase = CGAL::Regular_triangulation_face_base_2<Kernel>;
using Regular =
    CGAL::Regular_triangulation_2<Kernel,
                                  CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>>;

// A convex polygon, relative to its grain's centre, cut to the half-plane a . y <= b
// (Sutherland-Hodgman for one edge).
std::vector<Vec2> cut(const std::vector<Vec2>& polygon, Vec2 a, double b) {
  std::vector<Vec2> kept;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 p = polygon[k];
    const Vec2 q = polygon[(k + 1) % polygon.size()];
    const double sp = dot(a, p) - b;
    const double sq = dot(a, q) - b;
    if (sp <= 0.0) kept.push_back(p);
    if ((sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0))
      kept.push_back(p + (sp / (sp - sq)) * (q - p));
  }
  return kept;
}

double area(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 p = polygon[k];
    const Vec2 q = polygon[(k + 1) % polygon.size()];
    twice += p.x * q.z - p.z * q.x;
  }
  return 0.5 * twice;
}

std::vector<Vec2> square(double halfWidth) {
  return {{-halfWidth, -halfWidth},
          {halfWidth, -halfWidth},
          {halfWidth, halfWidth},
          {-halfWidth, halfWidth}};
}

// Grain i's square cut by the radical line of each grain j that `forEachNeighbour(fn)` calls
// fn(j) with: |y|^2 - r_i^2 <= |y - d|^2 - r_j^2 for y = x - c_i, d = c_j - c_i.
template <class ForEachNeighbour>
double cellArea(const ParticleStore& p, std::size_t i, ForEachNeighbour&& forEachNeighbour) {
  std::vector<Vec2> cell = square(2.0 * p.radius[i]);
  forEachNeighbour([&](std::size_t j) {
    const Vec2 d = p.position[j] - p.position[i];
    cell = cut(cell, 2.0 * d,
               lengthSquared(d) + p.radius[i] * p.radius[i] - p.radius[j] * p.radius[j]);
  });
  return area(cell);
}

}  // namespace

std::vector<double> radicalCellAreas(const ParticleStore& p) {
  std::vector<std::pair<Kernel::Weighted_point_2, std::size_t>> sites;
  sites.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    sites.emplace_back(Kernel::Weighted_point_2(Kernel::Point_2(p.position[i].x, p.position[i].z),
                                                p.radius[i] * p.radius[i]),
                       i);
  }
  const Regular diagram(sites.begin(), sites.end());
  std::vector<double> areas(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) areas[i] = area(square(2.0 * p.radius[i]));
  if (diagram.dimension() < 2) {  // all centres on one line: every grain is a neighbour
    for (std::size_t i = 0; i < p.size(); ++i) {
      areas[i] = cellArea(p, i, [&](auto&& fn) {
        for (std::size_t j = 0; j < p.size(); ++j) {
          if (j != i) fn(j);
        }
      });
    }
    return areas;
  }
  for (auto v = diagram.finite_vertices_begin(); v != diagram.finite_vertices_end(); ++v) {
    areas[v->info()] = cellArea(p, v->info(), [&](auto&& fn) {
      auto neighbour = diagram.incident_vertices(v);
      const auto first = neighbour;
      do {
        if (!diagram.is_infinite(neighbour)) fn(neighbour->info());
      } while (++neighbour != first);
    });
  }
  return areas;
}

}  // namespace granpile
