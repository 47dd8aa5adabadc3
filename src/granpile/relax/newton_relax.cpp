#include "granpile/relax/newton_relax.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "granpile/core/errors.hpp"
#include "granpile/relax/local_relax.hpp"

namespace granpile {
namespace {

constexpr double kCgResidual = 1e-2;          // conjugate gradients are tried below this,
constexpr long kMaxChangedForCg = 12;         // after at most this many contact changes
constexpr int kEnergyMemory = 5;              // the non-monotone rule's reference energies
constexpr double kSufficientDecrease = 1e-4;  // Armijo's constant
constexpr int kMaxHalvings = 50;              // a step shorter than 2^-50 of Newton's: give up
constexpr double kNearlyLinear = 0.9;         // a whole step's fall over its slope: longer
constexpr double kMaxExtension = 8.0;         // steps, up to this many Newton steps
constexpr int kInverseIterations = 40;        // for the negative-curvature direction
constexpr int kMaxEscapes = 20;               // saddles left before the run gives up
constexpr double kEscapeShiftStep = 16.0;     // the search for the escape's shift
constexpr double kWarmStartResidual = 1e-3;   // the linear warm start stops here
constexpr double kTouchingGap = 1e-6;         // gaps below this fraction of the skin: touching
constexpr long kStagnation = 100;  // iterations that neither halve the residual nor lower Pi: stop
constexpr double kMirrorTolerance = 1e-9;          // images this close, in skins, are made exact
constexpr long kNestedDissectionUnknowns = 60000;  // the half pile's block ordered by METIS
constexpr double kLocalResidual = 0.1;             // below this, a step that changed at most
constexpr long kMaxChangedForLocal = 64;           // this many contacts is followed by local
constexpr double kLocalRadius = 6.0;               // steps of the grains this many diameters
constexpr int kMaxLocalIterations = 20;            // from them (local_relax.hpp), at most these
constexpr double kLocalTolerance = 1e-2;           // to this fraction of the step's residual

}  // namespace

NewtonRelaxer::NewtonRelaxer(World world, RelaxSettings settings, NewtonStart start)
    : Relaxer(std::move(world), std::move(settings)), start_(std::move(start)) {}

StateCheck NewtonRelaxer::check() {
  StateCheck c = system_.measure(system_.world.gravity);
  c.step = step_;
  c.time = static_cast<double>(step_) * settings_.dt;
  c.rampDone = true;
  return c;
}

RelaxState NewtonRelaxer::state() const {
  return {step_, system_.neighborState(), NewtonState{system_.world.particles.position}};
}

void NewtonRelaxer::restore(const RelaxState& s) {
  const NewtonState* newton = std::get_if<NewtonState>(&s.method);
  if (newton == nullptr) throw InputError("the state is not that of a Newton run");
  ParticleStore& p = system_.world.particles;
  if (newton->position.size() != p.size()) {
    throw InputError(fmt::format("state for {} particles cannot continue a run of {}",
                                 newton->position.size(), p.size()));
  }
  step_ = s.step;
  p.position = newton->position;
  std::fill(p.velocity.begin(), p.velocity.end(), Vec2{});
  system_.restoreNeighbors(s.neighbors);
}

void NewtonRelaxer::resized() {
  Relaxer::resized();
  start_ = NewtonStart{false, {}};
}

// The energies, the solver and the linear algebra's space for the pile as it stands.
void NewtonRelaxer::setUp() {
  ParticleStore& p = system_.world.particles;
  const World& w = system_.world;
  // Each relax() starts afresh from the pile as it stands.
  report_ = NewtonReport{};
  reason_.clear();
  retiredFactorisations_ = retiredCgIterations_ = 0;
  hPattern_ = patternFactorised_ = -1;
  factorisationsSeen_ = changedForCg_ = 0;
  progress_ = RelaxProgress{};
  // A pile that is its own mirror image is solved in its symmetric displacements while its
  // state stays symmetric: its images are first made exact.
  if (settings_.newton.mirror) {
    mirror_ = MirrorSymmetry::find(p, kMirrorTolerance * settings_.skin);
  }
  if (mirror_) mirror_->symmetrise(p);
  exact_.emplace(p, w.law, w.gravity);
  const Eigen::VectorXd& mass = exact_->masses();
  // The shift's scale: a contact's k/m, (pi/(50 dt))^2 for the derived dt, a hundredth of it.
  baseShift_ = 1e-2 / (settings_.dt * settings_.dt);
  // The stiffness dt was derived for, k = (m/2)(pi/t_c)^2 with t_c = 50 dt.
  const double contactTime = 50.0 * settings_.dt;
  touching_ = 0.5 * mass.maxCoeff() * std::pow(std::numbers::pi / contactTime, 2);
  // A nonlinear law's stiffness vanishes at zero overlap, so Newton from the untouched lattice
  // overshoots contact after contact. The linear law with that stiffness first finds nearly the
  // right contact set and displacements; the true law then starts from there (built only then:
  // each PileEnergy holds a copy of the pile).
  nonlinearLaw_ = !std::holds_alternative<LinearLaw>(w.law);
  if (start_.fromLattice && nonlinearLaw_) {
    linear_.emplace(p, LinearLaw({touching_, 0.0}), w.gravity);
  }
  energy_ = linear_ ? &*linear_ : &*exact_;
  if (mirror_) symmetric_.emplace(*mirror_, Parity::Symmetric);
  const long unknowns = symmetric_ ? static_cast<long>(symmetric_->size()) : exact_->dofs();
  const Factorisation kind = settings_.newton.factorisation;
  report_.cholesky = kind == Factorisation::Supernodal   ? CholeskyKind::Supernodal
                     : kind == Factorisation::Simplicial ? CholeskyKind::Simplicial
                                                         : choleskyKindFor(unknowns);
  solver_ = makeSolver();
  if (symmetric_) {
    reducedMass_ = symmetric_->reduceDiagonal(mass);
    pairWeight_ = symmetric_->reduceDiagonal(Eigen::VectorXd::Ones(exact_->dofs()));
  }
  diameter_ = 2.0 * *std::max_element(p.radius.begin(), p.radius.end());
  energyScale_ = 0.5 * mass.sum() * w.gravity * diameter_;
  maxChangedForCg_ = kMaxChangedForCg;
  x_ = Eigen::VectorXd::Zero(exact_->dofs());
}

// AMD orders the half pile's block badly from a few ten thousand unknowns on, where METIS's
// nested dissection pays for its own time (linalg/fill_ordering.hpp).
std::unique_ptr<DirectionSolver> NewtonRelaxer::makeSolver() const {
  const FillOrdering ordering = symmetric_ && report_.cholesky == CholeskyKind::Supernodal &&
                                        symmetric_->size() >= kNestedDissectionUnknowns
                                    ? FillOrdering::NestedDissection
                                    : FillOrdering::MinimumDegree;
  return std::make_unique<DirectionSolver>(report_.cholesky,
                                           symmetric_ ? symmetric_->sides() : exact_->sides(),
                                           ordering, settings_.newton.singleMinUnknowns);
}

double NewtonRelaxer::residualOf(const Eigen::VectorXd& g) const {
  const Eigen::VectorXd& mass = exact_->masses();
  double worst = 0.0;
  for (Eigen::Index k = 0; k < g.size(); k += 2) {
    worst = std::max(worst, std::hypot(g[k], g[k + 1]) / (mass[k] * system_.world.gravity));
  }
  return worst;
}

void NewtonRelaxer::moveTo(const Eigen::VectorXd& x) {
  energy_->place(x, system_.world.particles);
  system_.neighbors.update(system_.world.particles);
}

void NewtonRelaxer::assemble(const HeldPairs& held) {
  const VerletList& list = system_.neighbors;
  if (hPattern_ != list.builds()) {
    h_ = HessianPattern{};  // the old pattern is freed before the new one is built
    h_ = symmetric_ ? energy_->hessianPattern(list.pairs(), *symmetric_)
                    : energy_->hessianPattern(list.pairs());
    hPattern_ = list.builds();
  }
  energy_->hessian(x_, list.pairs(), h_, held);
}

const Eigen::VectorXd& NewtonRelaxer::systemMass() const {
  return symmetric_ ? reducedMass_ : exact_->masses();
}

void NewtonRelaxer::noteFactorisation() {
  if (factorisations() == factorisationsSeen_) return;
  factorisationsSeen_ = factorisations();
  xFactorised_ = x_;
  patternFactorised_ = hPattern_;
}

RelaxResult NewtonRelaxer::relax(const CheckCallback& onCheck) {
  setUp();
  system_.neighbors.update(system_.world.particles);
  pi_ = energy_->energy(x_, system_.neighbors.pairs());
  recent_.assign(1, pi_);
  while (true) {
    closedAtX_.clear();  // x moved, or its pairs did
    const Eigen::VectorXd g = energy_->gradient(x_, system_.neighbors.pairs());
    const double residual = residualOf(g);
    report_.residuals.push_back(residual);
    if (stagnated(residual)) return finish(RelaxEnding::Aborted);
    if (energy_ != &*exact_ && residual < kWarmStartResidual) {
      energy_ = &*exact_;
      pi_ = energy_->energy(x_, system_.neighbors.pairs());
      recent_.assign(1, pi_);
      progress_.energy = {};  // another energy
      continue;
    }
    // The hook (progress, checkpoints, a stop request) gets the iteration's own residual, not a
    // full check(), whose forces and contact measures would cost a few percent of a run.
    if (onCheck) {
      StateCheck progress;
      progress.step = step_;
      progress.time = static_cast<double>(step_) * settings_.dt;
      progress.rampDone = true;
      progress.maxResidual = residual;
      if (!onCheck(progress)) return finish(RelaxEnding::Stopped);
    }
    bool factorisedExact = false;  // H's factorisation is current: CG on it converges at once
    const bool holding = holdsAtStart(residual, factorisedExact);
    const std::vector<char> heldMask = holding ? pairsToHold() : std::vector<char>{};
    std::vector<IndexPair>().swap(start_.closedAtStart);
    const HeldPairs held{heldMask, touching_};
    if (holding) assemble(held);
    if (residual < settings_.residual) {
      if (!settings_.checkMinimum) return finish(RelaxEnding::Static);
      if (atMinimum()) {
        report_.minimumVerified = true;
        return finish(RelaxEnding::Static);
      }
      if (report_.negativeCurvatureEscapes >= kMaxEscapes) return finish(RelaxEnding::StepLimit);
      if (escapeSaddle() == Next::Finish) return finish(RelaxEnding::Aborted);
      continue;
    }
    if (step_ >= settings_.maxSteps) return finish(RelaxEnding::StepLimit);
    ++step_;
    if (newtonStep(g, residual, holding, held, factorisedExact) == Next::Finish) {
      return finish(RelaxEnding::Aborted);
    }
  }
}

// Whether the iteration has stopped getting closer to static: kStagnation iterations in a row
// without halving the least residual seen or lowering Pi by 1e-12 of the pile's weight times a
// diameter, as at the round-off floor of the forces when the target lies below it (a pile whose
// grains fall into holes lowers Pi at every step while its residual stays near a weight). Sets
// the reason.
bool NewtonRelaxer::stagnated(double residual) {
  const auto iteration = static_cast<long>(report_.residuals.size());
  if (progress_.since(residual, pi_, energyScale_, iteration) < kStagnation) return false;
  reason_ = fmt::format(
      "the Newton iteration stopped getting closer to static: {} iterations neither halved the "
      "residual {:.3g} nor lowered the energy (relax.residual = {:.3g} may lie below the "
      "round-off of the forces)",
      kStagnation, progress_.residual.least, settings_.residual);
  return true;
}

// The first step holds the contacts the start expects closed (pairsToHold) with the stiffness
// dt was derived for, k = (m/2)(pi/(50 dt))^2: from the untouched lattice it is then the elastic
// lattice's response to gravity instead of a blind step. An estimate is held only where its own
// contacts leave H indefinite: then it has opened regions that must close (thousands of contacts
// in large piles), and otherwise the held pairs it predicts wrongly (about 1 %) would only cost
// an iteration. Assembles H at x without the held pairs.
bool NewtonRelaxer::holdsAtStart(double residual, bool& factorisedExact) {
  bool holding = report_.residuals.size() == 1 && residual >= settings_.residual &&
                 (start_.fromLattice || !start_.closedAtStart.empty());
  assemble({});
  if (holding && !start_.fromLattice) {
    factorisedExact = solver_->factorise(h_.lower, hPattern_, true);
    noteFactorisation();
    holding = !factorisedExact;
  }
  report_.heldAtStart = report_.heldAtStart || holding;
  return holding;
}

// The pairs the first step holds closed: from the untouched lattice the touching ones, from an
// estimate those it expects closed (NewtonStart::closedAtStart).
std::vector<char> NewtonRelaxer::pairsToHold() {
  const std::span<const IndexPair> pairs = system_.neighbors.pairs();
  if (start_.fromLattice) {
    return energy_->pairsCloserThan(x_, pairs, kTouchingGap * settings_.skin);
  }
  // Both in the order of (i, j), the list's own: one pass over each.
  std::vector<IndexPair>& expected = start_.closedAtStart;
  const auto before = [](IndexPair a, IndexPair b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  };
  std::sort(expected.begin(), expected.end(), before);
  std::vector<char> held(pairs.size(), 0);
  auto next = expected.begin();
  for (std::size_t k = 0; k < held.size(); ++k) {
    while (next != expected.end() && before(*next, pairs[k])) ++next;
    held[k] = next != expected.end() && !before(pairs[k], *next) ? 1 : 0;
  }
  return held;
}

// At a symmetric state H is positive definite exactly when its symmetric and antisymmetric
// blocks are. Where one is not, the state is a saddle (or a minimum among the symmetric states
// alone), and the iteration goes on with the whole H.
bool NewtonRelaxer::atMinimum() {
  const std::span<const IndexPair> pairs = system_.neighbors.pairs();
  if (symmetric_ && solver_->isDefinite(h_.lower, hPattern_)) {
    // The antisymmetric block has the symmetric one's pattern (each grain off the axis has both
    // coordinates in either, each on it one), so it takes its place and its analysis: a second
    // pattern and its work arrays would raise the peak memory by a fifth.
    energy_->placeBlocks(pairs, MirrorBasis(*mirror_, Parity::Antisymmetric), h_);
    energy_->hessian(x_, pairs, h_);
    if (solver_->isDefinite(h_.lower, hPattern_)) return true;
  }
  if (symmetric_) leaveSymmetricBlock();
  return solver_->isDefinite(h_.lower, hPattern_);
}

// From here on the whole H, with a solver of its own, assembled at x (with `held`).
void NewtonRelaxer::leaveSymmetricBlock(const HeldPairs& held) {
  symmetric_.reset();
  retiredFactorisations_ += solver_->factorisations();
  retiredCgIterations_ += solver_->cgIterations();
  solver_ = makeSolver();
  hPattern_ = -1;
  assemble(held);
}

// A shift sigma that makes H + sigma M positive definite, within a factor 2 above -lambda_min,
// so that inverse iteration converges fast: steps of 16 from 1e-12 of the shift's scale, then
// two bisections of the last step. Leaves H + sigma M factorised.
double NewtonRelaxer::escapeShift() {
  const Eigen::VectorXd& mass = exact_->masses();
  double sigma = 1e-12 * baseShift_;
  double tooLow = 0.0;  // the largest shift found not to suffice
  while (!solver_->factoriseShifted(h_.lower, mass, sigma, hPattern_)) {
    tooLow = sigma;
    sigma *= kEscapeShiftStep;
  }
  bool factorised = true;  // the last factorisation is H + sigma M's
  for (int k = 0; k < 2 && tooLow > 0.0; ++k) {
    const double middle = std::sqrt(tooLow * sigma);
    factorised = solver_->factoriseShifted(h_.lower, mass, middle, hPattern_);
    if (factorised) {
      sigma = middle;
    } else {
      tooLow = middle;
    }
  }
  if (!factorised) solver_->factoriseShifted(h_.lower, mass, sigma, hPattern_);
  noteFactorisation();
  return sigma;
}

// A saddle: the most negative curvature direction of M^-1 H by inverse iteration, and a step
// along it, doubling from a thousandth of the skin until Pi drops.
NewtonRelaxer::Next NewtonRelaxer::escapeSaddle() {
  escapeShift();
  const Eigen::VectorXd& mass = exact_->masses();
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(x_.size(), 1.0, 2.0);
  for (int k = 0; k < kInverseIterations; ++k) {
    v = solver_->solve(mass.cwiseProduct(v));
    v /= v.cwiseAbs().maxCoeff();
  }
  bool escaped = false;
  for (double t = 1e-3 * settings_.skin; t <= settings_.skin && !escaped; t *= 2.0) {
    for (const double sign : {1.0, -1.0}) {
      const Eigen::VectorXd trialX = x_ + sign * t * v;
      moveTo(trialX);
      const double trial = energy_->energy(trialX, system_.neighbors.pairs());
      if (trial < pi_) {
        x_ = trialX;
        pi_ = trial;
        escaped = true;
        break;
      }
    }
  }
  ++report_.negativeCurvatureEscapes;
  if (!escaped) {
    // The same state would give the same direction again. Contacts at zero overlap that close
    // along it can hold such a state (a minimum of Pi, though not of the closed contacts'
    // energy): which one it is, the inertia of H does not tell.
    moveTo(x_);
    reason_ =
        "the Newton iteration is static, but its Hessian is not positive definite and no step "
        "along the most negative curvature lowers the energy: not a verified minimum";
    return Next::Finish;
  }
  recent_.assign(1, pi_);
  return Next::Iterate;
}

// Grains that touch nothing (in a holed or disordered pile, those left above a gap) have no
// stiffness: H is singular on them and Newton's step for them unbounded, so that the trust
// region would shrink the whole pile's step to their fall. Their step is set apart instead:
// straight down to their first touch with a candidate neighbour and on by the overlap their
// weight makes against the stiffness dt was derived for (at most a skin in all), by giving
// their rows of H the diagonal m c and of the gradient -m c times that drop, while the rest of
// the pile takes its own Newton step (no closed contact couples the two). A static state has no
// such grain, so the state found is the same. A symmetric state's block is left for the whole
// H first. Returns whether any grain was set apart.
bool NewtonRelaxer::setRattlersApart(const HeldPairs& held, Eigen::VectorXd& gradient) {
  const std::span<const IndexPair> pairs = system_.neighbors.pairs();
  const ParticleStore& p = system_.world.particles;
  const std::vector<char>& closed = closedAt();
  std::vector<char> touches(p.size(), 0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (closed[k] != 0 || (!held.held.empty() && held.held[k] != 0)) {
      touches[pairs[k].i] = touches[pairs[k].j] = 1;
    }
  }
  std::vector<double> drop(p.size(), settings_.skin);
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i) any = any || (!p.isFixed(i) && touches[i] == 0);
  if (!any) return false;
  if (symmetric_) leaveSymmetricBlock(held);
  // The fall of grain a onto b (from a's centre above b's, to the distance of their radii).
  const auto fallOnto = [&](std::size_t a, std::size_t b) {
    const Vec2 s = p.position[a] - p.position[b];
    const double reach = p.radius[a] + p.radius[b];
    const double squared = s.z * s.z - (lengthSquared(s) - reach * reach);
    if (s.z <= 0.0 || squared < 0.0) return;
    drop[a] = std::min(drop[a], std::max(0.0, s.z - std::sqrt(squared)));
  };
  for (const IndexPair pair : pairs) {
    if (touches[pair.i] == 0) fallOnto(pair.i, pair.j);
    if (touches[pair.j] == 0) fallOnto(pair.j, pair.i);
  }
  const Eigen::VectorXd& mass = exact_->masses();
  double* value = h_.lower.valuePtr();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isFixed(i) || touches[i] != 0) continue;
    const long k = energy_->unknownOf(i);
    const double stiffness = mass[k] * baseShift_;
    const std::array<int, 3>& slot = h_.selfSlot[static_cast<std::size_t>(k / 2)];
    value[slot[0]] = value[slot[2]] = stiffness;
    value[slot[1]] = 0.0;
    gradient[k] = 0.0;
    const double pressed = p.mass[i] * system_.world.gravity / touching_;
    gradient[k + 1] = stiffness * std::min(settings_.skin, drop[i] + pressed);
    ++report_.rattlerSteps;
  }
  return true;
}

