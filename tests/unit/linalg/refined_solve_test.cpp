// Conjugate gradients on a single-precision factor solve to double precision in a few
// iterations, and on any nonsingular factor tell a positive definite matrix from one with a
// negative eigenvalue (Sylvester's law of inertia).

#include "granpile/linalg/refined_solve.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <memory>
#include <vector>

#include "grid_laplacian.hpp"

namespace granpile {
namespace {

constexpr int kSide = 120;                 // 14 400 unknowns
const double kLowest = gridLowest(kSide);  // 2.7e-3

std::unique_ptr<SparseCholesky> singleFactor(const Eigen::SparseMatrix<double>& a) {
  auto f = std::make_unique<SparseCholesky>(CholeskyKind::Supernodal);
  f->analyse(a);
  EXPECT_TRUE(f->factorise(a, true));
  EXPECT_FALSE(f->exact());
  return f;
}

TEST(RefinedSolve, ReachesDoublePrecisionOnASinglePrecisionFactor) {
  const Eigen::SparseMatrix<double> a = gridLaplacian(kSide, 1e-4);  // condition number 3e3
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(a.rows(), -1.0, 3.0);
  SparseCholesky exact(CholeskyKind::Supernodal);
  exact.analyse(a);
  ASSERT_TRUE(exact.factorise(a));
  const Eigen::VectorXd expected = exact.solve(b);
  const std::unique_ptr<SparseCholesky> single = singleFactor(a);
  EXPECT_GT((single->solve(b) - expected).norm(), 1e-9 * expected.norm());  // alone: its rounding
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(a.rows());
  const Refined r = refine(a, none, *single, b, 1e-13, 10);
  ASSERT_TRUE(r.converged);
  EXPECT_FALSE(r.indefinite);
  EXPECT_LE(r.iterations, 4);
  EXPECT_LT((r.x - expected).norm(), 1e-11 * expected.norm());
  // The shift is part of the matrix solved: (A - s I) x = b on the factor of A.
  const double s = 0.5 * kLowest;
  const Eigen::SparseMatrix<double> shifted = gridLaplacian(kSide, 1e-4 - s);
  SparseCholesky exactShifted(CholeskyKind::Supernodal);
  exactShifted.analyse(shifted);
  ASSERT_TRUE(exactShifted.factorise(shifted));
  const Refined rs = refine(a, Eigen::VectorXd::Constant(a.rows(), -s), *single, b, 1e-12, 200);
  ASSERT_TRUE(rs.converged);
  const Eigen::VectorXd expectedShifted = exactShifted.solve(b);
  EXPECT_LT((rs.x - expectedShifted).norm(), 1e-9 * expectedShifted.norm());
}

TEST(RefinedSolve, TellsDefiniteFromIndefiniteOnAnyFactor) {
  const Eigen::SparseMatrix<double> definite = gridLaplacian(kSide, 1e-4);
  const Eigen::SparseMatrix<double> indefinite = gridLaplacian(kSide, -1.05 * kLowest);
  const std::unique_ptr<SparseCholesky> f = singleFactor(definite);
  long iterations = 0;
  EXPECT_EQ(definiteFromFactor(definite, *f, 1e-8, 30, iterations), std::optional<bool>(true));
  EXPECT_LE(iterations, 6);  // the factor is close to the matrix
  // One eigenvalue below zero, 5e-5 of the largest: the factor of the definite matrix still
  // shows it.
  iterations = 0;
  EXPECT_EQ(definiteFromFactor(indefinite, *f, 1e-8, 200, iterations), std::optional<bool>(false));
  // A factor far from the matrix does not converge within a few iterations: no answer.
  const std::unique_ptr<SparseCholesky> far = singleFactor(gridLaplacian(kSide, 4.0));
  iterations = 0;
  EXPECT_EQ(definiteFromFactor(definite, *far, 1e-8, 3, iterations), std::nullopt);
  EXPECT_EQ(iterations, 3);
}

}  // namespace
}  // namespace granpile
