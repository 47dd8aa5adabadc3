// Coarse-grained fields: the kernels integrate to 1 and their line integrals match quadrature;
// on a static pile the fields obey momentum balance to round-off, near the base too; the
// support integrates to the weight and the stress to the contacts' virial.

#include "granpile/analysis/coarse_grain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "granpile/scenario/run_scenario.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

const CgKernelKind kKinds[] = {CgKernelKind::Gauss, CgKernelKind::Lucy, CgKernelKind::Heaviside};

TEST(CgKernel, IntegratesToOneOverThePlane) {
  for (const CgKernelKind kind : kKinds) {
    const CgKernel k(kind, 1.0);
    // Midpoint sums in polar rings: smooth kernels converge fast, the Heaviside disk exactly.
    double sum = 0.0;
    const int rings = 200000;
    const double dr = k.cutoff() / rings;
    for (int m = 0; m < rings; ++m) {
      const double r = (m + 0.5) * dr;
      sum += k.at(r * r) * 2.0 * M_PI * r * dr;
    }
    EXPECT_NEAR(sum, 1.0, 1e-9) << static_cast<int>(kind);
  }
}

TEST(CgKernel, ItsLineIntegralIsTheQuadratureOfThePointValues) {
  for (const CgKernelKind kind : kKinds) {
    const CgKernel k(kind, 0.7);
    for (const double h : {0.0, 0.1, 0.9, 1.5, 2.5}) {
      for (const auto& [t1, t2] :
           {std::pair{-3.0, 3.0}, std::pair{-0.4, 0.8}, std::pair{0.2, 1.1}}) {
        // Midpoint sums over the part of [t1, t2] inside the support, where phi is smooth.
        const double reach = std::sqrt(std::max(0.0, k.cutoff() * k.cutoff() - h * h));
        const double a = std::max(t1, -reach), b = std::min(t2, reach);
        const int n = 400000;
        double sum = 0.0;
        for (int m = 0; m < n && a < b; ++m) {
          const double t = a + (m + 0.5) * (b - a) / n;
          sum += k.at(h * h + t * t) * (b - a) / n;
        }
        EXPECT_NEAR(k.along(h, t1, t2), sum, 1e-10 * std::max(1.0, sum))
            << static_cast<int>(kind) << " h " << h << " [" << t1 << ", " << t2 << "]";
      }
    }
  }
}

// The weight of a run's mobile grains, N.
double mobileWeight(const RunOutcome& o) {
  double weight = 0.0;
  for (std::size_t i = 0; i < o.particles.size(); ++i) {
    if (!o.particles.isFixed(i)) weight += o.particles.mass[i] * o.plan.world.gravity;
  }
  return weight;
}

// The L = 20 pile relaxed by Newton to a residual of 1e-11 of a weight.
const RunOutcome& staticPile() {
  static const RunOutcome o = runPlan(planRun(parseScenarioText(
      "[pile]\nL = 20\n[relax]\nmethod = \"newton\"\nresidual = 1e-11\n", "pile.toml")));
  return o;
}

TEST(CoarseGrain, ObeysMomentumBalanceToRoundOffNearTheBaseToo) {
  const RunOutcome& o = staticPile();
  ASSERT_TRUE(o.relax.converged());
  const double d0 = o.plan.pile.diameter, g = o.plan.world.gravity;
  for (const CgKernelKind kind : kKinds) {
    const CgKernel kernel(kind, 2.0 * d0);
    const CgGrid grid = CgGrid::covering(o.particles, 0.5 * d0, kernel.cutoff());
    const CgFields f = coarseGrain(o.particles, o.contacts, kernel, grid, g);
    double rhoMax = 0.0, worst = 0.0, supportMax = 0.0;
    for (const double rho : f.density) rhoMax = std::max(rhoMax, rho);
    for (std::size_t k = 0; k < f.balance.size(); ++k) {
      worst = std::max(worst, length(f.balance[k]));
      supportMax = std::max(supportMax, length(f.support[k]));
    }
    // Every term is of order rho g: without the base's support the balance would miss it there.
    EXPECT_GT(supportMax, 0.1 * rhoMax * g) << static_cast<int>(kind);
    EXPECT_LT(worst, 1e-9 * rhoMax * g) << static_cast<int>(kind);
  }
}

TEST(CoarseGrain, TheSupportIntegratesToTheWeightAndTheStressToTheVirial) {
  const RunOutcome& o = staticPile();
  const double d0 = o.plan.pile.diameter, g = o.plan.world.gravity;
  const double weight = mobileWeight(o);
  Stress2 virial;
  for (const Contact& c : o.contacts) {
    const Vec2 l = o.particles.position[c.j] - o.particles.position[c.i], f = c.force();
    virial = {virial.xx + l.x * f.x, virial.zz + l.z * f.z, virial.xz + l.x * f.z,
              virial.zx + l.z * f.x};
  }
  // Grid sums at d0/4 approximate the plane's integrals: the shifted gaussian has a kink at its
  // cutoff, Lucy's polynomial is smooth there (measured: support 8.5e-6 and 7.5e-7 of the
  // weight, stress 1.6e-8 and 1.7e-9 of the virial).
  for (const auto& [kind, supportTolerance, stressTolerance] :
       {std::tuple{CgKernelKind::Gauss, 3e-5, 1e-7}, std::tuple{CgKernelKind::Lucy, 3e-6, 1e-8}}) {
    const CgKernel kernel(kind, 2.0 * d0);
    const CgGrid grid = CgGrid::covering(o.particles, 0.25 * d0, kernel.cutoff());
    const CgFields f = coarseGrain(o.particles, o.contacts, kernel, grid, g);
    const double cell = grid.spacing * grid.spacing;
    Vec2 support;
    Stress2 total;
    for (std::size_t k = 0; k < f.support.size(); ++k) {
      support += cell * f.support[k];
      const Stress2& s = f.stress[k];
      total = {total.xx + cell * s.xx, total.zz + cell * s.zz, total.xz + cell * s.xz,
               total.zx + cell * s.zx};
    }
    EXPECT_NEAR(support.z, weight, supportTolerance * weight) << static_cast<int>(kind);
    EXPECT_NEAR(support.x, 0.0, supportTolerance * weight);
    EXPECT_NEAR(total.zz, virial.zz, stressTolerance * virial.zz) << static_cast<int>(kind);
    EXPECT_NEAR(total.xx, virial.xx, stressTolerance * virial.zz);
  }
}

