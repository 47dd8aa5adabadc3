#pragma once
/// MirrorSymmetry: a disk system that is its own mirror image about the vertical axis x = 0, and
/// the displacements of either parity under that mirror.
///
/// The paper's piles are such systems: equal disks in layers centred on one axis. Let R map the
/// displacement u_i of each grain i to (-ux, uz) at its image. At a symmetric state the gradient
/// of the energy is symmetric (R g = g) and the Hessian commutes with R, so H is block diagonal
/// in the symmetric displacements (R u = u) and the antisymmetric ones (R u = -u), each block
/// about half of H. Newton's steps from a symmetric state then stay symmetric, so they can be
/// solved on the symmetric block alone, and H is positive definite exactly when both blocks are
/// (relax/newton_relax.hpp). A factorisation of half the unknowns takes well under half the work
/// of the whole.
///
/// The unknowns are those of PileEnergy: (ux, uz) of each mobile particle, in index order.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "granpile/particles/particle_store.hpp"

namespace granpile {

enum class Parity {
  Symmetric,      ///< R u = u: the image of (ux, uz) is (-ux, uz)
  Antisymmetric,  ///< R u = -u: the image of (ux, uz) is (ux, -uz)
};

class MirrorSymmetry {
 public:
  /// The mirror map of `particles`, when all are disks and each has an image of the same radius
  /// and mass, fixed or mobile as it is: a fixed one exactly at (-x, z), bit for bit, a mobile one
  /// within `tolerance` (m) of it. None otherwise.
  static std::optional<MirrorSymmetry> find(const ParticleStore& particles, double tolerance);

  /// Moves the mobile disks onto exact images of each other: a pair to the mean of one position
  /// and the other's image, a disk that is its own image onto the axis.
  void symmetrise(ParticleStore& particles) const;

  /// The mobile grain (PileEnergy's numbering) that is the image of mobile grain g.
  std::size_t image(std::size_t g) const { return image_[g]; }
  std::size_t grains() const { return image_.size(); }
  /// The mobile grains' x positions (at find), m.
  const std::vector<double>& x() const { return x_; }

 private:
  std::vector<std::uint32_t> particle_;  // the particle of mobile grain g
  std::vector<std::uint32_t> image_;     // the image of mobile grain g
  std::vector<double> x_;
};

/// The displacements of one parity as coordinates y, u = P y. Each pair of images (a < b) has
/// a's two unknowns, with b's set to their image (or its negative); a grain on the axis has the
/// one unknown its parity leaves free (uz symmetric, ux antisymmetric). P's entries are +-1, so
/// P^T H P is the block of H in these displacements, and P^T M P is diagonal for a diagonal M.
class MirrorBasis {
 public:
  MirrorBasis(const MirrorSymmetry& mirror, Parity parity);

  Eigen::Index size() const { return size_; }
  /// P^T v.
  Eigen::VectorXd reduce(const Eigen::VectorXd& v) const;
  /// P y.
  Eigen::VectorXd expand(const Eigen::VectorXd& y) const;
  /// The diagonal of P^T diag(m) P.
  Eigen::VectorXd reduceDiagonal(const Eigen::VectorXd& m) const;
  /// Per coordinate, 0 for the grains nearer the axis than the median pair of images and 1 for
  /// the others: two halves of the half pile for the supernodal factorisation's split.
  std::vector<std::int8_t> sides() const;

  /// Where H's lower-triangle entry (r, c) lands in P^T H P's lower triangle, (column, row),
  /// and its factor there (the signs, times 2 off H's diagonal where both ends are one
  /// coordinate); column -1 where it lands nowhere. Each entry with its transpose lands on
  /// (A, B) and (B, A), A and B the coordinates of r and c.
  /// (Inline: the pattern's build asks it three times per entry of H.)
  std::pair<std::pair<int, int>, std::int8_t> target(Eigen::Index r, Eigen::Index c) const {
    // In the lower triangle once at (max, min), twice on the diagonal where A = B but r != c.
    const int a = coordinate_[static_cast<std::size_t>(r)];
    const int b = coordinate_[static_cast<std::size_t>(c)];
    if (a < 0 || b < 0) return {{-1, -1}, 0};
    const int factor = sign_[static_cast<std::size_t>(r)] * sign_[static_cast<std::size_t>(c)] *
                       (a == b && r != c ? 2 : 1);
    return {{std::min(a, b), std::max(a, b)}, static_cast<std::int8_t>(factor)};
  }

 private:
  Eigen::Index size_ = 0;
  std::vector<int> coordinate_;    // per unknown: its coordinate in y, or -1
  std::vector<std::int8_t> sign_;  // per unknown: its entry in P
  std::vector<double> distance_;   // per coordinate: |x| of its grains
};

}  // namespace granpile