// Inexact Newton: the linear solve's tolerance tightens with the residual, so that the
// convergence stays quadratic, but no further than the target needs: the new gradient is the
// linear system's residual to first order, so a tenth of target / residual already lands below
// the target. While contacts still open and close by the hundred, the last factorisation is too
// far from H for conjugate gradients: those iterations factorise at once.
Eigen::VectorXd NewtonRelaxer::direction(const Eigen::VectorXd& g, double residual, bool holding,
                                         const HeldPairs& held, bool factorisedExact) {
  const double tolerance =
      std::min(1e-2, std::max(1e-2 * residual, 0.1 * settings_.residual / residual));
  Eigen::VectorXd stepGradient =
      holding ? energy_->gradient(x_, system_.neighbors.pairs(), held) : g;
  if (setRattlersApart(held, stepGradient)) factorisedExact = false;
  const Eigen::VectorXd systemStep = solver_->direction(
      h_.lower, hPattern_, symmetric_ ? symmetric_->reduce(stepGradient) : stepGradient, tolerance,
      factorisedExact || (residual < kCgResidual && fewContactsChanged()), systemMass(),
      1e-6 * baseShift_);
  // An attempt that fails lowers the limit below its count for the rest of the run.
  if (solver_->cgFailed() && !factorisedExact && changedForCg_ > 0) {
    maxChangedForCg_ = changedForCg_ - 1;
  }
  noteFactorisation();
  return symmetric_ ? symmetric_->expand(systemStep) : systemStep;
}

