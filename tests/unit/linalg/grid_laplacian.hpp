#pragma once
// A test matrix with known eigenvalues, for the factorisations' tests.

#include <Eigen/SparseCore>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace granpile {

// The lower triangle of the 5-point Laplacian on an m x m grid plus shift I: eigenvalues
// 4 - 2 cos(k pi / (m + 1)) - 2 cos(l pi / (m + 1)) + shift, the lowest (k = l = 1)
// 4 - 4 cos(pi / (m + 1)) + shift.
inline Eigen::SparseMatrix<double> gridLaplacian(int m, double shift) {
  const Eigen::Index n = Eigen::Index{m} * m;
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < n; ++i) {
    t.emplace_back(i, i, 4.0 + shift);
    if (i % m + 1 < m) t.emplace_back(i + 1, i, -1.0);
    if (i + m < n) t.emplace_back(i + m, i, -1.0);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

// Its lowest eigenvalue without the shift, 4 - 4 cos(pi / (m + 1)).
inline double gridLowest(int m) {
  return 4.0 - 4.0 * std::cos(std::numbers::pi / (m + 1));
}

// The grid's left and right halves of columns as the two sides of a split factorisation.
inline std::vector<std::int8_t> gridHalves(int m) {
  const Eigen::Index n = Eigen::Index{m} * m;
  std::vector<std::int8_t> sides(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) sides[i] = static_cast<std::int8_t>(i % m >= m / 2 ? 1 : 0);
  return sides;
}

}  // namespace granpile
