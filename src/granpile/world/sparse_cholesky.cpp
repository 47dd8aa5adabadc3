#include "granpile/world/sparse_cholesky.hpp"

#include <Eigen/SparseCholesky>
#include <cstdint>
#include <variant>
#include <vector>

#include "granpile/world/amd_ordering.hpp"
#include "granpile/world/blas_setup.hpp"
#include "granpile/world/supernodal_halves.hpp"

namespace granpile {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// SuiteSparse's AMD as Eigen's ordering (amd_ordering.hpp): the same fill as Eigen's own
// AMDOrdering, but Eigen's forms A + A^T first, which made its analysis 7x slower (7.6 ms against
// 1.1 ms on the L = 100 Hessian, 92 against 17 ms at L = 400).
struct SuiteSparseAmd {
  // `a`: the whole symmetric pattern, compressed (Eigen's SimplicialCholeskyBase::ordering).
  // Eigen wants the inverse permutation, new index to old: AMD's own output.
  template <class Matrix>
  void operator()(const Matrix& a,
                  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& inverse) const {
    const std::vector<int> order =
        amdOrdering(static_cast<int>(a.rows()), a.outerIndexPtr(), a.innerIndexPtr());
    inverse.indices() = Eigen::Map<const Eigen::VectorXi>(order.data(), a.rows());
  }
};

}  // namespace

using Simplicial = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, SuiteSparseAmd>;

struct SparseCholesky::Factors {
  std::variant<Simplicial, SupernodalHalves> f;
};

SparseCholesky::SparseCholesky(CholeskyKind kind) : factors_(std::make_unique<Factors>()) {
  if (kind == CholeskyKind::Simplicial) return;
  setUpBlas();
  factors_->f.emplace<SupernodalHalves>();
}

SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::analyse(const SparseMatrix& lower, std::span<const std::int8_t> sides) {
  if (auto* f = std::get_if<Simplicial>(&factors_->f)) {
    f->analyzePattern(lower);
  } else {
    std::get<SupernodalHalves>(factors_->f).analyse(lower, sides);
  }
}

bool SparseCholesky::factorise(const SparseMatrix& lower) {
  if (lower.rows() == 0) return false;
  if (auto* f = std::get_if<Simplicial>(&factors_->f)) {
    f->factorize(lower);
    return f->info() == Eigen::Success && f->vectorD().minCoeff() > 0.0;
  }
  return std::get<SupernodalHalves>(factors_->f).factorise(lower);
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  return std::visit([&](const auto& f) -> Eigen::VectorXd { return f.solve(b); }, factors_->f);
}

}  // namespace granpile
