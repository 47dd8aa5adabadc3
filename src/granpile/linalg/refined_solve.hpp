#pragma once
/// Conjugate gradients on a sparse symmetric matrix, preconditioned by a factorisation of it
/// that is exact only to its rounding (a single-precision one, sparse_cholesky.hpp): the solve
/// behind Newton's directions, and the test of positive definiteness behind its check of a
/// minimum.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <optional>

#include "granpile/linalg/sparse_cholesky.hpp"

namespace granpile {

/// What refine() found.
struct Refined {
  Eigen::VectorXd x;
  int iterations = 0;
  bool converged = false;
  bool indefinite = false;  ///< a direction of non-positive curvature was met
};

/// x with (H + diag(shift)) x = b (an empty `shift`: H x = b), H given by its lower triangle
/// `h`, by conjugate gradients
/// preconditioned by a factorisation `f` of that matrix, to a relative residual `tolerance` in at
/// most `maxIterations`. A direction of non-positive curvature shows that the matrix is not
/// positive definite after all.
Refined refine(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& shift,
               const SparseCholesky& f, const Eigen::VectorXd& b, double tolerance,
               int maxIterations);

/// Whether H (lower triangle `h`) is positive definite, from any nonsingular factor F F^T close to
/// it (`f`, a single-precision one of H itself): F^-1 H F^-T has H's inertia (Sylvester) and its
/// eigenvalues near 1. Conjugate gradients on H x = b preconditioned by F F^T, from a random b,
/// are Lanczos on that matrix: every curvature p^T H p > 0 makes all the Ritz values positive, and
/// then the residual polynomial exceeds 1 at any negative eigenvalue, so b's component along it
/// cannot shrink. Converged to `tolerance` with every curvature positive: definite (true), unless
/// b's component along a negative eigenvector was below `tolerance` (for a random b in n unknowns
/// they are about n^-1/2 each). A curvature that is not positive: indefinite (false). Not converged
/// within `maxIterations`: unknown (nullopt). `iterations` counts the iterations done.
std::optional<bool> definiteFromFactor(const Eigen::SparseMatrix<double>& h,
                                       const SparseCholesky& f, double tolerance, int maxIterations,
                                       long& iterations);

}  // namespace granpile
