#include "granpile/scenario/run_scenario.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "granpile/analysis/coarse_grain.hpp"
#include "granpile/analysis/radical_cells.hpp"
#include "granpile/core/parallel.hpp"
#include "granpile/io/atomic_file.hpp"
#include "granpile/io/csv_tables.hpp"
#include "granpile/io/vtk_files.hpp"
#include "granpile/scenario/coarse_start.hpp"
#include "granpile/scenario/pile_disorder.hpp"
#include "granpile/scenario/scenario_schema.hpp"

namespace granpile {

namespace {

// disorder.protocol = "grow" at `stage` of disorder.steps: the grains that far from d0 to their
// diameters.
void growTo(ParticleStore& particles, const RunPlan& plan, long stage) {
  resizeGrains(particles, plan.growTo,
               static_cast<double>(stage) / static_cast<double>(plan.spec.disorder.steps),
               plan.pile.diameter, plan.derived.mass, plan.spec.disorder.mass);
}

// Relaxes, and for disorder.protocol = "grow" (Luding's sizes "changed slowly") goes on from
// each static state to the next stage of the grains' sizes until the last, each relaxed in turn.
// A static end that the method did not check (MD, FIRE) is checked to be a minimum, once.
RelaxResult relaxStages(Simulation& sim, const RunPlan& plan, const CheckCallback& onCheck) {
  RelaxResult result = sim.relax(onCheck);
  while (!plan.growTo.empty() && result.ending == RelaxEnding::Static &&
         sim.stage() < plan.spec.disorder.steps) {
    const long stage = sim.stage() + 1;
    growTo(sim.world().particles, plan, stage);
    sim.resized(stage);
    result = sim.relax(onCheck);
  }
  if (result.ending == RelaxEnding::Static && plan.settings.checkMinimum &&
      !result.minimumVerified) {
    result.minimumVerified = sim.isAtMinimum();
  }
  return result;
}

}  // namespace

RunOutcome runPlan(RunPlan plan, const RunHook& hook, const RelaxState* resume,
                   const CoarseCheck& onCoarseCheck) {
  RunOutcome out;
  const auto start = std::chrono::steady_clock::now();
  out.plan = withoutParticles(plan);  // the outcome holds the particles' final state
  if (resume == nullptr) out.coarsePiles = startFromSmallerPile(plan, onCoarseCheck);
  // A resumed Newton run starts from the checkpoint's iterate, an estimate of its own.
  if (resume != nullptr) plan.newtonStart.fromLattice = false;
  // A resumed "grow" run has its checkpoint's stage of sizes.
  if (resume != nullptr && resume->stage > 0) growTo(plan.world.particles, plan, resume->stage);
  Simulation sim(std::move(plan.world), plan.settings, std::move(plan.newtonStart));
  if (resume != nullptr) sim.restore(*resume);
  out.relax = relaxStages(sim, plan, [&](const StateCheck& c) { return !hook || hook(c, sim); });
  out.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.particles = sim.world().particles;
  out.contacts = sim.contacts();
  out.neighborBuilds = sim.neighbors().builds();
  out.finalState = sim.state();
  PileFrame frame =
      pileFrame(out.particles, out.plan.pile.diameter, out.plan.world.referenceGravity());
  if (out.plan.spec.analysis.volume == StressVolume::Voronoi) {
    frame.cellVolumes = radicalCellAreas(out.particles);
  }
  out.analysis = analysePile(out.particles, out.contacts, frame);
  return out;
}

namespace {
// The smaller piles solved for Newton's start, smallest first.
nlohmann::json coarsePilesJson(const std::vector<CoarsePileSolve>& solves) {
  nlohmann::json list = nlohmann::json::array();
  for (const CoarsePileSolve& s : solves) {
    list.push_back({{"L", s.bottomCount},
                    {"max_overlap", s.maxOverlap},
                    {"iterations", s.iterations},
                    {"factorisations", s.factorisations},
                    {"converged", s.converged},
                    {"held_at_start", s.heldAtStart},
                    {"minimum_verified", s.minimumVerified},
                    {"mirror_symmetric", s.mirrorSymmetric},
                    {"seconds", s.seconds}});
  }
  return list;
}

// The polygon shapes in their body frames (particles.csv's `shape` column indexes them).
nlohmann::json shapesJson(const ParticleStore& p) {
  nlohmann::json shapes = nlohmann::json::array();
  for (const ConvexPolygon& s : p.shapes) {
    nlohmann::json vertices = nlohmann::json::array();
    for (const Vec2 v : s.vertices()) vertices.push_back({v.x, v.z});
    shapes.push_back({{"kind", "polygon"},
                      {"vertices", vertices},
                      {"area", s.area()},
                      {"inertia_per_mass", s.inertiaPerMass()},
                      {"circumradius", s.circumradius()}});
  }
  return shapes;
}

nlohmann::json newtonJson(const NewtonReport& r, const RunOutcome& o) {
  return {{"iterations", o.relax.last.step},
          {"minimum_verified", r.minimumVerified},
          {"held_at_start", r.heldAtStart},
          {"negative_curvature_escapes", r.negativeCurvatureEscapes},
          {"mirror_symmetric", r.mirrorSymmetric},
          {"residual_from_positions", r.residualFromPositions},
          {"factorisation", r.cholesky == CholeskyKind::Supernodal ? "supernodal" : "simplicial"},
          {"factorisations", r.factorisations},
          {"cg_iterations", r.cgIterations},
          {"local_iterations", r.localIterations},
          {"rattler_steps", r.rattlerSteps},
          {"coarse_piles", coarsePilesJson(o.coarsePiles)},
          {"residuals", r.residuals}};
}

// The disorder of the pile, null for a monodisperse lattice without vacancies. The misfit of its
// sizes (the spread of the diameters, r d0, or |ratio - 1| d0) over the overlap gravity makes at
// the bottom (the design overlap) says whether sizes or weight decide the contacts.
nlohmann::json disorderJson(const RunOutcome& o) {
  const ScenarioSpec& spec = o.plan.spec;
  const DisorderSection& d = spec.disorder;
  if (!isDisordered(d) && spec.pile.vacancies.empty()) return nullptr;
  const double spread =
      d.distribution == SizeDistribution::Bidisperse ? std::abs(d.ratio - 1.0) : d.size;
  return {{"vacancies", spec.pile.vacancies.size()},
          {"stages_done", o.finalState.stage},
          {"misfit_over_overlap", spread * o.plan.pile.diameter / o.plan.derived.designOverlap}};
}

// Null without friction.
nlohmann::json frictionJson(const RunOutcome& o) {
  const Friction& f = o.plan.world.friction;
  if (!f.active()) return nullptr;
  const auto contacts = static_cast<double>(o.contacts.size());
  return {{"sliding_contacts", o.analysis.slidingContacts},
          {"sliding_fraction",
           contacts > 0 ? static_cast<double>(o.analysis.slidingContacts) / contacts : 0.0},
          {"max_stress_asymmetry", o.analysis.maxStressAsymmetry}};
}

nlohmann::json regionJson(const RegionCounts& r) {
  return {{"horizontal_closed", r.horizontalClosed},
          {"horizontal_open", r.horizontalOpen},
          {"inclined_closed", r.inclinedClosed}};
}
}  // namespace

nlohmann::json summaryJson(const RunOutcome& o) {
  const RunPlan& plan = o.plan;
  long mobile = 0;
  for (std::size_t i = 0; i < o.particles.size(); ++i) mobile += o.particles.isFixed(i) ? 0 : 1;
  double maxOverlap = 0.0;
  for (const Contact& c : o.contacts) maxOverlap = std::max(maxOverlap, c.overlap);
  return {
      {"version", GRANPILE_VERSION},
      {"converged", o.relax.converged()},
      {"aborted",
       o.relax.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.relax.reason)},
      {"relax_method", choiceName("relax.method", plan.settings.method)},
      {"minimum_verified", o.relax.minimumVerified ? nlohmann::json(*o.relax.minimumVerified)
                                                   : nlohmann::json(nullptr)},
      {"newton", o.relax.newton ? newtonJson(*o.relax.newton, o) : nlohmann::json(nullptr)},
      {"md", plan.settings.method == RelaxMethod::Md
                 ? nlohmann::json{{"adaptive_damping", plan.settings.md.adaptiveDamping},
                                  {"final_global_damping", o.relax.last.globalDamping}}
                 : nlohmann::json(nullptr)},
      {"n_particles", o.particles.size()},
      {"n_mobile", mobile},
      {"n_contacts", o.contacts.size()},
      {"steps", o.relax.last.step},
      {"sim_time", o.relax.last.time},
      {"wall_seconds", o.wallSeconds},
      {"threads", omp_get_max_threads()},
      {"ke_over_pe", o.relax.last.keOverPe},
      {"max_residual_force_over_weight", o.relax.last.maxResidual},
      {"max_residual_torque_over_weight_radius", o.relax.last.maxTorqueResidual},
      {"shapes", shapesJson(o.particles)},
      {"disorder", disorderJson(o)},
      {"row1_sum_Szz_dX", o.analysis.row1SumSzzDx},
      {"row1_center_Sxx_over_Szz", o.analysis.row1CentreSxxOverSzz},
      {"bottom_load_over_weight", o.analysis.bottomLoadOverWeight},
      {"friction", frictionJson(o)},
      {"max_overlap_over_d0", maxOverlap / plan.pile.diameter},
      {"neighbor_list_builds", o.neighborBuilds},
      {"contact_law", nameOf(plan.world.law)},
      {"contact_network",
       {{"centre", regionJson(o.analysis.network.centre)},
        {"shoulders", regionJson(o.analysis.network.shoulders)}}},
      {"derived",
       {{"grain_mass", plan.derived.mass},
        {"stiffness", plan.derived.stiffness},
        {"damping", plan.derived.damping},
        {"design_overlap", plan.derived.designOverlap},
        {"linear_stiffness", plan.derived.linearStiffness},
        {"contact_time", plan.derived.contactTime},
        {"slowest_frequency", plan.derived.slowestFrequency},
        {"dt", plan.settings.dt},
        {"global_damping", plan.settings.md.globalDamping},
        {"damping_window", plan.settings.md.dampingWindow},
        {"ramp_time", plan.settings.md.rampTime},
        {"abort_ke_rising_checks", plan.settings.md.abortKeRisingChecks},
        {"abort_stagnant_checks", plan.settings.abortStagnantChecks},
        {"skin", plan.settings.skin}}},
      {"scenario", scenarioJson(plan.spec)},
  };
}

