#pragma once
/// Friction: the Cundall-Strack tangential spring with Coulomb's limit, and rolling resistance.
///
/// Tangential force (Cundall & Strack, Geotechnique 29, 47 (1979)), in 2D a scalar along
/// t = (-n_z, n_x), n from i to j. The spring xi of a contact accumulates the relative tangential
/// motion of the contact points, v_t = (v_j - v_i).t - (omega_i r_i + omega_j r_j), and
///   F_t = -k_t xi - gamma_t v_t        (on j, along t; -F_t t on i),
/// limited to |F_t| <= mu |F_n|: where the trial force exceeds it, the spring is reset to
///   xi = -(mu |F_n| sign(F_t) + gamma_t v_t) / k_t,
/// so that |F_t| = mu |F_n| (the contact slides). Where the model leaves a choice this follows
/// LAMMPS's `pair granular ... tangential linear_history`
/// (its pair_granular documentation): the limit takes the total normal force, dashpot
/// included, in absolute value; v_t uses the full radii, the torque's lever arm is r - delta/2 (the
/// contact point); xi starts at 0 when a contact forms and is dropped when it opens. k_t = ratio *
/// K_n, with K_n = dF_n/d(delta) of the elastic normal force: constant for the linear law, (3/2) k
/// sqrt(delta) for Hertz (the Mindlin form, k_t proportional to the contact radius), (E/l) |chord|
/// for polygons.
///
/// Rolling resistance: the elastic-plastic spring of Ai et al. (Powder Technol. 206, 269
/// (2011), "type C", without its viscous part). Its spring s accumulates the relative rotation
/// theta_i - theta_j, and the torque on i
///   M = -k_r s,      k_r = 2.25 K_n mu_r^2 R*^2 (their Eq. 14),   R* = r_i r_j / (r_i + r_j),
/// is limited to |M| <= mu_r R* |F_n| in the same way; j takes -M: a pure couple.

#include <cmath>

namespace granpile {

/// One contact's springs: its history, kept from step to step while it stays closed.
struct ContactSpring {
  double tangential = 0.0;  ///< xi, m: the accumulated relative tangential displacement
  double rolling = 0.0;     ///< s, rad: the accumulated relative rotation theta_i - theta_j
};

/// A spring's force (or torque) after one update, and whether it was limited.
struct SpringForce {
  double force = 0.0;   ///< N (rolling: N m)
  double spring = 0.0;  ///< the spring after the update
  double energy = 0.0;  ///< J, stored in the spring
  bool slip = false;    ///< the force is at its limit (the contact slides or rolls)
};

/// The friction of every contact: Coulomb friction and rolling resistance.
struct Friction {
  double coefficient = 0.0;           ///< mu: |F_t| <= mu |F_n|
  double stiffnessRatio = 2.0 / 7.0;  ///< k_t / K_n
  double damping = 0.0;               ///< gamma_t, N s/m
  double rollingCoefficient = 0.0;    ///< mu_r: |M| <= mu_r R* |F_n|
  /// A |F| within this fraction of its limit counts as at the limit when the springs are only
  /// read (a state check, the outputs), where rounding puts a just-reset spring either side.
  static constexpr double kSlipTolerance = 1e-9;

  /// Whether contacts carry tangential forces or rolling torques (and disks turn).
  bool active() const { return coefficient > 0.0 || rollingCoefficient > 0.0; }

  /// The tangential force of a contact whose spring was `spring` and moved by `motion` (m) since,
  /// at tangential velocity `vt`, normal stiffness `normalStiffness` and normal force `fn`.
  SpringForce tangential(double spring, double motion, double vt, double normalStiffness,
                         double fn) const {
    const double kt = stiffnessRatio * normalStiffness;
    return limited(spring + motion, kt, damping * vt, coefficient * std::abs(fn));
  }
  /// The rolling torque on i of a contact whose rolling spring was `spring` and turned by
  /// `turn` (rad) since, with reduced radius `reducedRadius`.
  SpringForce rolling(double spring, double turn, double normalStiffness, double reducedRadius,
                      double fn) const {
    const double lever = rollingCoefficient * reducedRadius;
    const double kr = 2.25 * normalStiffness * lever * lever;
    return limited(spring + turn, kr, 0.0, lever * std::abs(fn));
  }

 private:
  // -k x - d, and the spring reset so that the force is the limit where it would exceed it.
  static SpringForce limited(double x, double k, double dashpot, double limit) {
    SpringForce out{-k * x - dashpot, x, 0.0, false};
    if (std::abs(out.force) > limit) {
      out.force = std::copysign(limit, out.force);
      out.spring = k > 0.0 ? -(out.force + dashpot) / k : 0.0;
      out.slip = true;
    } else {
      out.slip = std::abs(out.force) >= (1.0 - kSlipTolerance) * limit && limit > 0.0;
    }
    out.energy = 0.5 * k * out.spring * out.spring;
    return out;
  }
};

/// The same friction without its tangential dashpot: the elastic part.
inline Friction withoutDamping(Friction f) {
  f.damping = 0.0;
  return f;
}

}  // namespace granpile
