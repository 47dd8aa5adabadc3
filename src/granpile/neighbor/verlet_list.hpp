#pragma once
/// Half Verlet list built with a cell list: O(N) per rebuild.
///
/// Every pair (i < j) whose surfaces are closer than `skin` is listed, except pairs of two
/// immobile particles (they exert no force on each other that matters). The list stays valid
/// while no particle has moved more than skin/2 since the build: two particles can then close
/// a gap of at most `skin`. needsRebuild() checks exactly that.
///
/// With friction each listed pair carries its contact's springs (contact/friction.hpp): a
/// rebuild finds every pair of the old list in the new one (both sorted by i, then j) and keeps
/// its springs, so that a contact's history does not depend on when the list was rebuilt. A pair
/// that leaves the list is farther apart than the skin, so out of contact, its springs 0.

#include <span>
#include <vector>

#include "granpile/contact/friction.hpp"
#include "granpile/core/index_pair.hpp"
#include "granpile/core/pair_blocks.hpp"
#include "granpile/particles/particle_store.hpp"

namespace granpile {

/// Cell-list-built half neighbour list with a Verlet skin.
class VerletList {
 public:
  /// `skin`: extra gap (m) beyond contact that a pair may have and still be listed;
  /// `keepsSprings`: the pairs carry their contacts' springs (friction).
  explicit VerletList(double skin, bool keepsSprings = false);

  /// Rebuilds the list from the particles' current positions.
  void build(const ParticleStore& particles);
  /// True when some particle moved more than skin/2 since the last build (or none happened).
  bool needsRebuild(const ParticleStore& particles) const;
  /// Rebuilds if needsRebuild(); returns whether it did.
  bool update(const ParticleStore& particles);

  /// The listed pairs, i < j, in a deterministic order.
  std::span<const IndexPair> pairs() const { return pairs_; }
  /// The springs of the listed pairs, one per pair (empty without keepsSprings).
  std::span<ContactSpring> springs() { return springs_; }
  std::span<const ContactSpring> springs() const { return springs_; }
  /// Whether the pairs carry springs.
  bool keepsSprings() const { return keepsSprings_; }
  /// The pairs cut into blocks for the threaded force scatter.
  const PairBlocks& blocks() const { return blocks_; }
  /// The skin this list was made with.
  double skin() const { return skin_; }
  /// How many times build() ran.
  long builds() const { return builds_; }
  /// Positions at the last build.
  const std::vector<Vec2>& builtAt() const { return builtAt_; }
  /// Sets the list as saved by a checkpoint; throws InputError when the springs do not fit
  /// the pairs.
  void restore(std::vector<IndexPair> pairs, std::vector<Vec2> builtAt, long builds,
               std::vector<ContactSpring> springs);

 private:
  void buildPairs(const ParticleStore& particles);
  // The springs of `oldPairs` carried to the same pairs of the new list.
  void carrySprings(std::span<const IndexPair> oldPairs, std::span<const ContactSpring> old);

  double skin_;
  bool keepsSprings_;
  long builds_ = 0;
  std::vector<IndexPair> pairs_;
  std::vector<ContactSpring> springs_;
  PairBlocks blocks_;
  std::vector<Vec2> builtAt_;
  // Cell-list scratch, kept to avoid reallocating on each rebuild.
  std::vector<std::uint32_t> cellStart_;
  std::vector<std::uint32_t> cellOrder_;
  std::vector<std::uint32_t> cellOf_;
};

/// All pairs i < j (not both immobile) whose disks overlap, by testing every pair: the
/// O(N^2) reference the neighbour list is checked against.
std::vector<IndexPair> allPairsInContact(const ParticleStore& particles);

}  // namespace granpile
