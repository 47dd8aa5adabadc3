#include "granpile/analysis/coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "granpile/core/parallel.hpp"

namespace granpile {
namespace {

// Rows [first, last) of the grid.
struct Band {
  long first = 0, last = 0;
};

// Grid columns (or rows) [first, last).
struct ColumnRange {
  long first = 0, last = 0;
};

// The columns within [lo, hi] (x), and one more on each side: whether a point near a kernel's
// cutoff counts is for CgKernel::at to say, the same in every loop, never the range's rounding.
ColumnRange columnsNear(const CgGrid& g, double lo, double hi) {
  const auto first = static_cast<long>(std::floor((lo - g.origin.x) / g.spacing));
  const auto last = static_cast<long>(std::ceil((hi - g.origin.x) / g.spacing)) + 1;
  return {std::max(0L, first), std::min(g.nx, last)};
}

// The rows of band `b` within [lo, hi] (z), and one more on each side.
ColumnRange rowsNear(const CgGrid& g, const Band& b, double lo, double hi) {
  const auto first = static_cast<long>(std::floor((lo - g.origin.z) / g.spacing));
  const auto last = static_cast<long>(std::ceil((hi - g.origin.z) / g.spacing)) + 1;
  return {std::max(b.first, first), std::min(b.last, last)};
}

double grainArea(const ParticleStore& p, std::size_t i) {
  return p.isPolygon(i) ? p.polygonOf(i).area() : std::numbers::pi * p.radius[i] * p.radius[i];
}

// What each grain contributes: its fabric sum_c n n and, for a fixed one, the contacts' force.
struct GrainSums {
  std::vector<Tensor2> fabric;
  std::vector<Vec2> load;
};

GrainSums grainSums(const ParticleStore& p, std::span<const Contact> contacts) {
  GrainSums s{std::vector<Tensor2>(p.size()), std::vector<Vec2>(p.size())};
  for (const Contact& c : contacts) {
    const Vec2 n = c.normal;
    for (const std::uint32_t k : {c.i, c.j}) {
      s.fabric[k].xx += n.x * n.x;
      s.fabric[k].zz += n.z * n.z;
      s.fabric[k].xz += n.x * n.z;
    }
    s.load[c.j] += c.force();
    s.load[c.i] -= c.force();
  }
  return s;
}

// The grains' point terms in band b: density, packing, fabric (numerator and weights), support.
void addGrains(const ParticleStore& p, const GrainSums& sums, const CgKernel& kernel, const Band& b,
               CgFields& f, std::vector<double>& weight) {
  const CgGrid& g = f.grid;
  const double c = kernel.cutoff();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = p.position[i];
    const ColumnRange rows = rowsNear(g, b, x.z - c, x.z + c);
    const ColumnRange cols = columnsNear(g, x.x - c, x.x + c);
    for (long iz = rows.first; iz < rows.last; ++iz) {
      for (long ix = cols.first; ix < cols.last; ++ix) {
        const long k = iz * g.nx + ix;
        const double phi = kernel.at(lengthSquared(g.point(k) - x));
        if (phi == 0.0) continue;
        if (p.isFixed(i)) {
          f.support[k] -= phi * sums.load[i];
          continue;
        }
        f.density[k] += phi * p.mass[i];
        f.packing[k] += phi * grainArea(p, i);
        f.fabric[k].xx += phi * sums.fabric[i].xx;
        f.fabric[k].zz += phi * sums.fabric[i].zz;
        f.fabric[k].xz += phi * sums.fabric[i].xz;
        weight[k] += phi;
      }
    }
  }
}

// The contacts' line integrals in band b: the stress, and its divergence along each branch.
void addContacts(const ParticleStore& p, std::span<const Contact> contacts, const CgKernel& kernel,
                 const Band& b, CgFields& f) {
  const CgGrid& g = f.grid;
  const double c = kernel.cutoff();
  for (const Contact& contact : contacts) {
    const Vec2 from = p.position[contact.i], to = p.position[contact.j];
    const Vec2 branch = to - from;
    const double length = granpile::length(branch);
    if (length == 0.0) continue;
    const Vec2 u = (1.0 / length) * branch;
    const Vec2 force = contact.force();
    const ColumnRange rows = rowsNear(g, b, std::min(from.z, to.z) - c, std::max(from.z, to.z) + c);
    const ColumnRange cols = columnsNear(g, std::min(from.x, to.x) - c, std::max(from.x, to.x) + c);
    for (long iz = rows.first; iz < rows.last; ++iz) {
      for (long ix = cols.first; ix < cols.last; ++ix) {
        const long k = iz * g.nx + ix;
        const Vec2 d = g.point(k) - from;
        const double t = dot(d, u);
        const double h = std::abs(cross(u, d));
        // integral_0^1 phi ds along the branch, times its length: the kernel over [t - L, t].
        const double line = kernel.along(h, t - length, t);
        Stress2& s = f.stress[k];
        s.xx += u.x * force.x * line;
        s.zz += u.z * force.z * line;
        s.xz += u.x * force.z * line;
        s.zx += u.z * force.x * line;
        f.balance[k] +=
            (kernel.at(lengthSquared(d)) - kernel.at(lengthSquared(g.point(k) - to))) * force;
      }
    }
  }
}

}  // namespace

