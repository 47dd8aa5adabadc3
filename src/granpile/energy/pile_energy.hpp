#pragma once
/// PileEnergy: the total potential energy of a disk system under full gravity as a function of
/// the mobile particles' coordinates, with its exact gradient and sparse Hessian.
///
///   Pi(x) = sum_mobile m g (z_i - z_0) + sum_contacts U(delta_ij),   delta = r_i + r_j - |x_j -
///   x_i|
///
/// The unknowns are the displacements u = (ux_0, uz_0, ux_1, uz_1, ...) of the mobile particles
/// (in index order) from the positions at construction, X; fixed particles stay at X. A pair's
/// separation is (X_j - X_i) + (u_j - u_i): the lattice part is a constant, and the small part
/// keeps its precision. With absolute coordinates a grain 50 d0 from the origin sits on a grid
/// of about 1e-17 m, which for overlaps of 1e-4 d0 caps the force residual near 2e-9 of a weight,
/// and even |d| ~ d0 itself only has 1e-19 m. In this form, with the overlap computed from the
/// small terms (pile_energy.cpp), the residual falls to the round-off of the forces themselves. For
/// a contact with unit normal n (i to j), distance r, force f = U'(delta) and tangent stiffness k =
/// U''(delta), d delta/d x_j = -n and
///   d^2 Pi / d x_j^2 = k n n^T - (f/r)(I - n n^T) = -d^2 Pi / d x_i d x_j = d^2 Pi / d x_i^2.
/// The second term (the "geometric" stiffness) is negative: compressed contacts soften sideways,
/// which is how the saddles of a pile arise. Only the elastic part of the law counts: the static
/// state does not depend on the dashpot.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "granpile/contact/contact_law.hpp"
#include "granpile/core/index_pair.hpp"
#include "granpile/core/pair_blocks.hpp"
#include "granpile/energy/mirror_symmetry.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// The lower triangle of a Hessian whose pattern holds the whole diagonal and every candidate
/// pair, touching or not, so that it changes only with the neighbour list; each 2x2 block's
/// place in the value array is found once, and refilling the values is one pass over the pairs.
/// The same for the block P^T H P of a mirror basis (mirror_symmetry.hpp), written straight from
/// the pairs: each block entry then has a factor, and the whole H, with the maps of its
/// projection, is never stored.
struct HessianPattern {
  HessianPattern() = default;
  ~HessianPattern() = default;
  HessianPattern(const HessianPattern&) = default;
  HessianPattern& operator=(const HessianPattern&) = default;
  /// Eigen 3.4's SparseMatrix has no move operations, so these swap it instead of copying it.
  HessianPattern(HessianPattern&& other) noexcept { *this = std::move(other); }
  HessianPattern& operator=(HessianPattern&& other) noexcept {
    lower.swap(other.lower);
    pairSlot = std::move(other.pairSlot);
    selfSlot = std::move(other.selfSlot);
    pairFactor = std::move(other.pairFactor);
    selfFactor = std::move(other.selfFactor);
    partStart = std::move(other.partStart);
    partPairs = std::move(other.partPairs);
    return *this;
  }

  Eigen::SparseMatrix<double> lower;  ///< the values (lower triangle, compressed)
  std::vector<std::array<int, 4>>
      pairSlot;  ///< pair k: its block's 4 values, or -1 (a fixed grain)
  std::vector<std::array<int, 3>> selfSlot;  ///< mobile grain k: (0,0), (1,0), (1,1)
  /// For P^T H P: each slot's factor (the basis's signs, 2 where both ends of an entry off H's
  /// diagonal are one coordinate), a slot -1 where its entry lands nowhere. Empty for H itself.
  std::vector<std::array<std::int8_t, 4>> pairFactor;
  std::vector<std::array<std::int8_t, 3>> selfFactor;
  /// The values cut into parts that threads write at once (PileEnergy::hessian): part p holds
  /// the entries [partStart[p], partStart[p + 1]), and the pairs [partPairs[p][0],
  /// partPairs[p][1]) of the list hold every pair that writes there, in the list's order.
  std::vector<int> partStart;
  std::vector<std::array<std::size_t, 2>> partPairs;
  /// Whether this is a mirror block's storage (every mobile grain has its factors; a block
  /// without candidate pairs has no pair factors).
  bool isMirrorBlock() const { return !selfFactor.empty(); }
};

/// Pairs that a Newton step holds closed although they are open: each held pair whose overlap
/// delta is not positive acts as a linear spring of `stiffness` at zero overlap (force
/// stiffness * delta, which pulls a gap shut), so that the step sees the contacts a start expects.
struct HeldPairs {
  std::span<const char> held;  ///< per candidate pair, non-zero where held (empty: none)
  double stiffness = 0.0;      ///< N/m
};

/// Pi, grad Pi and the Hessian of one disk system.
class PileEnergy {
 public:
  /// `law` must be a disk law (its dashpot is ignored); throws InputError for AreaLaw.
  PileEnergy(const ParticleStore& particles, const ContactLaw& law, double gravity);

