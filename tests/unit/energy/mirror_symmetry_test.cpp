// The mirror map of a symmetric pile, and the Hessian's two blocks in its symmetric and
// antisymmetric displacements: against explicit products with P, and together holding H's whole
// spectrum.

#include "granpile/energy/mirror_symmetry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "granpile/energy/pile_energy.hpp"
#include "granpile/linalg/fill_ordering.hpp"
#include "granpile/neighbor/verlet_list.hpp"
#include "granpile/scenario/run_plan.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

RunPlan paperPile(int L) {
  return planRun(parseScenarioText("", "x", {"pile.L=" + std::to_string(L)}));
}

// The first mobile particle off the axis.
std::size_t mobileOffAxis(const ParticleStore& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.isFixed(i) && p.position[i].x != 0.0) return i;
  }
  return p.size();
}

TEST(MirrorSymmetry, MapsEachGrainOfThePaperPileToItsImage) {
  const RunPlan plan = paperPile(20);
  const ParticleStore& p = plan.world.particles;
  const auto mirror = MirrorSymmetry::find(p, 0.0);
  ASSERT_TRUE(mirror.has_value());
  std::vector<std::size_t> mobile;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.isFixed(i)) mobile.push_back(i);
  }
  ASSERT_EQ(mirror->grains(), mobile.size());
  long onAxis = 0;
  for (std::size_t g = 0; g < mirror->grains(); ++g) {
    const std::size_t h = mirror->image(g);
    EXPECT_EQ(mirror->image(h), g);
    EXPECT_EQ(p.position[mobile[h]].x, -p.position[mobile[g]].x);
    EXPECT_EQ(p.position[mobile[h]].z, p.position[mobile[g]].z);
    onAxis += h == g ? 1 : 0;
  }
  // Layer M has 20 - 3M grains, so the odd ones (M = 1, 3, 5) have one on the axis.
  EXPECT_EQ(onAxis, 3);
}

TEST(MirrorSymmetry, FindsNoneWhereAGrainBreaksTheSymmetry) {
  const RunPlan plan = paperPile(20);
  const std::size_t i = mobileOffAxis(plan.world.particles);
  {
    ParticleStore p = plan.world.particles;
    p.position[i].z += 1e-9;
    EXPECT_FALSE(MirrorSymmetry::find(p, 1e-10).has_value());
    const auto mirror = MirrorSymmetry::find(p, 1e-8);
    ASSERT_TRUE(mirror.has_value());
    mirror->symmetrise(p);  // now exact
    EXPECT_TRUE(MirrorSymmetry::find(p, 0.0).has_value());
  }
  {
    ParticleStore p = plan.world.particles;
    p.radius[i] *= 1.01;
    EXPECT_FALSE(MirrorSymmetry::find(p, 1e-6).has_value());
  }
  {
    // The mirror is about x = 0: the same pile moved sideways has none.
    ParticleStore p = plan.world.particles;
    for (Vec2& x : p.position) x.x += 1e-4;
    EXPECT_FALSE(MirrorSymmetry::find(p, 1e-6).has_value());
  }
  {
    // A fixed disk cannot be moved onto its image, so it must be one already, bit for bit.
    ParticleStore p = plan.world.particles;
    p.position[0].x = std::nextafter(p.position[0].x, 0.0);
    EXPECT_FALSE(MirrorSymmetry::find(p, 1e-6).has_value());
  }
}

// P as a dense matrix, from expand() of the unit vectors.
Eigen::MatrixXd basisMatrix(const MirrorBasis& basis, Eigen::Index unknowns) {
  Eigen::MatrixXd p(unknowns, basis.size());
  for (Eigen::Index q = 0; q < basis.size(); ++q) {
    p.col(q) = basis.expand(Eigen::VectorXd::Unit(basis.size(), q));
  }
  return p;
}

// The Hessian of the L = 13 pile at a symmetric state near the lattice, its pairs within a skin
// held closed (so that every lattice pair couples its grains).
class MirrorBlocks : public testing::Test {
 protected:
  void SetUp() override {
    plan_ = paperPile(13);
    const ParticleStore& p = plan_.world.particles;
    mirror_ = MirrorSymmetry::find(p, 0.0);
    ASSERT_TRUE(mirror_.has_value());
    energy_.emplace(p, plan_.world.law, plan_.world.gravity);
    const PileEnergy& energy = *energy_;
    list_.emplace(plan_.settings.skin);
    VerletList& list = *list_;
    list.update(p);
    pattern_ = energy.hessianPattern(list.pairs());
    // A symmetric displacement, so that the closed pairs' forces and directions vary.
    const MirrorBasis symmetric(*mirror_, Parity::Symmetric);
    Eigen::VectorXd y(symmetric.size());
    for (Eigen::Index q = 0; q < y.size(); ++q)
      y[q] = 1e-8 * std::sin(1.7 * static_cast<double>(q));
    u_ = symmetric.expand(y);
    held_ = energy.pairsCloserThan(u_, list.pairs(), plan_.settings.skin);
    energy.hessian(u_, list.pairs(), pattern_, held());
    h_ = Eigen::MatrixXd(
        Eigen::SparseMatrix<double>(pattern_.lower.selfadjointView<Eigen::Lower>()));
    mass_ = energy.masses();
  }

