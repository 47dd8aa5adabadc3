#pragma once
/// The ensemble of a disordered pile's realisations, grain by grain: the mean, standard
/// deviation and standard error of each grain's dimensionless stresses over the realisations,
/// and its mean X. Realisations are added in seed order, so that the result does not depend on
/// how they were spread over threads or processes.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace granpile {

/// The quantities averaged, in ensemble_rows.csv's order.
inline constexpr std::array<const char*, 7> kEnsembleQuantities = {"Sxx",  "Szz",  "Sxz", "Szx",
                                                                   "Smax", "Smin", "phi"};

/// Mean, standard deviation (n - 1 in the denominator) and standard error of one quantity.
struct EnsembleStat {
  double mean = 0.0;
  double sd = 0.0;
  double se = 0.0;
};

/// One grain's values in one realisation, in kEnsembleQuantities' order.
using EnsembleValues = std::array<double, kEnsembleQuantities.size()>;

class EnsembleProfile {
 public:
  /// Adds one realisation: each grain's layer, lattice site, X and values. Every realisation
  /// must have the same grains on the same sites (throws std::invalid_argument otherwise).
  void add(std::span<const std::int32_t> layers, std::span<const std::int32_t> sites,
           std::span<const double> X, std::span<const EnsembleValues> values);

  long realisations() const { return count_; }  ///< added so far
  std::size_t grains() const { return layer_.size(); }
  int layer(std::size_t i) const { return layer_[i]; }  ///< grain i's layer (row)
  int site(std::size_t i) const { return site_[i]; }    ///< its lattice site in the layer
  double meanX(std::size_t i) const { return meanX_[i]; }
  /// Quantity `q` (index into kEnsembleQuantities) of grain i.
  EnsembleStat stat(std::size_t i, std::size_t q) const;

 private:
  long count_ = 0;
  std::vector<int> layer_, site_;
  std::vector<double> meanX_;
  // Welford's running mean and sum of squared deviations, per grain and quantity.
  std::vector<EnsembleValues> mean_, squares_;
};

}  // namespace granpile
