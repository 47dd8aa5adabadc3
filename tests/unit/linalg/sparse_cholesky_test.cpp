// Both factorisations behind Newton's directions solve a positive definite system as a dense
// Cholesky does, and both call a matrix with one negative eigenvalue what it is. The supernodal
// one runs the BLAS kernels this CPU supports, and they give a dense Cholesky's answer; in single
// precision it solves to that precision's rounding.

#include "granpile/linalg/sparse_cholesky.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "granpile/linalg/blas_setup.hpp"
#include "granpile/linalg/supernodal_halves.hpp"
#include "grid_laplacian.hpp"

extern "C" void dpotrf_(  // NOLINT(readability-identifier-naming): LAPACK's name
    const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t);

namespace granpile {
namespace {

// The lower triangle of tridiag(-1, 2 + shift, -1), n x n: eigenvalues
// 2 - 2 cos(k pi / (n + 1)) + shift, k = 1..n.
Eigen::SparseMatrix<double> laplacian(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 + shift);
    if (i + 1 < n) t.emplace_back(i + 1, i, -1.0);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

TEST(SparseCholesky, SolvesLikeADenseCholeskyAndSeesANegativeEigenvalue) {
  const int n = 200;
  const double lowest = 2.0 - 2.0 * std::cos(std::numbers::pi / (n + 1));  // 2.4e-4
  const Eigen::SparseMatrix<double> definite = laplacian(n, 1e-2);
  const Eigen::SparseMatrix<double> indefinite = laplacian(n, -2.0 * lowest);  // one below 0
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 3.0);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(definite).selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd expected = dense.llt().solve(b);
  for (const CholeskyKind kind : {CholeskyKind::Simplicial, CholeskyKind::Supernodal}) {
    SparseCholesky f(kind);
    f.analyse(definite);
    ASSERT_TRUE(f.factorise(definite));
    EXPECT_LT((f.solve(b) - expected).norm(), 1e-12 * expected.norm());
    EXPECT_FALSE(f.factorise(indefinite));
    EXPECT_TRUE(f.factorise(definite));  // the same analysis serves again
    EXPECT_LT((f.solve(b) - expected).norm(), 1e-12 * expected.norm());
  }
}

// A dense block is one supernode, factorised by BLAS and LAPACK kernels (dpotrf, dtrsm, dsyrk,
// dgemm) alone.
TEST(SparseCholesky, RunsTheBlasKernelsOfThisCpuAndTheyFactoriseADenseBlock) {
  SparseCholesky f(CholeskyKind::Supernodal);
  const std::string kernels = setUpBlas().kernels;
  __builtin_cpu_init();
  // (unless the user chose them: OpenBLAS's own OPENBLAS_CORETYPE is kept)
  if (!kernels.empty() && __builtin_cpu_supports("avx2") && !std::getenv("OPENBLAS_CORETYPE")) {
    EXPECT_NE(kernels, "Prescott");
  }
  const int n = 600;
  const Eigen::MatrixXd r = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd dense = r * r.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  const Eigen::SparseMatrix<double> lower =
      Eigen::MatrixXd(dense.triangularView<Eigen::Lower>()).sparseView();
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 3.0);
  f.analyse(lower);
  ASSERT_TRUE(f.factorise(lower));
  const Eigen::VectorXd expected = dense.llt().solve(b);
  EXPECT_LT((f.solve(b) - expected).norm(), 1e-12 * expected.norm());
}