  HeldPairs held() const { return {held_, plan_.derived.linearStiffness}; }

  RunPlan plan_;
  std::optional<MirrorSymmetry> mirror_;
  std::optional<PileEnergy> energy_;
  std::optional<VerletList> list_;
  std::vector<char> held_;
  HessianPattern pattern_;
  Eigen::VectorXd u_, mass_;
  Eigen::MatrixXd h_;
};

TEST_F(MirrorBlocks, AreWrittenFromThePairsAsTheProductsWithP) {
  const std::span<const IndexPair> pairs = list_->pairs();
  HessianPattern shared;  // the first parity's storage
  for (const Parity parity : {Parity::Symmetric, Parity::Antisymmetric}) {
    const MirrorBasis basis(*mirror_, parity);
    const Eigen::MatrixXd p = basisMatrix(basis, h_.rows());
    // Each column of P: one or two entries +-1, and the columns orthogonal.
    const Eigen::MatrixXd ptp = p.transpose() * p;
    EXPECT_LT((ptp - Eigen::MatrixXd(ptp.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-15);
    HessianPattern block = energy_->hessianPattern(pairs, basis);
    energy_->hessian(u_, pairs, block, held());
    const Eigen::MatrixXd expected = p.transpose() * h_ * p;
    const auto dense = [](const HessianPattern& b) {
      return Eigen::MatrixXd(Eigen::SparseMatrix<double>(b.lower.selfadjointView<Eigen::Lower>()));
    };
    EXPECT_LT((dense(block) - expected).cwiseAbs().maxCoeff(), 1e-12 * h_.cwiseAbs().maxCoeff());
    const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(h_.rows(), -1.0, 2.0);
    EXPECT_LT((basis.reduce(v) - p.transpose() * v).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((basis.reduceDiagonal(mass_) - (p.transpose() * mass_.asDiagonal() * p).diagonal())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-20);
    // Both parities share one pattern (newton_relax.cpp factorises both with one analysis):
    // each block placed in the other's storage is the same product.
    if (shared.lower.rows() == 0) {
      shared = std::move(block);
      continue;
    }
    const Eigen::SparseMatrix<double>& a = block.lower;
    const Eigen::SparseMatrix<double>& b = shared.lower;
    ASSERT_EQ(b.nonZeros(), a.nonZeros());
    EXPECT_TRUE(std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()));
    EXPECT_TRUE(
        std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()));
    energy_->placeBlocks(pairs, basis, shared);
    energy_->hessian(u_, pairs, shared, held());
    EXPECT_LT((dense(shared) - expected).cwiseAbs().maxCoeff(), 1e-12 * h_.cwiseAbs().maxCoeff());
  }
  // A pattern without one of the block's entries is refused.
  shared.lower.prune([](Eigen::Index row, Eigen::Index col, double) { return row != col + 1; });
  EXPECT_THROW(energy_->placeBlocks(pairs, MirrorBasis(*mirror_, Parity::Symmetric), shared),
               std::logic_error);
}

// Without candidate pairs H is zero, and so is its block: the storage holds each coordinate's
// diagonal, and the grains on the axis (one coordinate each) find no slot for their other one.
TEST_F(MirrorBlocks, AreZeroForAListWithoutPairs) {
  const MirrorBasis basis(*mirror_, Parity::Symmetric);
  HessianPattern block = energy_->hessianPattern({}, basis);
  energy_->hessian(u_, {}, block);
  ASSERT_TRUE(block.isMirrorBlock());
  ASSERT_EQ(block.lower.rows(), basis.size());
  EXPECT_GE(block.lower.nonZeros(), basis.size());
  EXPECT_EQ(Eigen::Map<const Eigen::VectorXd>(block.lower.valuePtr(), block.lower.nonZeros())
                .cwiseAbs()
                .maxCoeff(),
            0.0);
}

// At a symmetric state H commutes with the mirror, so the two blocks hold H's spectrum between
// them: the eigenvalues of (P^T P)^-1/2 P^T H P (P^T P)^-1/2 over both parities are H's.
TEST_F(MirrorBlocks, HoldTheWholeSpectrumOfTheHessian) {
  std::vector<double> fromBlocks;
  Eigen::Index sizes = 0;
  for (const Parity parity : {Parity::Symmetric, Parity::Antisymmetric}) {
    const MirrorBasis basis(*mirror_, parity);
    const Eigen::MatrixXd p = basisMatrix(basis, h_.rows());
    const Eigen::VectorXd scale = (p.transpose() * p).diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd q = p * scale.asDiagonal();
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(q.transpose() * h_ * q).eigenvalues();
    fromBlocks.insert(fromBlocks.end(), eig.data(), eig.data() + eig.size());
    sizes += basis.size();
  }
  ASSERT_EQ(sizes, h_.rows());
  std::sort(fromBlocks.begin(), fromBlocks.end());
  const Eigen::VectorXd whole = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(h_).eigenvalues();
  const double scale = whole.cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < whole.size(); ++k) {
    EXPECT_NEAR(fromBlocks[static_cast<std::size_t>(k)], whole[k], 1e-12 * scale) << k;
  }
}

