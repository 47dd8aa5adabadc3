#include "granpile/integrate/gear5_stability.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "granpile/integrate/gear5.hpp"

namespace granpile {

double gearSpectralRadius(double omegaDt, double dampingDt) {
  using Matrix = Eigen::Matrix<double, 6, 6>;
  Matrix predictor = Matrix::Zero();  // r_j <- sum_k binomial(k, j) r_k
  for (int k = 0; k < 6; ++k) {
    double binomial = 1.0;
    for (int j = 0; j <= k; ++j) {
      predictor(j, k) = binomial;
      binomial = binomial * (k - j) / (j + 1);
    }
  }
  Eigen::Matrix<double, 6, 1> corrector;
  for (int k = 0; k < 6; ++k) corrector[k] = Gear5::kCorrector[static_cast<std::size_t>(k)];
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Zero();
  weights[0] = -0.5 * omegaDt * omegaDt;
  weights[1] = -0.5 * dampingDt;
  weights[2] = -1.0;
  const Matrix step = (Matrix::Identity() + corrector * weights.transpose()) * predictor;
  return step.eigenvalues().cwiseAbs().maxCoeff();
}

bool gearStepIsStable(double omega, double damping, double dt) {
  if (omega * dt > kGearStabilityLimit) return false;
  return gearSpectralRadius(omega * dt, damping * dt) <=
         gearSpectralRadius(omega * dt, 0.0) + 1e-12;
}

double largestStableGearStep(double omega, double damping, double upTo) {
  if (gearStepIsStable(omega, damping, upTo)) return upTo;
  double stable = 0.0, unstable = upTo;
  for (int k = 0; k < 60; ++k) {
    const double middle = 0.5 * (stable + unstable);
    (gearStepIsStable(omega, damping, middle) ? stable : unstable) = middle;
  }
  return stable;
}

}  // namespace granpile
