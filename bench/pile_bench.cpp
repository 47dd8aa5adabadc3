// Benchmarks on the paper's pile, built by the same scenario code as the CLI and the tests.
//   gearStep/<law>/L               steps/s and particle-steps/s of the MD step, mid-relaxation
//   gearSpeedup/<law>/L            the MD step's speed-up on 2 threads against 1, in one process
//   timeToStatic/<law>_<method>/L  wall time from rest to a residual of 1e-6 (MD, FIRE) or 1e-10
//                                 (Newton)
//   factorise/<kind>/L             Newton's sparse Cholesky factorisation of the pile's Hessian
//   fields/<kernel>/L              the coarse-grained fields of the static pile (Newton's), width
//                                 2 d0 on a grid of d0/2

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "granpile/analysis/coarse_grain.hpp"
#include "granpile/energy/pile_energy.hpp"
#include "granpile/linalg/sparse_cholesky.hpp"
#include "granpile/neighbor/verlet_list.hpp"
#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

RunPlan paperPlan(const std::string& law, long bottomCount,
                  const std::vector<std::string>& more = {}) {
  const std::string path = std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/" + law + ".toml";
  std::vector<std::string> overrides = {"pile.L=" + std::to_string(bottomCount)};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return planRun(parseScenarioFile(path, overrides));
}