TEST(CoarseGrain, AlongALineAboveTheBaseSzzIntegratesToTheWeight) {
  // The vertical force across a horizontal line is the integral of sigma_zz along it. Between
  // the fixed row (z = 0) and row 1 (z1 = sqrt(3)/2 d0), with a kernel narrower than half that
  // gap, every contact of row 1 with the base crosses the line and nothing else reaches it: the
  // integral is the whole weight (a wider kernel spreads the line over several rows). The sum
  // over points d0/160 apart stands for the integral (at d0/40: within 4.8e-8).
  const RunOutcome& o = staticPile();
  const double d0 = o.plan.pile.diameter, g = o.plan.world.gravity;
  const double weight = mobileWeight(o);
  const CgKernel kernel(CgKernelKind::Lucy, 0.2 * d0);  // cut off at 0.4 d0
  CgGrid line;
  line.spacing = d0 / 160.0;
  line.origin = {-12.0 * d0, 0.25 * std::sqrt(3.0) * d0};
  line.nx = 24 * 160 + 1;
  line.nz = 1;
  const CgFields f = coarseGrain(o.particles, o.contacts, kernel, line, g);
  double flux = 0.0;
  for (const Stress2& s : f.stress) flux += s.zz * line.spacing;
  EXPECT_NEAR(flux, weight, 1e-9 * weight);
}

}  // namespace
}  // namespace granpile

namespace granpile {
namespace {

// The paper's linear L = 100 pile, static by Newton.
const RunOutcome& paperPile() {
  static const RunOutcome o = runPlan(
      planRun(parseScenarioFile(std::string(GRANPILE_SOURCE_DIR) + "/scenarios/paper/linear.toml",
                                {"relax.method=\"newton\"", "relax.residual=1e-10"})));
  return o;
}

// S_zz of the coarse field at (x, z) with a Lucy kernel of width w.
double coarseSzz(const RunOutcome& o, double w, Vec2 at) {
  const double d0 = o.plan.pile.diameter;
  const CgKernel kernel(CgKernelKind::Lucy, w * d0);
  CgGrid grid;
  grid.origin = at;
  grid.spacing = d0;
  grid.nx = grid.nz = 1;
  const CgFields f = coarseGrain(o.particles, o.contacts, kernel, grid, o.plan.world.gravity);
  return f.stress[0].zz * 100.0 * d0 / mobileWeight(o);  // S = sigma l / (m g), l = L d0
}

TEST(CoarseGrain, TheFieldPlateausAsTheWidthGrowsFromOneToThreeDiameters) {
  // Inside the pile S_zz changes on the scale of the pile, not of a grain: widths from 1 to 3 d0
  // give the same field within 0.5 % (measured: 0.3 %).
  const RunOutcome& o = paperPile();
  const double d0 = o.plan.pile.diameter;
  for (const Vec2 at : {Vec2{0.0, 8.0 * d0}, Vec2{-15.0 * d0, 5.0 * d0}}) {
    const double mid = coarseSzz(o, 2.0, at);
    for (const double w : {1.0, 1.5, 3.0}) EXPECT_NEAR(coarseSzz(o, w, at), mid, 5e-3 * mid) << w;
  }
}

TEST(CoarseGrain, AtTheBottomItIsTheGrainsStressAveragedOverAWidth) {
  // At row 1's height the kernel (w = 2 d0, cut at 4 d0) takes the fixed row and rows 1 to 4:
  // the field, over the share of the plane the grains' lattice cells fill there (the kernel
  // reaches below the base), is the kernel's average of the grains' S_zz (Eq. 3) within 2 %
  // (measured: 1.4 %); the contacts' stress is spread along their branches instead of kept at
  // the grains' centres.
  const RunOutcome& o = paperPile();
  const double d0 = o.plan.pile.diameter;
  const double z1 = 0.5 * std::sqrt(3.0) * d0;
  const CgKernel kernel(CgKernelKind::Lucy, 2.0 * d0);
  for (const double x : {-30.0, -15.0, 0.0}) {
    const Vec2 at{x * d0, z1};
    double cells = 0.0, sum = 0.0, weights = 0.0;
    for (std::size_t i = 0; i < o.particles.size(); ++i) {
      const double phi = kernel.at(lengthSquared(o.particles.position[i] - at));
      cells += phi * o.analysis.volume[i];
      sum += phi * o.analysis.stress[i].zz;
      weights += phi;
    }
    const double averaged = sum / weights;
    EXPECT_NEAR(coarseSzz(o, 2.0, at) / cells, averaged, 0.02 * averaged) << x;
  }
}

}  // namespace
}  // namespace granpile