NewtonRelaxer::Next NewtonRelaxer::newtonStep(const Eigen::VectorXd& g, double residual,
                                              bool holding, const HeldPairs& held,
                                              bool factorisedExact) {
  const Eigen::VectorXd d = direction(g, residual, holding, held, factorisedExact);
  const double slope = g.dot(d);
  const double whole = std::min(1.0, settings_.skin / d.cwiseAbs().maxCoeff());
  const bool mayGoLocal = !holding && residual < kLocalResidual &&
                          exact_->dofs() >= 2 * settings_.newton.localMinGrains;
  const long buildBefore = system_.neighbors.builds();
  const std::vector<char> closedBefore = mayGoLocal ? closedAt() : std::vector<char>{};
  const double before = pi_;
  bool tookWhole = false;
  const bool accepted = lineSearch(d, slope, whole, tookWhole);
  // A whole step whose energy fell nearly as much as its slope predicts (along a quadratic it
  // falls by half that): under a nonlinear law the energy is then nearly linear along it, as
  // where Hertz contacts soften while they open (E ~ overlap^(5/2): Newton takes such an overlap
  // only to a third), so longer steps are tried while they lower it. Under the linear law the
  // energy bends only where contacts open or close within the step, and longer steps cost
  // iterations.
  if (nonlinearLaw_ && tookWhole && pi_ - before <= kNearlyLinear * whole * slope) {
    extendStep(d, whole);
  }
  if (!accepted) {
    moveTo(x_);
    if (holding) return Next::Iterate;  // the held contacts misled the step: Newton's own next
    reason_ = "the Newton iteration found no step that lowers the energy";
    return Next::Finish;
  }
  recent_.push_back(pi_);
  if (recent_.size() > kEnergyMemory) recent_.pop_front();
  if (mayGoLocal && system_.neighbors.builds() == buildBefore) {
    relaxNearChanges(closedBefore, residual);
  }
  return Next::Iterate;
}

