// AMD on the compressed graph orders a pattern of 2x2 blocks with each grain's two unknowns
// together and about AMD's own fill on the unknowns, and splits the runs whose neighbours differ.

#include "granpile/linalg/amd_ordering.hpp"

#include <amd.h>
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <numeric>
#include <vector>

namespace granpile {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The lower triangle of the 5-point Laplacian on an m x m grid with each node's value replaced by
// the 2x2 block [[a, b], [b, c]] (positive definite for a node of 4 neighbours): a grain lattice.
SparseMatrix blockGridLaplacian(int m) {
  std::vector<Eigen::Triplet<double>> t;
  const auto block = [&](int row, int col, double scale) {
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        if (2 * row + r >= 2 * col + c) {
          t.emplace_back(2 * row + r, 2 * col + c, scale * (r == c ? 2.0 : 0.5));
        }
      }
    }
  };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const int node = i * m + j;
      block(node, node, 4.2);
      if (j + 1 < m) block(node + 1, node, -1.0);
      if (i + 1 < m) block(node + m, node, -1.0);
    }
  }
  const Eigen::Index n = 2 * Eigen::Index{m} * m;
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

bool isPermutation(std::vector<int> order) {
  std::sort(order.begin(), order.end());
  std::vector<int> identity(order.size());
  std::iota(identity.begin(), identity.end(), 0);
  return order == identity;
}

// Entries in the LDL^T factor of `lower` eliminated in `order`.
long factorEntries(const SparseMatrix& lower, const std::vector<int>& order) {
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse(lower.rows());
  std::copy(order.begin(), order.end(), inverse.indices().data());
  SparseMatrix permuted(lower.rows(), lower.cols());
  permuted.selfadjointView<Eigen::Lower>() =
      lower.selfadjointView<Eigen::Lower>().twistedBy(inverse.inverse());
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<int>> f(permuted);
  EXPECT_EQ(f.info(), Eigen::Success);
  return f.matrixL().nestedExpression().nonZeros();
}

std::vector<int> amdOnUnknowns(const SparseMatrix& a) {
  const int n = static_cast<int>(a.rows());
  std::vector<int> order(static_cast<std::size_t>(n));
  double control[AMD_CONTROL];
  amd_defaults(control);
  EXPECT_EQ(amd_order(n, a.outerIndexPtr(), a.innerIndexPtr(), order.data(), control, nullptr),
            AMD_OK);
  return order;
}

TEST(AmdOrdering, KeepsEachGrainsUnknownsTogetherWithAboutAmdsFill) {
  const SparseMatrix lower = blockGridLaplacian(30);
  const std::vector<int> order =
      amdOrdering(static_cast<int>(lower.rows()), lower.outerIndexPtr(), lower.innerIndexPtr());
  ASSERT_TRUE(isPermutation(order));
  for (std::size_t k = 0; k < order.size(); k += 2) {
    EXPECT_EQ(order[k] % 2, 0);
    EXPECT_EQ(order[k + 1], order[k] + 1);
  }
  const auto grains = static_cast<double>(factorEntries(lower, order));
  const auto unknowns = static_cast<double>(factorEntries(lower, amdOnUnknowns(lower)));
  EXPECT_LT(grains, 1.05 * unknowns) << grains << " against " << unknowns;
  std::vector<int> natural(order.size());
  std::iota(natural.begin(), natural.end(), 0);  // a band of 60: 2.8 times AMD's fill here
  EXPECT_LT(grains, 0.5 * static_cast<double>(factorEntries(lower, natural)));
}

// Where two consecutive unknowns do not have the same neighbours (an entry of a block missing,
// or a last grain with one unknown, as on the axis of a mirror-symmetric half) each is a vertex
// of its own, and the order is still a permutation with about AMD's fill.
TEST(AmdOrdering, SplitsRunsWhoseNeighboursDiffer) {
  SparseMatrix lower = blockGridLaplacian(12);
  lower.prune([](Eigen::Index row, Eigen::Index col, double) { return !(row == 3 && col == 0); });
  lower.makeCompressed();
  const SparseMatrix odd = lower.topLeftCorner(lower.rows() - 1, lower.cols() - 1);
  long checked = 0;
  for (const SparseMatrix* a : {static_cast<const SparseMatrix*>(&lower), &odd}) {
    const std::vector<int> order =
        amdOrdering(static_cast<int>(a->rows()), a->outerIndexPtr(), a->innerIndexPtr());
    ASSERT_TRUE(isPermutation(order));
    const auto entries = static_cast<double>(factorEntries(*a, order));
    EXPECT_LT(entries, 1.1 * static_cast<double>(factorEntries(*a, amdOnUnknowns(*a))));
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

}  // namespace
}  // namespace granpile
