#include "granpile/linalg/sparse_cholesky.hpp"

#include <Eigen/SparseCholesky>
#include <cstdint>
#include <type_traits>
#include <variant>
#include <vector>

#include "granpile/linalg/blas_setup.hpp"
#include "granpile/linalg/fill_ordering.hpp"
#include "granpile/linalg/supernodal_halves.hpp"

namespace granpile {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// SuiteSparse's orderings as Eigen's (fill_ordering.hpp): AMD gives the same fill as Eigen's own
// AMDOrdering, but Eigen's forms A + A^T first, which makes its analysis several times slower.
template <FillOrdering kind>
struct SuiteSparseOrdering {
  // `a`: the whole symmetric pattern, compressed (Eigen's SimplicialCholeskyBase::ordering).
  // Eigen wants the inverse permutation, new index to old: the orderings' own output.
  template <class Matrix>
  void operator()(const Matrix& a,
                  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& inverse) const {
    const std::vector<int> order =
        fillOrdering(kind, static_cast<int>(a.rows()), a.outerIndexPtr(), a.innerIndexPtr());
    inverse.indices() = Eigen::Map<const Eigen::VectorXi>(order.data(), a.rows());
  }
};

template <FillOrdering kind>
using Simplicial = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, SuiteSparseOrdering<kind>>;
using SimplicialAmd = Simplicial<FillOrdering::MinimumDegree>;
using SimplicialMetis = Simplicial<FillOrdering::NestedDissection>;

}  // namespace

struct SparseCholesky::Factors {
  std::variant<SimplicialAmd, SimplicialMetis, SupernodalHalves> f;
};

SparseCholesky::SparseCholesky(CholeskyKind kind, FillOrdering ordering)
    : factors_(std::make_unique<Factors>()) {
  if (kind == CholeskyKind::Simplicial) {
    if (ordering == FillOrdering::NestedDissection) factors_->f.emplace<SimplicialMetis>();
    return;
  }
  setUpBlas();
  factors_->f.emplace<SupernodalHalves>(ordering);
}

SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::analyse(const SparseMatrix& lower, std::span<const std::int8_t> sides) {
  std::visit(
      [&](auto& f) {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, SupernodalHalves>) {
          f.analyse(lower, sides);
        } else {
          f.analyzePattern(lower);
        }
      },
      factors_->f);
}

bool SparseCholesky::factorise(const SparseMatrix& lower, bool single) {
  if (lower.rows() == 0) return false;
  return std::visit(
      [&](auto& f) {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, SupernodalHalves>) {
          return f.factorise(lower, single);
        } else {
          f.factorize(lower);
          return f.info() == Eigen::Success && f.vectorD().minCoeff() > 0.0;
        }
      },
      factors_->f);
}

bool SparseCholesky::exact() const {
  const auto* halves = std::get_if<SupernodalHalves>(&factors_->f);
  return halves == nullptr || halves->exact();
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  return std::visit([&](const auto& f) -> Eigen::VectorXd { return f.solve(b); }, factors_->f);
}

}  // namespace granpile