// From the step `whole` (within the trust region), halved until the non-monotone rule accepts
// it; near the solution, where the energy change is below its round-off, the whole step is
// taken. Moves x_ to the accepted point.
bool NewtonRelaxer::lineSearch(const Eigen::VectorXd& d, double slope, double whole,
                               bool& tookWhole) {
  const double reference = *std::max_element(recent_.begin(), recent_.end());
  double t = whole;
  for (int halvings = 0; halvings <= kMaxHalvings; ++halvings, t *= 0.5) {
    const Eigen::VectorXd trialX = x_ + t * d;
    moveTo(trialX);
    const double trial = energy_->energy(trialX, system_.neighbors.pairs());
    const bool flat = std::abs(trial - pi_) <= 1e-10 * std::abs(pi_);
    const double bound = (halvings == 0 ? reference : pi_) + kSufficientDecrease * t * slope;
    if (trial <= bound || (halvings == 0 && flat)) {
      x_ = trialX;
      pi_ = trial;
      tookWhole = halvings == 0;
      return true;
    }
  }
  return false;
}

// Steps of 2, 4, ... times `whole` along d while they lower Pi, within the trust region and
// kMaxExtension Newton steps.
void NewtonRelaxer::extendStep(const Eigen::VectorXd& d, double whole) {
  const double longest = std::min(kMaxExtension, settings_.skin / d.cwiseAbs().maxCoeff());
  for (double reached = whole, longer = 2.0 * whole; longer <= longest; longer *= 2.0) {
    const Eigen::VectorXd farX = x_ + (longer - reached) * d;
    moveTo(farX);
    const double far = energy_->energy(farX, system_.neighbors.pairs());
    if (!(far < pi_)) {
      moveTo(x_);
      return;
    }
    x_ = farX;
    pi_ = far;
    reached = longer;
  }
}

