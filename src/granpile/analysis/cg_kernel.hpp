#pragma once
/// The coarse-graining kernels phi(r) of coarse_grain.hpp: normalised, integral phi dA = 1 over
/// the plane, zero beyond a cutoff c, and their integral along a straight line in closed form.
///
///   gauss:     phi = A [exp(-r^2 / (2 w^2)) - exp(-c^2 / (2 w^2))] for r < c = 3 w, shifted to
///              reach 0 at the cutoff continuously (A normalises it);
///   lucy:      phi = 5/(pi c^2) (1 + 3 r/c) (1 - r/c)^3 for r < c = 2 w (Lucy's polynomial,
///              smooth to its second derivative at the cutoff);
///   heaviside: phi = 1/(pi c^2) for r < c = w.
///
/// along(h, t1, t2) = integral from t1 to t2 of phi(sqrt(h^2 + t^2)) dt: the kernel along a line
/// that passes the point at distance h, between the line's coordinates t1 and t2 (t = 0 at the
/// foot of the perpendicular). It is what a branch vector's line integral needs (Goldhirsch,
/// Granular Matter 12, 239 (2010); Weinhart et al., Granular Matter 14, 289 (2012)).

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granpile {

/// Which kernel.
enum class CgKernelKind { Gauss, Lucy, Heaviside };

class CgKernel {
 public:
  /// The kernel of width `width` (m).
  CgKernel(CgKernelKind kind, double width) : kind_(kind), width_(width) {
    switch (kind) {
      case CgKernelKind::Gauss: {
        cutoff_ = 3.0 * width;
        edge_ = std::exp(-0.5 * cutoff_ * cutoff_ / (width * width));
        scale_ = 1.0 / (std::numbers::pi *
                        (2.0 * width * width * (1.0 - edge_) - cutoff_ * cutoff_ * edge_));
        break;
      }
      case CgKernelKind::Lucy:
        cutoff_ = 2.0 * width;
        scale_ = 5.0 / (std::numbers::pi * cutoff_ * cutoff_);
        break;
      case CgKernelKind::Heaviside:
        cutoff_ = width;
        scale_ = 1.0 / (std::numbers::pi * cutoff_ * cutoff_);
        break;
    }
  }

  CgKernelKind kind() const { return kind_; }
  double width() const { return width_; }    ///< w, m
  double cutoff() const { return cutoff_; }  ///< c, m: phi = 0 from here on

  /// phi at distance^2 `r2`, 1/m^2.
  double at(double r2) const {
    if (r2 >= cutoff_ * cutoff_) return 0.0;
    switch (kind_) {
      case CgKernelKind::Gauss:
        return scale_ * (std::exp(-0.5 * r2 / (width_ * width_)) - edge_);
      case CgKernelKind::Lucy: {
        const double x = std::sqrt(r2) / cutoff_;
        const double rest = 1.0 - x;
        return scale_ * (1.0 + 3.0 * x) * rest * rest * rest;
      }
      case CgKernelKind::Heaviside:
        return scale_;
    }
    return 0.0;
  }

  /// The integral of phi along the line at distance h from t1 to t2 (t1 <= t2), 1/m.
  double along(double h, double t1, double t2) const {
    if (h >= cutoff_) return 0.0;
    const double reach = std::sqrt(cutoff_ * cutoff_ - h * h);  // the support's half chord
    const double a = std::max(t1, -reach), b = std::min(t2, reach);
    if (a >= b) return 0.0;
    switch (kind_) {
      case CgKernelKind::Gauss: {
        const double s = std::numbers::sqrt2 * width_;
        return scale_ * (std::exp(-0.5 * h * h / (width_ * width_)) * 0.5 *
                             std::sqrt(std::numbers::pi) * s * (std::erf(b / s) - std::erf(a / s)) -
                         edge_ * (b - a));
      }
      case CgKernelKind::Lucy:
        return scale_ * (lucyPrimitive(h, b) - lucyPrimitive(h, a));
      case CgKernelKind::Heaviside:
        return scale_ * (b - a);
    }
    return 0.0;
  }

 private:
  // A primitive in t of (1 + 3x)(1 - x)^3 = 1 - 6x^2 + 8x^3 - 3x^4, x = sqrt(h^2 + t^2)/c:
  // the x^3 term through integral (h^2 + t^2)^(3/2) dt
  //   = t (2 t^2 + 5 h^2) sqrt(t^2 + h^2) / 8 + (3/8) h^4 asinh(t/h).
  double lucyPrimitive(double h, double t) const {
    const double c = cutoff_, h2 = h * h, t2 = t * t;
    const double r = std::sqrt(h2 + t2);
    const double cube =
        t * (2.0 * t2 + 5.0 * h2) * r / 8.0 + (h > 0.0 ? 0.375 * h2 * h2 * std::asinh(t / h) : 0.0);
    const double square = h2 * t + t2 * t / 3.0;
    const double fourth = h2 * h2 * t + 2.0 * h2 * t2 * t / 3.0 + t2 * t2 * t / 5.0;
    return t - 6.0 * square / (c * c) + 8.0 * cube / (c * c * c) - 3.0 * fourth / (c * c * c * c);
  }

  CgKernelKind kind_;
  double width_;
  double cutoff_ = 0.0;
  double scale_ = 0.0;
  double edge_ = 0.0;  // gauss: exp(-c^2 / (2 w^2)), the shift
};

}  // namespace granpile