  /// Number of unknowns: twice the mobile particles.
  Eigen::Index dofs() const { return static_cast<Eigen::Index>(2 * mobile_.size()); }
  /// Writes X + u into the particles' positions (for the neighbour list and the outputs).
  void place(const Eigen::VectorXd& u, ParticleStore& p) const;
  /// The mass of each unknown (m_i twice), for scaling.
  const Eigen::VectorXd& masses() const { return mass_; }
  /// Per unknown, 0 where its grain lies left of the mobile grains' median x and 1 elsewhere:
  /// the sides of the factorisation's split (supernodal_halves.hpp), mirror images in a
  /// symmetric pile.
  std::vector<std::int8_t> sides() const;

  /// Pi at displacements u, over the listed candidate pairs, J (relative to Pi at u = 0 for
  /// gravity, so that small changes keep their digits).
  double energy(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                const HeldPairs& held = {}) const;
  /// grad Pi = minus the net forces on the mobile particles, N (with `held`: of Pi plus the
  /// held pairs' springs).
  Eigen::VectorXd gradient(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                           const HeldPairs& held = {}) const;
  /// The Hessian's storage for one list of candidate pairs (see HessianPattern).
  HessianPattern hessianPattern(std::span<const IndexPair> pairs) const;
  /// The storage of the block P^T H P of `basis` (unknowns: its coordinates) for these pairs.
  HessianPattern hessianPattern(std::span<const IndexPair> pairs, const MirrorBasis& basis) const;
  /// Points the slots of `h`, a block's storage for these pairs, at `basis`'s block in the
  /// pattern it holds (both parities' blocks have one pattern, mirror_symmetry.hpp); throws
  /// std::logic_error where an entry has no place in it.
  void placeBlocks(std::span<const IndexPair> pairs, const MirrorBasis& basis,
                   HessianPattern& h) const;
  /// Writes the exact Hessian of Pi, N/m, or its mirror block, into `h`, built by hessianPattern
  /// for these `pairs` (with `held`: of Pi plus the held pairs' springs). Each entry is summed
  /// over the pairs in the list's order, by the one thread that holds its part of the values:
  /// the same bits on any number of threads (a pair and its mirror image add to the same
  /// entries, so the pair blocks of the energy and the gradient do not apply).
  void hessian(const Eigen::VectorXd& u, std::span<const IndexPair> pairs, HessianPattern& h,
               const HeldPairs& held = {}) const;
  /// The lower triangle of H's principal block on the unknowns of the particles i with
  /// localGrain[i] >= 0 (particle i's ux and uz at 2 localGrain[i] and 2 localGrain[i] + 1, for
  /// `grains` local grains), from these pairs (all pairs of those particles, for the whole block).
  Eigen::SparseMatrix<double> localHessian(const Eigen::VectorXd& u,
                                           std::span<const IndexPair> pairs,
                                           std::span<const int> localGrain, int grains) const;
  /// The first unknown (ux; uz follows) of particle i, or -1 where it is fixed.
  long unknownOf(std::size_t particle) const { return unknown_[particle]; }
  /// Per pair: non-zero where the gap is below `gap` (overlapping pairs included).
  std::vector<char> pairsCloserThan(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                                    double gap) const;

 private:
  // fn(block, pair index, n, distance, elastic force, tangent stiffness, energy) for every
  // overlap and every held pair; onGap(pair index, delta) for the others. The blocks' pairs
  // touch grains of their own block and the next alone (core/pair_blocks.hpp): the even blocks
  // run at once, then the odd ones, so fn may add to both grains' entries. The blocks depend on
  // the list alone, so the sums do not depend on the thread count.
  template <class Fn, class OnGap>
  void forEachPair(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                   const HeldPairs& held, const PairBlocks& blocks, Fn&& fn, OnGap&& onGap) const;
  template <class Fn>
  void forEachContact(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                      const HeldPairs& held, const PairBlocks& blocks, Fn&& fn) const {
    forEachPair(u, pairs, held, blocks, fn, [](std::size_t, double) {});
  }
  // fn(block, k, ...) and onGap(k, delta) for the pairs [first, end) of the list, in order.
  template <class Fn, class OnGap>
  void visitPairs(const Eigen::VectorXd& u, std::span<const IndexPair> pairs, const HeldPairs& held,
                  std::size_t first, std::size_t end, std::size_t block, Fn&& fn,
                  OnGap&& onGap) const;
  // Cuts h's values into parts for hessian(), once its slots are set.
  void cutIntoParts(std::span<const IndexPair> pairs, HessianPattern& h) const;
  // fn(isPair, grain or pair index, m, (row, column)) for the m-th whole-H lower entry of each
  // mobile grain's own block and of each pair block between two mobile grains.
  template <class Fn>
  void forEachBlockEntry(std::span<const IndexPair> pairs, Fn&& fn) const;
  // A Verlet list's blocks, or one block below kMinParallelLoop pairs or for another list.
  PairBlocks blocksOf(std::span<const IndexPair> pairs) const;
  Vec2 displacement(const Eigen::VectorXd& u, std::size_t i) const;

  ContactLaw law_;
  double gravity_;
  std::vector<Vec2> reference_;  // X, every particle
  std::vector<double> radius_;
  std::vector<std::size_t> mobile_;  // particle index of unknown pair k
  std::vector<long> unknown_;        // first unknown of particle i, or -1 when fixed
  Eigen::VectorXd mass_;
};

}  // namespace granpile
