#pragma once
/// SparseCholesky: the factorisation behind Newton's directions, of a symmetric matrix given by
/// its lower triangle, and whether that matrix is positive definite.
///
/// Two kinds, the same answers to round-off: Eigen's simplicial LDL^T (positive definite when
/// every pivot D > 0, Sylvester's inertia), and CHOLMOD's supernodal LL^T from SuiteSparse, which
/// runs dense BLAS kernels on blocks of columns (positive definite when it runs to the last
/// column), from 20 000 unknowns on two halves at once (supernodal_halves.hpp). The supernodal
/// one pays only for large factors; on small ones the simplicial one is faster.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <span>

#include "granpile/linalg/fill_ordering.hpp"

namespace granpile {

/// The two kinds of factorisation.
enum class CholeskyKind {
  Simplicial,  ///< Eigen's simplicial LDL^T: faster for small factors
  Supernodal,  ///< CHOLMOD's supernodal LL^T: faster for large ones
};

/// The faster kind for a matrix of this many unknowns: simplicial below 10 000 (measured on the
/// piles' Hessians, docs/performance.md), supernodal from there.
inline CholeskyKind choleskyKindFor(long unknowns) {
  return unknowns >= 10000 ? CholeskyKind::Supernodal : CholeskyKind::Simplicial;
}

class SparseCholesky {
 public:
  /// With the fill-reducing `ordering` of its analyses (fill_ordering.hpp).
  explicit SparseCholesky(CholeskyKind kind, FillOrdering ordering = FillOrdering::MinimumDegree);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// The fill-reducing ordering and the factor's structure for the pattern of `lower`.
  /// `sides` (0 or 1 per unknown, or empty) split the supernodal kind in two halves
  /// (supernodal_halves.hpp).
  void analyse(const Eigen::SparseMatrix<double>& lower, std::span<const std::int8_t> sides = {});
  /// Factorises `lower`, whose pattern was analysed; true when it is positive definite, and only
  /// then is solve() defined. `single` allows a single-precision factor where the kind has one
  /// (the supernodal kind on large matrices, supernodal_halves.hpp): see exact().
  bool factorise(const Eigen::SparseMatrix<double>& lower, bool single = false);
  /// x with A x = b for the last positive definite A.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// Whether the last factor was in double precision. A single-precision one is positive
  /// definite to that precision only, and its solve() is a preconditioner's.
  bool exact() const;

 private:
  struct Factors;
  std::unique_ptr<Factors> factors_;
};

}  // namespace granpile