CgGrid CgGrid::covering(const ParticleStore& p, double spacing, double margin) {
  Vec2 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec2 hi = -lo;
  for (const Vec2 x : p.position) {
    lo = {std::min(lo.x, x.x), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.z, x.z)};
  }
  CgGrid g;
  g.spacing = spacing;
  g.origin = lo - Vec2{margin, margin};
  g.nx = static_cast<long>(std::ceil((hi.x - lo.x + 2.0 * margin) / spacing)) + 1;
  g.nz = static_cast<long>(std::ceil((hi.z - lo.z + 2.0 * margin) / spacing)) + 1;
  return g;
}

CgFields coarseGrain(const ParticleStore& particles, std::span<const Contact> contacts,
                     const CgKernel& kernel, const CgGrid& grid, double gravity) {
  CgFields f;
  f.grid = grid;
  const auto n = static_cast<std::size_t>(grid.size());
  f.density.assign(n, 0.0);
  f.packing.assign(n, 0.0);
  f.stress.assign(n, {});
  f.fabric.assign(n, {});
  f.support.assign(n, {});
  f.balance.assign(n, {});
  std::vector<double> weight(n, 0.0);
  const GrainSums sums = grainSums(particles, contacts);
  // Bands of rows, fixed in number: each grid point is written by one band alone, in the same
  // order of grains and contacts whatever the threads.
  constexpr long kBands = 64;
  const long rowsPerBand = std::max(1L, (grid.nz + kBands - 1) / kBands);
  const long bands = (grid.nz + rowsPerBand - 1) / rowsPerBand;
  // Bottom and top bands alternate in the loop, so that each thread's share of it holds low,
  // crowded rows and high, empty ones alike.
  parallelFor(
      bands,
      [&](std::ptrdiff_t k) {
        const long band = k % 2 == 0 ? k / 2 : bands - 1 - k / 2;
        const Band b{band * rowsPerBand, std::min(grid.nz, (band + 1) * rowsPerBand)};
        addGrains(particles, sums, kernel, b, f, weight);
        addContacts(particles, contacts, kernel, b, f);
      },
      static_cast<std::ptrdiff_t>(contacts.size() + particles.size()));
  for (std::size_t k = 0; k < n; ++k) {
    if (weight[k] > 0.0) {
      f.fabric[k] = {f.fabric[k].xx / weight[k], f.fabric[k].zz / weight[k],
                     f.fabric[k].xz / weight[k]};
    }
    // div sigma - rho g - b, g = (0, -gravity)
    f.balance[k] += Vec2{0.0, f.density[k] * gravity} - f.support[k];
  }
  return f;
}

}  // namespace granpile
