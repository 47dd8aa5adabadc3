#pragma once
/// Newton's start from the static state of a smaller pile of the same shape.
///
/// The strain of the static pile is nearly a function of x/L alone, so the static displacements
/// of pile L are close to u_L(x) = s u_{L/s}(x/s) with s = L/(L/2), times the ratio of the two
/// piles' design overlaps: within 4.5 % of the largest displacement at L = 100, 0.6 % at L = 200
/// (tests/unit/scenario/coarse_start_test.cpp). The pile L/2 is solved first (from L/4, down to
/// kSmallestCoarsePile), its displacements are scaled and interpolated onto pile L, and Newton
/// starts there, knowing which contacts pile L/2 predicts closed.
///
/// Which contacts open depends on the size through (design overlap / d0) L^2 (docs/physics.md):
/// each smaller pile takes s^2 times the design overlap of the pile above it, up to
/// 1e-2 d0, so that its open regions are those of pile L.
///
/// Pile L/2 ends at a verified minimum, as pile L does (relax/newton_relax.cpp): pile L never
/// starts from a saddle. The piles below it skip that check and its saddle escapes, since their
/// states only start the next smaller pile (their escapes and re-convergences would be a large
/// part of the smaller piles' time).
///
/// Newton's iterations are spent finding which contacts open and close; from this estimate
/// far fewer are needed than from the lattice (docs/performance.md).

#include <functional>
#include <vector>

#include "granpile/relax/simulation.hpp"
#include "granpile/scenario/run_plan.hpp"

namespace granpile {

/// Piles below this bottom row are solved from the lattice.
inline constexpr int kSmallestCoarsePile = 25;

/// One smaller pile solved for the start.
struct CoarsePileSolve {
  int bottomCount = 0;           ///< its L
  double maxOverlap = 0.0;       ///< its design overlap, in d0 (contact.max_overlap)
  long iterations = 0;           ///< Newton iterations
  long factorisations = 0;       ///< sparse factorisations
  bool converged = false;        ///< reached the residual (otherwise the lattice start stands)
  bool heldAtStart = false;      ///< its first Newton step held contacts closed (RelaxResult)
  bool minimumVerified = false;  ///< its end is a verified minimum (only pile L/2 is checked)
  bool mirrorSymmetric = false;  ///< solved in its symmetric displacements (RelaxResult)
  double seconds = 0.0;          ///< wall time of its own solve and interpolation
};

/// Called after every Newton iteration of a smaller pile with its L; returning false stops that
/// solve, and the pile above it starts from the lattice.
using CoarseCheck = std::function<bool(int bottomCount, const StateCheck&)>;

/// For a Newton disk pile with relax.coarse_start and L/2 >= kSmallestCoarsePile that starts from
/// the whole monodisperse lattice (no pile.vacancies; disorder only by "grow", which settles
/// that pile first, its smaller pile monodisperse too): moves
/// plan.world's mobile particles to the estimate from pile L/2, and sets plan.newtonStart to
/// that estimate with the contacts that pile L/2 predicts closed. Returns the smaller piles solved,
/// smallest first (empty when none was).
std::vector<CoarsePileSolve> startFromSmallerPile(RunPlan& plan, const CoarseCheck& onCheck = {});

}  // namespace granpile