// The pairs closed at this iteration's x, found once for both the CG test and the local steps.
const std::vector<char>& NewtonRelaxer::closedAt() {
  if (closedAtX_.empty()) closedAtX_ = energy_->pairsCloserThan(x_, system_.neighbors.pairs(), 0.0);
  return closedAtX_;
}

// Conjugate gradients on the last factorisation need more iterations the more contacts opened or
// closed since it, and a failed attempt costs about a factorisation: beyond a dozen changes (or
// fewer, after a failure) it is not tried.
bool NewtonRelaxer::fewContactsChanged() {
  changedForCg_ = 0;
  if (patternFactorised_ != hPattern_) return true;  // other pairs: no count
  const std::vector<char> before =
      energy_->pairsCloserThan(xFactorised_, system_.neighbors.pairs(), 0.0);
  const std::vector<char>& now = closedAt();
  long changed = 0;
  for (std::size_t k = 0; k < now.size(); ++k) changed += before[k] != now[k] ? 1 : 0;
  changedForCg_ = changed;
  return changed <= maxChangedForCg_;
}

// After a step from a residual below kLocalResidual that changed a few contacts, the grains near
// them take steps of their own (local_relax.hpp): a crack that opens a few contacts per
// whole-pile step runs to its end there.
void NewtonRelaxer::relaxNearChanges(const std::vector<char>& closedBefore, double residual) {
  const std::span<const IndexPair> pairs = system_.neighbors.pairs();
  const std::vector<char> closedNow = energy_->pairsCloserThan(x_, pairs, 0.0);
  std::vector<std::size_t> changed;
  for (std::size_t k = 0; k < closedNow.size(); ++k) {
    if (closedNow[k] != closedBefore[k]) changed.push_back(k);
  }
  if (changed.empty() || static_cast<long>(changed.size()) > kMaxChangedForLocal) return;
  const LocalRelaxSettings local{kLocalRadius * diameter_,
                                 system_.world.gravity,
                                 std::max(kLocalTolerance * residual, 0.1 * settings_.residual),
                                 kMaxLocalIterations,
                                 settings_.skin,
                                 1e-6 * baseShift_};
  const LocalRelaxResult r =
      relaxAround(*energy_, pairs, changed, system_.world.particles.position, local, x_);
  if (r.iterations == 0) return;
  // The region's steps keep a symmetric state symmetric only to round-off.
  if (symmetric_) x_ = symmetric_->expand(symmetric_->reduce(x_).cwiseQuotient(pairWeight_));
  moveTo(x_);
  pi_ = energy_->energy(x_, system_.neighbors.pairs());
  recent_.back() = pi_;
  report_.localIterations += r.iterations;
}

