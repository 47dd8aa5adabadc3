#include "granpile/analysis/ensemble_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granpile {

void EnsembleProfile::add(std::span<const std::int32_t> layers, std::span<const std::int32_t> sites,
                          std::span<const double> X, std::span<const EnsembleValues> values) {
  const std::size_t grains = layers.size();
  if (count_ == 0) {
    layer_.assign(layers.begin(), layers.end());
    site_.assign(sites.begin(), sites.end());
    meanX_.assign(grains, 0.0);
    mean_.assign(grains, {});
    squares_.assign(grains, {});
  }
  if (grains != layer_.size() || sites.size() != grains || X.size() != grains ||
      values.size() != grains || !std::equal(layer_.begin(), layer_.end(), layers.begin()) ||
      !std::equal(site_.begin(), site_.end(), sites.begin())) {
    throw std::invalid_argument("a realisation with other grains than the ensemble's");
  }
  ++count_;
  const auto n = static_cast<double>(count_);
  for (std::size_t i = 0; i < grains; ++i) {
    meanX_[i] += (X[i] - meanX_[i]) / n;
    for (std::size_t k = 0; k < values[i].size(); ++k) {
      const double before = mean_[i][k];
      mean_[i][k] += (values[i][k] - before) / n;
      squares_[i][k] += (values[i][k] - before) * (values[i][k] - mean_[i][k]);
    }
  }
}

EnsembleStat EnsembleProfile::stat(std::size_t i, std::size_t q) const {
  const auto n = static_cast<double>(count_);
  const double sd = count_ > 1 ? std::sqrt(squares_[i][q] / (n - 1.0)) : 0.0;
  return {mean_[i][q], sd, sd / std::sqrt(n)};
}

}  // namespace granpile
