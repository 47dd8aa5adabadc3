#include "granpile/scenario/file_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numbers>
#include <utility>

#include "granpile/core/errors.hpp"

namespace granpile {
namespace {

// The grains ordered by id, which must be 0..N-1, each once.
std::vector<GrainRecord> byId(std::vector<GrainRecord> grains, const std::string& file) {
  const long n = static_cast<long>(grains.size());
  std::vector<long> lineOf(grains.size(), 0);
  for (const GrainRecord& g : grains) {
    if (g.id < 0 || g.id >= n) {
      throw InputError(fmt::format("{}:{}: id {} is not among 0 to {}, the ids of its {} grains",
                                   file, g.line, g.id, n - 1, n));
    }
    long& first = lineOf[static_cast<std::size_t>(g.id)];
    if (first != 0) {
      throw InputError(
          fmt::format("{}:{}: id {} again (first at line {})", file, g.line, g.id, first));
    }
    first = g.line;
  }
  std::sort(grains.begin(), grains.end(),
            [](const GrainRecord& a, const GrainRecord& b) { return a.id < b.id; });
  return grains;
}

void checkShape(const GrainRecord& g, const GrainsFileSpec& spec, const std::string& file) {
  if (!(g.diameter > 0.0)) {
    throw InputError(
        fmt::format("{}:{}: diameter d = {} m is not positive", file, g.line, g.diameter));
  }
  if (spec.polygonSize &&
      (g.sides < 3 || g.sides > static_cast<int>(ConvexPolygon::kMaxVertices))) {
    throw InputError(
        fmt::format("{}:{}: sides = {}: a polygon grain needs 3 to {} (pile.shape = "
                    "\"polygon\")",
                    file, g.line, g.sides, ConvexPolygon::kMaxVertices));
  }
  if (!spec.polygonSize && g.sides != 0) {
    throw InputError(
        fmt::format("{}:{}: sides = {} on a disk pile (pile.shape = \"disk\"; "
                    "leave sides out or 0)",
                    file, g.line, g.sides));
  }
}

// Fixed grains never move apart: two that overlap would press on each other for ever, with no
// force between them (the neighbour list leaves fixed pairs out).
void checkFixedApart(const std::vector<GrainRecord>& grains, const ParticleStore& p,
                     const std::string& file) {
  std::vector<std::size_t> fixed;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isFixed(i)) fixed.push_back(i);
  }
  std::sort(fixed.begin(), fixed.end(),
            [&](std::size_t a, std::size_t b) { return p.position[a].x < p.position[b].x; });
  double widest = 0.0;
  for (const std::size_t i : fixed) widest = std::max(widest, p.radius[i]);
  for (std::size_t a = 0; a < fixed.size(); ++a) {
    const std::size_t i = fixed[a];
    for (std::size_t b = a + 1; b < fixed.size(); ++b) {
      const std::size_t j = fixed[b];
      if (p.position[j].x - p.position[i].x >= p.radius[i] + widest) break;
      const double reach = p.radius[i] + p.radius[j];
      if (lengthSquared(p.position[j] - p.position[i]) < reach * reach) {
        throw InputError(fmt::format(
            "{}:{}: fixed grain {} overlaps fixed grain {} (line {}); fixed grains must not "
            "overlap each other",
            file, grains[j].line, j, i, grains[i].line));
      }
    }
  }
}

}  // namespace

ParticleStore buildFromGrainsFile(const GrainsFileSpec& spec) {
  const std::string file = spec.file.string();
  const std::vector<GrainRecord> grains = byId(readGrainsCsv(spec.file), file);
  ParticleStore p;
  p.reserve(grains.size());
  std::map<std::pair<int, double>, std::size_t> shapeOf;  // one shape per sides and diameter
  for (const GrainRecord& g : grains) {
    checkShape(g, spec, file);
    if (g.fixed && (g.vx != 0.0 || g.vz != 0.0 || g.omega != 0.0)) {
      throw InputError(
          fmt::format("{}:{}: fixed grain {} has a velocity or spin; fixed grains "
                      "do not move",
                      file, g.line, g.id));
    }
    const std::int32_t layer = g.fixed ? 0 : 1;
    const auto site = static_cast<std::int32_t>(g.id);
    if (spec.polygonSize) {
      auto [it, added] = shapeOf.try_emplace({g.sides, g.diameter}, p.shapes.size());
      if (added) {
        p.shapes.push_back(ConvexPolygon::regular(g.sides, g.diameter, *spec.polygonSize, 0.0));
      }
      const auto shape = static_cast<std::uint32_t>(it->second);
      const double mass = spec.density * p.shapes.back().area() * spec.thickness;
      p.addPolygon({g.x, g.z}, g.angle, shape, mass, g.fixed, layer, site);
    } else {
      const double mass =
          spec.density * std::numbers::pi / 4.0 * g.diameter * g.diameter * spec.thickness;
      p.add({g.x, g.z}, 0.5 * g.diameter, mass, g.fixed, layer, site);
      p.angle.back() = g.angle;
    }
    p.velocity.back() = {g.vx, g.vz};
    p.angularVelocity.back() = g.omega;
  }
  checkFixedApart(grains, p, file);
  return p;
}

}  // namespace granpile