// Each iteration is the 100 steps between two checks of a relaxation (Simulation::advance, whose
// corrector and next predictor share a loop); seconds_per_step is the time per step.
void gearStep(benchmark::State& state, const std::string& law) {
  constexpr long kSteps = 100;
  const RunPlan plan = paperPlan(law, state.range(0));
  Simulation sim(plan.world, plan.settings);
  sim.advance(500);  // past the start, contacts closing
  const long buildsBefore = sim.neighbors().builds();
  for (auto _ : state) sim.advance(kSteps);
  const auto n = static_cast<double>(plan.world.particles.size());
  const auto steps = static_cast<double>(kSteps);
  state.counters["particles"] = n;
  // The list's (serial) builds per step within the timed steps.
  state.counters["list_builds_per_step"] =
      benchmark::Counter(static_cast<double>(sim.neighbors().builds() - buildsBefore) / steps,
                         benchmark::Counter::kAvgIterations);
  state.counters["seconds_per_step"] = benchmark::Counter(
      steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(n * steps, benchmark::Counter::kIsIterationInvariantRate);
}

// A shared host's speed drifts within minutes by more than the speed-up's own spread, so
// separate one- and two-thread runs cannot resolve it. Here each
// iteration runs kSteps steps on one thread and kSteps on two, back to back, in alternating
// order; the speed-up is the median of the pairs' ratios.
void gearSpeedup(benchmark::State& state, const std::string& law) {
  constexpr long kSteps = 20;
  const RunPlan plan = paperPlan(law, state.range(0));
  Simulation sim(plan.world, plan.settings);
  sim.advance(500);  // past the start, contacts closing
  const int threadsBefore = omp_get_max_threads();
  const auto secondsOn = [&](int threads) {
    omp_set_num_threads(threads);
    const auto start = std::chrono::steady_clock::now();
    sim.advance(kSteps);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<double> ratios;
  bool oneFirst = true;
  for (auto _ : state) {
    const double first = secondsOn(oneFirst ? 1 : 2);
    const double second = secondsOn(oneFirst ? 2 : 1);
    ratios.push_back(oneFirst ? first / second : second / first);
    oneFirst = !oneFirst;
  }
  omp_set_num_threads(threadsBefore);
  std::sort(ratios.begin(), ratios.end());
  state.counters["pairs"] = static_cast<double>(ratios.size());
  state.counters["speedup"] = ratios.empty() ? 0.0 : ratios[ratios.size() / 2];
  state.counters["speedup_q1"] = ratios.empty() ? 0.0 : ratios[ratios.size() / 4];
  state.counters["speedup_q3"] = ratios.empty() ? 0.0 : ratios[3 * ratios.size() / 4];
}

// To a residual of 1e-6 of a grain's weight, where the stresses have settled (Newton: 1e-10).
void timeToStatic(benchmark::State& state, const std::string& law, const std::string& method) {
  const std::string residual = method == "newton" ? "1e-10" : "1e-6";
  const RunPlan plan = paperPlan(law, state.range(0),
                                 {"relax.residual=" + residual, "relax.method=\"" + method + "\""});
  long steps = 0;
  for (auto _ : state) {
    const RunOutcome o = runPlan(plan);
    steps = o.relax.last.step;
    benchmark::DoNotOptimize(o.analysis.row1SumSzzDx);
  }
  state.counters["steps"] = static_cast<double>(steps);
}

void fields(benchmark::State& state, CgKernelKind kind) {
  const RunOutcome o = runPlan(paperPlan("linear", state.range(0), {"relax.method=\"newton\""}));
  const double d0 = o.plan.pile.diameter;
  const CgKernel kernel(kind, 2.0 * d0);
  const CgGrid grid = CgGrid::covering(o.particles, 0.5 * d0, kernel.cutoff());
  for (auto _ : state) {
    const CgFields f = coarseGrain(o.particles, o.contacts, kernel, grid, o.plan.world.gravity);
    benchmark::DoNotOptimize(f.stress.data());
  }
  state.counters["grid_points"] = static_cast<double>(grid.size());
  state.counters["contacts"] = static_cast<double>(o.contacts.size());
}

// The Hessian of the lattice with every touching pair closed at the stiffness of the linear law:
// the pattern (and so the fill and the work) of every Newton iteration, and positive definite.
void factorise(benchmark::State& state, CholeskyKind kind) {
  const RunPlan plan = paperPlan("linear", state.range(0));
  const ParticleStore& p = plan.world.particles;
  const PileEnergy energy(p, plan.world.law, plan.world.gravity);
  VerletList list(plan.settings.skin);
  list.update(p);
  HessianPattern h = energy.hessianPattern(list.pairs());
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(energy.dofs());
  const std::vector<char> touching =
      energy.pairsCloserThan(u, list.pairs(), 1e-6 * plan.settings.skin);
  energy.hessian(u, list.pairs(), h, {touching, plan.derived.linearStiffness});
  SparseCholesky f(kind);
  f.analyse(h.lower, energy.sides());
  for (auto _ : state) {
    if (!f.factorise(h.lower)) state.SkipWithError("not positive definite");
  }
  state.counters["unknowns"] = static_cast<double>(energy.dofs());
}

BENCHMARK_CAPTURE(factorise, simplicial, CholeskyKind::Simplicial)
    ->Arg(100)
    ->Arg(400)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(factorise, supernodal, CholeskyKind::Supernodal)
    ->Arg(100)
    ->Arg(400)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(gearStep, linear, "linear")
    ->Arg(100)
    ->Arg(400)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(gearStep, hertz, "hertz")
    ->Arg(100)
    ->Arg(400)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(gearSpeedup, linear, "linear")
    ->Arg(400)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(gearSpeedup, hertz, "hertz")->Arg(400)->Arg(1000)->Unit(benchmark::kMillisecond);

// Polygon contacts cost far more than disk contacts: the 12-gon pile at the sizes that fit a
// quick run.
BENCHMARK_CAPTURE(gearStep, polygon, "polygon")->Arg(100)->Arg(400)->Unit(benchmark::kMicrosecond);

BENCHMARK_CAPTURE(timeToStatic, linear_md, "linear", "md")->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(timeToStatic, hertz_md, "hertz", "md")->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(timeToStatic, linear_fire, "linear", "fire")
    ->Arg(100)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(timeToStatic, linear_newton, "linear", "newton")
    ->Arg(100)
    ->Arg(400)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(timeToStatic, hertz_newton, "hertz", "newton")
    ->Arg(100)
    ->Arg(400)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(timeToStatic, polygon_md, "polygon", "md")
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(timeToStatic, polygon_fire, "polygon", "fire")
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(timeToStatic, hertz_fire, "hertz", "fire")
    ->Arg(100)
    ->Arg(400)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(fields, lucy, CgKernelKind::Lucy)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(fields, gauss, CgKernelKind::Gauss)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace granpile

BENCHMARK_MAIN();
