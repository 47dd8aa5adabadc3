#pragma once
/// PileSystem: what every relaxation method works on: the World, its neighbour list and the
/// domain a grain may not leave, with the measurements of a state check.

#include <optional>
#include <string>
#include <vector>

#include "granpile/contact/contact.hpp"
#include "granpile/contact/frictional_pairs.hpp"
#include "granpile/neighbor/verlet_list.hpp"
#include "granpile/relax/relax_result.hpp"
#include "granpile/relax/relax_state.hpp"
#include "granpile/relax/world.hpp"

namespace granpile {

class PileSystem {
 public:
  /// Takes the world at rest and builds its neighbour list with `skin` (with friction, carrying
  /// the contacts' springs). Throws InputError when the law does not act on the world's shapes
  /// (disk laws on disks, AreaLaw on polygons).
  PileSystem(World world, double skin);

  /// Forces of the world's law under gravity g into the particles' force and torque. With
  /// friction the contacts' springs move by `*motion` and are stored; without a motion they are
  /// only read.
  void computeForces(double g, const SpringMotion* motion = nullptr) {
    computeForcesWith(world.law, world.friction, g, motion);
  }
  /// The same with another law and friction (FIRE's, without their dashpots).
  void computeForcesWith(const ContactLaw& law, const Friction& friction, double g,
                         const SpringMotion* motion);
  /// Forces, energies, residual and the abort measures at the current state under gravity g
  /// (the residual is relative to the full weight).
  StateCheck measure(double g);
  /// Empty when the check looks sane; otherwise what is wrong (a non-finite number, an overlap
  /// above `abortOverlap` of the diameter, a grain out of the domain), where, and the likely cause.
  std::string abortReason(const StateCheck& check, double abortOverlap) const;
  /// The closed contacts at the current state.
  std::vector<Contact> contacts() const;

  /// The neighbour list's state, and its restoration from a checkpoint.
  NeighborState neighborState() const;
  void restoreNeighbors(const NeighborState& state);

  World world;           ///< the system
  VerletList neighbors;  ///< its neighbour list
  bool rotates = false;  ///< polygons, and disks with friction: angles are integrated too

 private:
  // The friction of a force evaluation that only reads the springs; empty without friction.
  std::optional<FrictionStep> readFriction() const;

  Vec2 domainLow_, domainHigh_;
};

/// The cause that abortReason and the methods' own abort checks name.
inline constexpr std::string_view kAbortCause =
    "the time step is probably too large for the stiffness, or the damping too small";

}  // namespace granpile
