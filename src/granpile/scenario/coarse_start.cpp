#include "granpile/scenario/coarse_start.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include "granpile/core/cell_grid.hpp"
#include "granpile/core/parallel.hpp"
#include "granpile/scenario/pile_disorder.hpp"

namespace granpile {
namespace {

// A coarse pile's static residual is far below the interpolation's error: no tighter than this.
constexpr double kCoarseResidual = 1e-6;
// The largest design overlap of a coarse pile, in d0 (contact.max_overlap may go to 0.1; this
// keeps the smallest piles' contacts nearly as linear as those of pile L).
constexpr double kMaxCoarseOverlap = 1e-2;
// Lattice pairs of the same direction: |cos| of the angle between them above this.
constexpr double kSameDirection = 0.99;
// Two squared distances within this many d0^2 are equal.
constexpr double kTie = 1e-9;
// The fit's neighbourhood, in d0: the nearest lattice neighbours and the next ones.
constexpr double kFitRadius = 1.5;

// u at q from the displacements of the points around it: the weighted least-squares plane
// (exact for a uniform strain), or the nearest point's where fewer than three are near.
Vec2 interpolate(const CellGrid& grid, const std::vector<Vec2>& at, const std::vector<Vec2>& u,
                 Vec2 q, double d0) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> rhs = Eigen::Matrix<double, 3, 2>::Zero();
  int count = 0;
  double nearest = INFINITY;
  Vec2 nearestU{};
  grid.near(q, [&](std::size_t i) {
    const Vec2 r = (1.0 / d0) * (at[i] - q);
    const double w = 1.0 / (1e-3 + dot(r, r));  // nearly interpolating at a lattice site
    const Eigen::Vector3d phi(1.0, r.x, r.z);
    normal += w * phi * phi.transpose();
    rhs.col(0) += w * u[i].x * phi;
    rhs.col(1) += w * u[i].z * phi;
    ++count;
    if (dot(r, r) < nearest) {
      nearest = dot(r, r);
      nearestU = u[i];
    }
  });
  if (count < 3) return nearestU;
  const Eigen::LDLT<Eigen::Matrix3d> fit(normal);
  if (fit.rcond() < 1e-9) return nearestU;  // the points lie on a line
  const Eigen::Matrix<double, 3, 2> c = fit.solve(rhs);
  return {c(0, 0), c(0, 1)};
}

// The lattice neighbours of pile L (lattice `fine`) whose counterparts in the coarse pile are
// closed: for each, the nearest coarse pair of the same direction (lattice `coarse`, candidate
// `pairs`, `closed` per pair) to its midpoint read at 1/s.
std::vector<IndexPair> closedCounterparts(const std::vector<Vec2>& fine, const ParticleStore& p,
                                          const std::vector<Vec2>& coarse,
                                          std::span<const IndexPair> pairs,
                                          const std::vector<char>& closed, double s, double d0) {
  std::vector<Vec2> middle(pairs.size()), direction(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    middle[k] = 0.5 * (coarse[pairs[k].i] + coarse[pairs[k].j]);
    const Vec2 c = coarse[pairs[k].j] - coarse[pairs[k].i];
    direction[k] = (1.0 / length(c)) * c;
  }
  const CellGrid coarseMiddles(middle, d0);
  const CellGrid finePoints(fine, kFitRadius * d0);
  std::vector<IndexPair> expected;
  for (std::uint32_t i = 0; i < fine.size(); ++i) {
    finePoints.near(fine[i], [&](std::size_t jj) {
      const auto j = static_cast<std::uint32_t>(jj);
      if (j <= i || (p.isFixed(i) && p.isFixed(j))) return;
      const Vec2 along = (1.0 / length(fine[j] - fine[i])) * (fine[j] - fine[i]);
      const Vec2 q = (0.5 / s) * (fine[i] + fine[j]);
      // The lattice puts some midpoints halfway between two counterparts: closed if one of the
      // nearest is (of the two rules this one predicts as many closed contacts as there are).
      double nearest = INFINITY;
      bool counterpartClosed = false;
      coarseMiddles.near(q, [&](std::size_t k) {
        if (std::abs(dot(along, direction[k])) < kSameDirection) return;
        const double distance = lengthSquared(middle[k] - q);
        if (distance < nearest - kTie * d0 * d0) {
          nearest = distance;
          counterpartClosed = closed[k] != 0;
        } else if (distance <= nearest + kTie * d0 * d0) {
          counterpartClosed = counterpartClosed || closed[k] != 0;
        }
      });
      if (counterpartClosed) expected.push_back({i, j});
    });
  }
  expected.shrink_to_fit();  // kept until Newton's first step
  return expected;
}

// Whether the pile Newton starts from is the full monodisperse lattice, which the smaller pile
// scales to: not with holes, nor with sizes disordered from the start ("grow" starts from it).
bool startsMonodisperse(const ScenarioSpec& spec) {
  return spec.pile.builder == PileBuilder::Lattice && spec.pile.vacancies.empty() &&
         (!isDisordered(spec.disorder) || spec.disorder.protocol == DisorderProtocol::Grow);
}

// startFromSmallerPile, whose pile L/2 checks its minimum when `checkMinimum` (pile L's own start
// must be a verified minimum; the smaller piles below it only start the next one).
std::vector<CoarsePileSolve> startFrom(RunPlan& plan, const CoarseCheck& onCheck,
                                       bool checkMinimum) {
  const int coarseL = plan.pile.bottomCount / 2;
  if (plan.settings.method != RelaxMethod::Newton || !plan.spec.relax.coarseStart ||
      plan.pile.polygon || coarseL < kSmallestCoarsePile || !startsMonodisperse(plan.spec)) {
    return {};
  }
  ScenarioSpec spec = plan.spec;
  spec.pile.bottomCount = coarseL;
  spec.disorder = {};  // "grow" starts from the monodisperse pile
  // Which lattice contacts of a pile stay closed depends on the size through the ratio of the
  // compressed contacts' sideways softening, f/r, to the stiffness of the pile's softest
  // deformations, about k (d0/L)^2: on (design overlap / d0) L^2. The smaller pile keeps that
  // number (s^2 times the overlap) where it can, so that its contacts open where those of pile L
  // do (otherwise regions that stay open in the smaller pile collapse in pile L).
  const double s = static_cast<double>(plan.pile.bottomCount) / coarseL;
  spec.contact.stiffness.reset();
  spec.contact.maxOverlap =
      std::min(kMaxCoarseOverlap, s * s * plan.derived.designOverlap / plan.pile.diameter);
  RunPlan coarse = planRun(spec);
  coarse.settings.residual = std::max(coarse.settings.residual, kCoarseResidual);
  coarse.settings.checkMinimum = checkMinimum;
  coarse.settings.newton.localMinGrains = plan.settings.newton.localMinGrains;
  const std::vector<Vec2> lattice = coarse.world.particles.position;  // before its own start
  std::vector<CoarsePileSolve> solves = startFrom(coarse, onCheck, false);

  const auto start = std::chrono::steady_clock::now();
  Simulation sim(coarse.world, coarse.settings, coarse.newtonStart);
  const RelaxResult relaxed =
      sim.relax([&](const StateCheck& c) { return !onCheck || onCheck(coarseL, c); });
  CoarsePileSolve& solve = solves.emplace_back();
  solve.bottomCount = coarseL;
  solve.maxOverlap = spec.contact.maxOverlap;
  solve.iterations = relaxed.last.step;
  solve.factorisations = relaxed.newton->factorisations;
  solve.converged = relaxed.converged();
  solve.heldAtStart = relaxed.newton->heldAtStart;
  solve.minimumVerified = relaxed.newton->minimumVerified;
  solve.mirrorSymmetric = relaxed.newton->mirrorSymmetric;
  // A static state that is not a verified minimum (a saddle that no step along its negative
  // curvature left) still shows where pile L's contacts are: pile L checks its own minimum.
  const bool isStatic =
      relaxed.converged() || (!relaxed.newton->residuals.empty() &&
                              relaxed.newton->residuals.back() < coarse.settings.residual);
  if (isStatic) {
    std::vector<Vec2> u(lattice.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
      u[i] = sim.world().particles.position[i] - lattice[i];
    }
    const double d0 = plan.pile.diameter;
    const CellGrid grid(lattice, kFitRadius * d0);
    const double scale = s * plan.derived.designOverlap / coarse.derived.designOverlap;
    ParticleStore& p = plan.world.particles;
    const std::span<const IndexPair> pairs = sim.neighbors().pairs();
    std::set<std::pair<std::uint32_t, std::uint32_t>> contacts;
    for (const Contact& c : sim.contacts()) contacts.emplace(c.i, c.j);
    std::vector<char> closed(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      closed[k] = contacts.contains({pairs[k].i, pairs[k].j}) ? 1 : 0;
    }
    // The expected contacts and the displacements, side by side on two threads where there are
    // two (the same arithmetic on one).
    std::vector<Vec2> shift(p.size());
    parallelTasks(2, [&](int task) {
      if (task == 0) {
        plan.newtonStart.closedAtStart =
            closedCounterparts(p.position, p, lattice, pairs, closed, s, d0);
        return;
      }
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (!p.isFixed(i)) {
          shift[i] = scale * interpolate(grid, lattice, u, (1.0 / s) * p.position[i], d0);
        }
      }
    });
    for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += shift[i];
    plan.newtonStart.fromLattice = false;
  }
  solve.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return solves;
}

}  // namespace

std::vector<CoarsePileSolve> startFromSmallerPile(RunPlan& plan, const CoarseCheck& onCheck) {
  return startFrom(plan, onCheck, true);
}

}  // namespace granpile
