#include "granpile/relax/minimum_check.hpp"

#include "granpile/energy/pile_energy.hpp"
#include "granpile/linalg/sparse_cholesky.hpp"

namespace granpile {

bool isEnergyMinimum(const PileSystem& system) {
  const World& w = system.world;
  const PileEnergy energy(w.particles, w.law, w.gravity);
  const std::span<const IndexPair> pairs = system.neighbors.pairs();
  HessianPattern h = energy.hessianPattern(pairs);
  energy.hessian(Eigen::VectorXd::Zero(energy.dofs()), pairs, h);
  SparseCholesky factor(choleskyKindFor(energy.dofs()));
  factor.analyse(h.lower, energy.sides());
  return factor.factorise(h.lower);
}

}  // namespace granpile
