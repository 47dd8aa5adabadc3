#include "granpile/relax/local_relax.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "granpile/core/cell_grid.hpp"

namespace granpile {
namespace {

constexpr double kSufficientDecrease = 1e-4;  // Armijo's constant
constexpr int kMaxHalvings = 30;
constexpr double kShiftGrow = 4.0;
constexpr int kMaxShifts = 40;  // 4^40 times the shift's scale: the block has no definite shift

}  // namespace

LocalRelaxResult relaxAround(const PileEnergy& energy, std::span<const IndexPair> pairs,
                             std::span<const std::size_t> changed,
                             const std::vector<Vec2>& positions, const LocalRelaxSettings& settings,
                             Eigen::VectorXd& u) {
  LocalRelaxResult result;
  std::vector<Vec2> centres;  // the changed pairs' grains
  for (const std::size_t k : changed) {
    centres.push_back(positions[pairs[k].i]);
    centres.push_back(positions[pairs[k].j]);
  }
  const CellGrid grid(centres, settings.radius);
  std::vector<int> localGrain(positions.size(), -1);
  std::vector<long> unknown;  // each local grain's first unknown
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (energy.unknownOf(i) < 0) continue;
    bool near = false;
    grid.near(positions[i], [&](std::size_t) { near = true; });
    if (!near) continue;
    localGrain[i] = static_cast<int>(unknown.size());
    unknown.push_back(energy.unknownOf(i));
  }
  result.grains = static_cast<long>(unknown.size());
  if (unknown.empty()) return result;
  // The region's pairs: every term of the energy that depends on its grains.
  std::vector<IndexPair> local;
  for (const IndexPair q : pairs) {
    if (localGrain[q.i] >= 0 || localGrain[q.j] >= 0) local.push_back(q);
  }
  const auto n = static_cast<Eigen::Index>(2 * unknown.size());
  const auto gather = [&](const Eigen::VectorXd& full) {
    Eigen::VectorXd v(n);
    for (std::size_t l = 0; l < unknown.size(); ++l) {
      v.segment<2>(static_cast<Eigen::Index>(2 * l)) = full.segment<2>(unknown[l]);
    }
    return v;
  };
  const Eigen::VectorXd mass = gather(energy.masses());
  double pi = energy.energy(u, local);
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> factor;
  Eigen::VectorXd trial = u;
  while (true) {
    const Eigen::VectorXd g = gather(energy.gradient(u, local));
    result.residual = 0.0;
    for (Eigen::Index k = 0; k < n; k += 2) {
      result.residual =
          std::max(result.residual, std::hypot(g[k], g[k + 1]) / (mass[k] * settings.gravity));
    }
    if (result.residual < settings.tolerance || result.iterations >= settings.maxIterations) break;
    // The smallest shift mu in 0, shiftScale, 4 shiftScale, ... that makes the block definite.
    Eigen::SparseMatrix<double> h =
        energy.localHessian(u, local, localGrain, static_cast<int>(unknown.size()));
    const Eigen::VectorXd diagonal = h.diagonal();  // the pattern holds the whole diagonal
    double mu = 0.0;
    for (int shifts = 0;; ++shifts) {
      h.diagonal() = diagonal + mu * mass;
      factor.compute(h);
      if (factor.info() == Eigen::Success) break;
      if (shifts == kMaxShifts) return result;
      mu = mu == 0.0 ? settings.shiftScale : mu * kShiftGrow;
    }
    const Eigen::VectorXd d = -factor.solve(g);
    const double slope = g.dot(d);
    double t = std::min(1.0, settings.maxStep / d.cwiseAbs().maxCoeff());
    bool lowered = false;
    for (int halvings = 0; halvings <= kMaxHalvings && !lowered; ++halvings, t *= 0.5) {
      for (std::size_t l = 0; l < unknown.size(); ++l) {
        trial.segment<2>(unknown[l]) =
            u.segment<2>(unknown[l]) + t * d.segment<2>(static_cast<Eigen::Index>(2 * l));
      }
      const double e = energy.energy(trial, local);
      // Near the solution the energy change is below its round-off: the full step is then taken.
      const bool flat = halvings == 0 && std::abs(e - pi) <= 1e-10 * std::abs(pi);
      if (e <= pi + kSufficientDecrease * t * slope || flat) {
        lowered = true;
        pi = e;
      }
    }
    if (!lowered) break;
    for (const long k : unknown) u.segment<2>(k) = trial.segment<2>(k);
    ++result.iterations;
  }
  return result;
}

}  // namespace granpile