// The supernodal factorisation's two sides: the grains nearer the axis than the median distance,
// and the others.
TEST_F(MirrorBlocks, SplitTheHalfPileInTwoByDistanceFromTheAxis) {
  const MirrorBasis basis(*mirror_, Parity::Symmetric);
  const std::vector<std::int8_t> sides = basis.sides();
  ASSERT_EQ(static_cast<Eigen::Index>(sides.size()), basis.size());
  const Eigen::MatrixXd p = basisMatrix(basis, h_.rows());
  double nearestFar = 1.0, farthestNear = 0.0;
  for (Eigen::Index q = 0; q < basis.size(); ++q) {
    Eigen::Index unknown = 0;
    p.col(q).cwiseAbs().maxCoeff(&unknown);
    double x = 0.0;
    for (std::size_t i = 0, g = 0; i < plan_.world.particles.size(); ++i) {
      if (plan_.world.particles.isFixed(i)) continue;
      if (static_cast<Eigen::Index>(2 * g) == unknown - unknown % 2) {
        x = std::abs(plan_.world.particles.position[i].x);
      }
      ++g;
    }
    (sides[static_cast<std::size_t>(q)] == 1 ? nearestFar : farthestNear) =
        sides[static_cast<std::size_t>(q)] == 1 ? std::min(nearestFar, x)
                                                : std::max(farthestNear, x);
  }
  EXPECT_LT(farthestNear, nearestFar);
  const auto ones = std::count(sides.begin(), sides.end(), 1);
  EXPECT_GT(ones, basis.size() / 4);
  EXPECT_LT(ones, 3 * basis.size() / 4);
}

// Why a large half pile is ordered by METIS (fill_ordering.hpp): on the L = 400 pile's symmetric
// block its factor holds 0.79 of AMD's entries (1.48e6 against 1.89e6).
TEST(FillOrdering, GivesTheHalfPileLessFillByNestedDissectionThanByMinimumDegree) {
  const RunPlan plan = paperPile(400);
  const ParticleStore& p = plan.world.particles;
  const auto mirror = MirrorSymmetry::find(p, 0.0);
  ASSERT_TRUE(mirror.has_value());
  const PileEnergy energy(p, plan.world.law, plan.world.gravity);
  VerletList list(plan.settings.skin);
  list.update(p);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(energy.dofs());
  const std::vector<char> touching =
      energy.pairsCloserThan(u, list.pairs(), 1e-6 * plan.settings.skin);
  HessianPattern h = energy.hessianPattern(list.pairs(), MirrorBasis(*mirror, Parity::Symmetric));
  energy.hessian(u, list.pairs(), h, {touching, plan.derived.linearStiffness});
  const Eigen::SparseMatrix<double>& block = h.lower;
  const auto entries = [&](FillOrdering kind) {
    const std::vector<int> order = fillOrdering(kind, static_cast<int>(block.rows()),
                                                block.outerIndexPtr(), block.innerIndexPtr());
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < sorted.size(); ++k) EXPECT_EQ(sorted[k], static_cast<int>(k));
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse(block.rows());
    std::copy(order.begin(), order.end(), inverse.indices().data());
    Eigen::SparseMatrix<double> permuted(block.rows(), block.cols());
    permuted.selfadjointView<Eigen::Lower>() =
        block.selfadjointView<Eigen::Lower>().twistedBy(inverse.inverse());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> f(
        permuted);
    EXPECT_EQ(f.info(), Eigen::Success);
    return static_cast<double>(f.matrixL().nestedExpression().nonZeros());
  };
  const double metis = entries(FillOrdering::NestedDissection);
  const double amd = entries(FillOrdering::MinimumDegree);
  EXPECT_LT(metis, 0.85 * amd) << metis << " against " << amd;
}

}  // namespace
}  // namespace granpile
