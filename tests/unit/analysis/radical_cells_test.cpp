// Radical Voronoi cells: two disks split at their radical line (closed form), the cells of the
// triangular lattice (the lattice cell), and polydisperse cells against cuts by every other
// grain (an all-pairs reference that does not use the triangulation).

#include "granpile/analysis/radical_cells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace granpile {
namespace {

// Grain i's square of half-width d_i cut by the radical line of every other grain.
double allPairsCell(const ParticleStore& p, std::size_t i) {
  const double h = 2.0 * p.radius[i];
  std::vector<Vec2> cell = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (j == i) continue;
    const Vec2 d = p.position[j] - p.position[i];
    const double b = 0.5 * (lengthSquared(d) + p.radius[i] * p.radius[i] -
                            p.radius[j] * p.radius[j]);  // d . y <= b
    std::vector<Vec2> kept;
    for (std::size_t k = 0; k < cell.size(); ++k) {
      const Vec2 a = cell[k];
      const Vec2 c = cell[(k + 1) % cell.size()];
      const double sa = dot(d, a) - b, sc = dot(d, c) - b;
      if (sa <= 0.0) kept.push_back(a);
      if (sa * sc < 0.0) kept.push_back(a + (sa / (sa - sc)) * (c - a));
    }
    cell = kept;
  }
  double twice = 0.0;
  for (std::size_t k = 0; k < cell.size(); ++k) {
    const Vec2 a = cell[k], c = cell[(k + 1) % cell.size()];
    twice += a.x * c.z - a.z * c.x;
  }
  return 0.5 * twice;
}

// Radii 1 and 0.8 at distance 1.8: the radical line lies at (1.8^2 + 1 - 0.64) / 3.6 = 1 from
// the first centre. A third grain far above makes the diagram two-dimensional without reaching
// either square.
TEST(RadicalCells, TwoDisksSplitAtTheirRadicalLine) {
  ParticleStore p;
  p.add({0, 0}, 1.0, 1.0, false, 1);
  p.add({1.8, 0}, 0.8, 1.0, false, 1);
  p.add({0.9, 20}, 1.0, 1.0, false, 1);
  const std::vector<double> a = radicalCellAreas(p);
  EXPECT_NEAR(a[0], (1.0 + 2.0) * 4.0, 1e-12);  // x in [-2, 1], z in [-2, 2]
  EXPECT_NEAR(a[1], (3.4 - 1.0) * 3.2, 1e-12);  // x in [1, 3.4], z in [-1.6, 1.6]
  EXPECT_NEAR(a[2], 16.0, 1e-12);               // its whole square
}

// Equal disks of spacing s, touching or overlapping: every inner cell is the lattice's
// hexagon, sqrt(3)/2 s^2, whatever the radius.
TEST(RadicalCells, TriangularLatticeCellsAreTheLatticeCell) {
  for (const double radius : {0.5, 0.5001}) {
    ParticleStore p;
    for (int row = 0; row < 9; ++row) {
      for (int k = 0; k < 9; ++k) {
        p.add({k + 0.5 * (row % 2), row * std::sqrt(3.0) / 2.0}, radius, 1.0, false, row);
      }
    }
    const std::vector<double> a = radicalCellAreas(p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int row = p.layer[i];
      const int k = static_cast<int>(i) % 9;
      if (row == 0 || row == 8 || k == 0 || k == 8) continue;
      EXPECT_NEAR(a[i], std::sqrt(3.0) / 2.0, 1e-12) << "grain " << i;
    }
  }
}

// Sizes within +-15 % on a jittered lattice, surface grains included (their squares end them).
TEST(RadicalCells, PolydisperseCellsAreThoseOfAllPairs) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ParticleStore p;
  for (int row = 0; row < 12; ++row) {
    for (int k = 0; k < 12; ++k) {
      const Vec2 at{k + 0.5 * (row % 2) + 0.05 * unit(random),
                    row * std::sqrt(3.0) / 2.0 + 0.05 * unit(random)};
      p.add(at, 0.5 * (1.0 + 0.15 * unit(random)), 1.0, row == 0, row);
    }
  }
  const std::vector<double> a = radicalCellAreas(p);
  double total = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(a[i], allPairsCell(p, i), 1e-12) << "grain " << i;
    total += a[i];
  }
  EXPECT_GT(total, 0.0);
}

}  // namespace
}  // namespace granpile
