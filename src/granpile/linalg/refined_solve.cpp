#include "granpile/linalg/refined_solve.hpp"

#include <random>

namespace granpile {

Refined refine(const Eigen::SparseMatrix<double>& h, const Eigen::VectorXd& shift,
               const SparseCholesky& f, const Eigen::VectorXd& b, double tolerance,
               int maxIterations) {
  Refined out;
  out.x = Eigen::VectorXd::Zero(b.size());
  Eigen::VectorXd r = b;
  Eigen::VectorXd z = f.solve(r);
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  const double target = tolerance * b.norm();
  while (out.iterations < maxIterations) {
    ++out.iterations;
    Eigen::VectorXd& q = z;  // A p, in z's place (z is made anew from r below)
    q = h.selfadjointView<Eigen::Lower>() * p;
    if (shift.size() > 0) q += shift.cwiseProduct(p);
    const double curvature = p.dot(q);
    if (!(curvature > 0.0)) {
      out.indefinite = true;
      return out;
    }
    const double alpha = rz / curvature;
    out.x += alpha * p;
    r -= alpha * q;
    if (r.norm() <= target) {
      out.converged = true;
      return out;
    }
    z = f.solve(r);
    const double rzNext = r.dot(z);
    p = z + (rzNext / rz) * p;
    rz = rzNext;
  }
  return out;
}

std::optional<bool> definiteFromFactor(const Eigen::SparseMatrix<double>& h,
                                       const SparseCholesky& f, double tolerance, int maxIterations,
                                       long& iterations) {
  std::mt19937_64 random(20261218);  // the same b in every run
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd b(h.rows());
  for (Eigen::Index k = 0; k < b.size(); ++k) b[k] = uniform(random);
  const Refined r = refine(h, Eigen::VectorXd(), f, b, tolerance, maxIterations);
  iterations += r.iterations;
  if (r.indefinite) return false;
  if (r.converged) return true;
  return std::nullopt;
}

}  // namespace granpile