// An OpenBLAS that fell back to Prescott's kernels is given this CPU's (blas_setup.hpp): forced
// to Prescott here, it runs them, and chooseBlasKernels gives it better ones (then the kernels it
// had are put back, for the tests after this one).
TEST(BlasSetup, GivesAnOpenBlasOnPrescottKernelsThoseOfThisCpu) {
  const std::string kernels = setUpBlas().kernels;
  __builtin_cpu_init();
  if (kernels.empty() || !__builtin_cpu_supports("avx2")) {
    GTEST_SKIP() << "not OpenBLAS on an AVX2 CPU";
  }
  // A user's OPENBLAS_CORETYPE would be kept: the test takes it away meanwhile.
  const char* userChoice = std::getenv("OPENBLAS_CORETYPE");
  const std::string saved = userChoice == nullptr ? "" : userChoice;
  unsetenv("OPENBLAS_CORETYPE");
  const auto coreName = reinterpret_cast<char* (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  ASSERT_NE(coreName, nullptr);
  ASSERT_TRUE(restartBlasWith("Prescott"));
  EXPECT_EQ(std::string(coreName()), "Prescott");
  const std::string chosen = chooseBlasKernels();
  EXPECT_NE(chosen, "Prescott");
  EXPECT_EQ(std::string(coreName()), chosen);
  EXPECT_EQ(std::getenv("OPENBLAS_CORETYPE"), nullptr);
  ASSERT_TRUE(restartBlasWith(kernels.c_str()));
  EXPECT_EQ(std::string(coreName()), kernels);
  if (userChoice != nullptr) setenv("OPENBLAS_CORETYPE", saved.c_str(), 1);
}

// OpenBLAS's worker threads, started when it loaded, are stopped: blas_server_avail, its flag
// of a running pool, is 0 after the set-up.
TEST(BlasSetup, StopsOpenBlasesWorkerThreads) {
  if (setUpBlas().kernels.empty()) GTEST_SKIP() << "not OpenBLAS";
  const auto* running = static_cast<const int*>(dlsym(RTLD_DEFAULT, "blas_server_avail"));
  if (running == nullptr) GTEST_SKIP() << "an OpenBLAS without a thread pool";
  EXPECT_EQ(*running, 0);
}

// Above SupernodalHalves::kSplitUnknowns the supernodal factorisation is split in the halves
// the caller gives: here the left and right columns of the grid, whose separator is the last
// left column. It solves as the simplicial one does, on one thread and two alike to the last bit,
// and still sees a single negative eigenvalue.
TEST(SparseCholesky, SplitInTwoHalvesSolvesAlikeOnOneAndTwoThreads) {
  const int m = 250;  // 62 500 unknowns
  ASSERT_GE(m * m, SupernodalHalves::kSplitUnknowns);
  const double lowest = gridLowest(m);
  const Eigen::SparseMatrix<double> definite = gridLaplacian(m, 1e-3);
  const Eigen::SparseMatrix<double> indefinite = gridLaplacian(m, -1.5 * lowest);
  const std::vector<std::int8_t> sides = gridHalves(m);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m * m, -1.0, 3.0);
  SparseCholesky simplicial(CholeskyKind::Simplicial);
  simplicial.analyse(definite);
  ASSERT_TRUE(simplicial.factorise(definite));
  const Eigen::VectorXd expected = simplicial.solve(b);
  std::vector<Eigen::VectorXd> solutions;
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    SparseCholesky f(CholeskyKind::Supernodal);
    f.analyse(definite, sides);
    ASSERT_TRUE(f.factorise(definite));
    solutions.push_back(f.solve(b));
    EXPECT_LT((solutions.back() - expected).norm(), 1e-10 * expected.norm());
    EXPECT_FALSE(f.factorise(indefinite));
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(solutions[0], solutions[1]);
  SupernodalHalves halves;
  halves.analyse(definite, sides);
  EXPECT_EQ(halves.separatorSize(), m);
  halves.analyse(definite, {});
  EXPECT_EQ(halves.separatorSize(), 0);
}

