#include "granpile/analysis/ensemble_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granpile {

void EnsembleProfile::add(const ParticleStore& p, const PileAnalysis& a) {
  if (count_ == 0) {
    layer_.assign(p.layer.begin(), p.layer.end());
    meanX_.assign(p.size(), 0.0);
    mean_.assign(p.size(), {});
    squares_.assign(p.size(), {});
  }
  if (p.size() != layer_.size() || !std::equal(layer_.begin(), layer_.end(), p.layer.begin())) {
    throw std::invalid_argument("a realisation with other grains than the ensemble's");
  }
  ++count_;
  const auto n = static_cast<double>(count_);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Stress2& s = a.stress[i];
    const PrincipalStress& q = a.principal[i];
    const std::array<double, kEnsembleQuantities.size()> value = {s.xx,  s.zz,  s.xz,    s.zx,
                                                                  q.max, q.min, q.phiDeg};
    meanX_[i] += (a.X[i] - meanX_[i]) / n;
    for (std::size_t k = 0; k < value.size(); ++k) {
      const double before = mean_[i][k];
      mean_[i][k] += (value[k] - before) / n;
      squares_[i][k] += (value[k] - before) * (value[k] - mean_[i][k]);
    }
  }
}

EnsembleStat EnsembleProfile::stat(std::size_t i, std::size_t q) const {
  const auto n = static_cast<double>(count_);
  const double sd = count_ > 1 ? std::sqrt(squares_[i][q] / (n - 1.0)) : 0.0;
  return {mean_[i][q], sd, sd / std::sqrt(n)};
}

}  // namespace granpile