namespace {
// [fields]: the coarse-grained fields of the final state, in the units of S.
CgFields endFields(const RunOutcome& o, double& stressScale) {
  const FieldsSection& spec = o.plan.spec.fields;
  const double d0 = o.plan.pile.diameter;
  const CgKernel kernel(spec.kernel, *spec.width * d0);
  const CgGrid grid = CgGrid::covering(o.particles, spec.grid * d0, kernel.cutoff());
  const PileFrame frame = pileFrame(o.particles, d0, o.plan.world.referenceGravity());
  stressScale = frame.width / frame.mobileWeight;
  return coarseGrain(o.particles, o.contacts, kernel, grid, o.plan.world.gravity);
}
}  // namespace

void writeRunOutputs(const std::filesystem::path& dir, const RunOutcome& o, RunFiles which) {
  using Text = std::function<void(TextStream&)>;
  std::vector<std::pair<const char*, Text>> files = {
      {"rows.csv", [&](TextStream& out) { writeRowsCsv(out, o.particles, o.analysis); }}};
  if (which == RunFiles::All)
    files = {
        {"particles.csv",
         [&](TextStream& out) { writeParticlesCsv(out, o.particles, o.analysis); }},
        {"contacts.csv", [&](TextStream& out) { writeContactsCsv(out, o.contacts); }},
        {"rows.csv", [&](TextStream& out) { writeRowsCsv(out, o.particles, o.analysis); }},
        {"particles.vtu",
         [&](TextStream& out) { writeParticlesVtu(out, o.particles, o.analysis); }},
        {"contacts.vtu", [&](TextStream& out) { writeContactsVtu(out, o.particles, o.contacts); }},
    };
  CgFields fields;
  double stressScale = 0.0;
  if (which == RunFiles::All && o.plan.spec.fields.width) {
    fields = endFields(o, stressScale);
    files.emplace_back("fields.csv",
                       [&](TextStream& out) { writeFieldsCsv(out, fields, stressScale); });
    files.emplace_back("fields.vti",
                       [&](TextStream& out) { writeFieldsVti(out, fields, stressScale); });
  }
  if (which == RunFiles::All && !o.particles.shapes.empty()) {
    files.emplace_back("polygons.vtu",
                       [&](TextStream& out) { writePolygonsVtu(out, o.particles, o.analysis); });
  }
  // Formatting the numbers is most of the time, and
  // the files are independent: one per thread. An exception may not leave an OpenMP thread, so
  // each task keeps its own, and the first one is rethrown.
  std::vector<std::exception_ptr> failures(files.size());
  parallelTasks(static_cast<int>(files.size()), [&](int k) {
    const auto& file = files[static_cast<std::size_t>(k)];
    try {
      writeFileAtomically(dir / file.first, [&](std::ostream& stream) {
        TextStream out(stream);
        file.second(out);
      });
    } catch (...) {
      failures[static_cast<std::size_t>(k)] = std::current_exception();
    }
  });
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  // Last: a summary.json next to the CSVs says the set is complete.
  writeFileAtomically(dir / "summary.json", summaryJson(o).dump(2) + "\n");
}

}  // namespace granpile