// The state check recomputes the forces from the absolute positions X + u, whose grid of about
// 1e-17 m limits that residual to a few 1e-9 of a weight; the iteration's own residual
// (displacement form, energy/pile_energy.hpp) is the one that converged, and the check reports
// it.
RelaxResult NewtonRelaxer::finish(RelaxEnding ending) {
  RelaxResult result;
  result.ending = ending;
  result.reason = reason_;
  result.last = check();
  // The limits every method keeps: a state with a runaway overlap is no static pile.
  if (ending != RelaxEnding::Stopped && reason_.empty()) {
    result.reason = system_.abortReason(result.last, settings_.abortOverlap);
    if (!result.reason.empty()) result.ending = RelaxEnding::Aborted;
  }
  report_.residualFromPositions = result.last.maxResidual;
  result.last.maxResidual = report_.residuals.back();
  report_.factorisations = factorisations();
  report_.cgIterations = retiredCgIterations_ + solver_->cgIterations();
  report_.mirrorSymmetric = symmetric_.has_value();
  if (result.ending == RelaxEnding::Static && settings_.checkMinimum) {
    result.minimumVerified = report_.minimumVerified;
  }
  result.newton = report_;
  releaseWork();
  return result;
}

// The factor, the Hessian and the energies are given back before the caller analyses the pile
// and writes its outputs, so that they do not add to that peak of memory.
void NewtonRelaxer::releaseWork() {
  solver_.reset();
  h_ = HessianPattern{};
  linear_.reset();
  exact_.reset();
  energy_ = nullptr;
  symmetric_.reset();
  mirror_.reset();
  for (Eigen::VectorXd* v : {&x_, &xFactorised_, &reducedMass_, &pairWeight_}) v->resize(0);
  std::vector<char>().swap(closedAtX_);
}

}  // namespace granpile