// A half that is not positive definite stops the other one (supernodal_halves.cpp: CHOLMOD's
// calls to dpotrf reach granpile's own), whichever of the two it is and on one thread or two,
// and the next factorisation gives the same bits as one that followed none.
TEST(SparseCholesky, AHalfThatFailsStopsTheOtherAndLeavesNothingBehind) {
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "dpotrf_"), reinterpret_cast<void*>(&dpotrf_));
  const int m = 200;
  const Eigen::Index n = Eigen::Index{m} * m;
  const Eigen::SparseMatrix<double> definite = gridLaplacian(m, 1e-3);
  const std::vector<std::int8_t> sides = gridHalves(m);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 3.0);
  SparseCholesky reference(CholeskyKind::Supernodal);
  reference.analyse(definite, sides);
  ASSERT_TRUE(reference.factorise(definite));
  const Eigen::VectorXd expected = reference.solve(b);
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    for (const int column : {m / 4, 3 * m / 4}) {  // in the first half, in the second
      Eigen::SparseMatrix<double> indefinite = definite;
      const Eigen::Index middle = Eigen::Index{m / 2} * m + column;  // a grid point mid-height
      indefinite.coeffRef(middle, middle) = -10.0;
      SparseCholesky f(CholeskyKind::Supernodal);
      f.analyse(definite, sides);
      EXPECT_FALSE(f.factorise(indefinite)) << threads << " threads, column " << column;
      ASSERT_TRUE(f.factorise(definite));
      EXPECT_EQ(f.solve(b), expected) << threads << " threads, column " << column;
    }
  }
  omp_set_num_threads(saved);
}

// The supernodal kind factorises in single precision where asked (single_supernodal.hpp), split
// in halves or not: its solve is then a
// preconditioner's, with a backward error of single precision's rounding and a forward error
// within that times the matrix's condition number (here about 5e4), the same on one thread and
// two; it still sees the negative eigenvalue, and the next double-precision factorisation is the
// one it would have been.
TEST(SparseCholesky, InSinglePrecisionSolvesToItsRoundingAndGivesWayToDouble) {
  const int m = 350;  // 122 500 unknowns
  const Eigen::Index n = Eigen::Index{m} * m;
  const double lowest = gridLowest(m);
  const Eigen::SparseMatrix<double> definite = gridLaplacian(m, 1e-3);
  const Eigen::SparseMatrix<double> indefinite = gridLaplacian(m, -1.5 * lowest);
  const std::vector<std::int8_t> split = gridHalves(m);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 3.0);
  const auto a = definite.selfadjointView<Eigen::Lower>();
  for (const std::vector<std::int8_t>& sides : {split, std::vector<std::int8_t>{}}) {
    SparseCholesky reference(CholeskyKind::Supernodal);
    reference.analyse(definite, sides);
    ASSERT_TRUE(reference.factorise(definite));
    EXPECT_TRUE(reference.exact());
    const Eigen::VectorXd expected = reference.solve(b);
    std::vector<Eigen::VectorXd> solutions;
    const int saved = omp_get_max_threads();
    for (const int threads : {1, 2}) {
      omp_set_num_threads(threads);
      SparseCholesky f(CholeskyKind::Supernodal);
      f.analyse(definite, sides);
      ASSERT_TRUE(f.factorise(definite, true));
      EXPECT_FALSE(f.exact());
      solutions.push_back(f.solve(b));
      const double error = (solutions.back() - expected).norm() / expected.norm();
      EXPECT_LT(error, 5e4 * 1e-6);
      EXPECT_GT(error, 1e-12);  // it is single precision
      // Its backward error, against 8 >= |A| (Gershgorin) and single precision's 6e-8.
      const double backward = (b - a * solutions.back()).norm() / (8.0 * solutions.back().norm());
      EXPECT_LT(backward, 100 * 6e-8) << error;
      EXPECT_FALSE(f.factorise(indefinite, true));
      ASSERT_TRUE(f.factorise(definite));
      EXPECT_TRUE(f.exact());
      EXPECT_EQ(f.solve(b), expected);
    }
    omp_set_num_threads(saved);
    EXPECT_EQ(solutions[0], solutions[1]);
  }
}

}  // namespace
}  // namespace granpile
