// Size disorder: a seed gives one pile, and the drawn sizes follow their distribution (means and
// spreads within a few standard errors of their exact values, bounds exact).

#include "granpile/scenario/pile_disorder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "granpile/scenario/pile_builder.hpp"

namespace granpile {
namespace {

constexpr double kD0 = 1.5e-3;

ParticleStore bigPile() {
  return buildPile30({.bottomCount = 400});  // 26 733 grains, 26 333 of them mobile
}

// The mobile grains' xi = d/d0 - 1.
std::vector<double> xiOf(const ParticleStore& p, const std::vector<double>& diameters) {
  std::vector<double> xi;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.isFixed(i)) xi.push_back(diameters[i] / kD0 - 1.0);
  }
  return xi;
}

double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double variance(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0.0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

TEST(PileDisorder, ASeedGivesOnePileAndAnotherSeedAnother) {
  const ParticleStore p = bigPile();
  DisorderSection d;
  d.size = 1.0 / 30.0;
  d.seed = 7;
  const std::vector<double> a = disorderedDiameters(p, d, kD0);
  EXPECT_EQ(a, disorderedDiameters(p, d, kD0));
  d.seed = 8;
  const std::vector<double> b = disorderedDiameters(p, d, kD0);
  long same = 0;
  for (std::size_t i = 0; i < p.size(); ++i) same += !p.isFixed(i) && a[i] == b[i];
  EXPECT_EQ(same, 0);
  // The fixed row keeps d0 unless disorder.bottom.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.isFixed(i)) {
      EXPECT_EQ(a[i], kD0);
    }
  }
  d.bottom = true;
  const std::vector<double> withBottom = disorderedDiameters(p, d, kD0);
  EXPECT_NE(withBottom.front(), kD0);
}

TEST(PileDisorder, UniformSizesFillTheirIntervalWithTheRightMoments) {
  const ParticleStore p = bigPile();
  DisorderSection d;
  d.size = 0.06;
  const std::vector<double> xi = xiOf(p, disorderedDiameters(p, d, kD0));
  const auto n = static_cast<double>(xi.size());
  const double sd = d.size / std::sqrt(12.0);
  EXPECT_GE(*std::min_element(xi.begin(), xi.end()), -0.5 * d.size);
  EXPECT_LE(*std::max_element(xi.begin(), xi.end()), 0.5 * d.size);
  EXPECT_NEAR(mean(xi), 0.0, 4.0 * sd / std::sqrt(n));
  // The variance's standard error for a uniform: sd^2 sqrt(0.8 / n).
  EXPECT_NEAR(variance(xi), sd * sd, 4.0 * sd * sd * std::sqrt(0.8 / n));
}

TEST(PileDisorder, GaussianSizesAreTruncatedAtThreeStandardDeviations) {
  const ParticleStore p = bigPile();
  DisorderSection d;
  d.size = 0.02;
  d.distribution = SizeDistribution::Gaussian;
  const std::vector<double> xi = xiOf(p, disorderedDiameters(p, d, kD0));
  const auto n = static_cast<double>(xi.size());
  EXPECT_LE(*std::max_element(xi.begin(), xi.end(),
                              [](double a, double b) { return std::abs(a) < std::abs(b); }),
            3.0 * d.size);
  EXPECT_NEAR(mean(xi), 0.0, 4.0 * d.size / std::sqrt(n));
  // Truncation at 3 sd leaves a variance of 0.9733 sd^2; its standard error is sd^2 sqrt(2/n).
  EXPECT_NEAR(variance(xi), 0.97334 * d.size * d.size, 4.0 * d.size * d.size * std::sqrt(2.0 / n));
}

TEST(PileDisorder, BidisperseGrainsComeInTheirShare) {
  const ParticleStore p = bigPile();
  DisorderSection d;
  d.distribution = SizeDistribution::Bidisperse;
  d.fraction = 0.3;
  d.ratio = 1.4;
  const std::vector<double> xi = xiOf(p, disorderedDiameters(p, d, kD0));
  const auto n = static_cast<double>(xi.size());
  long large = 0;
  for (double x : xi) {
    EXPECT_TRUE(x == 0.0 || std::abs(x - 0.4) < 1e-15) << x;
    large += x != 0.0;
  }
  EXPECT_NEAR(static_cast<double>(large) / n, d.fraction, 4.0 * std::sqrt(0.3 * 0.7 / n));
  EXPECT_DOUBLE_EQ(lightestMassFactor(d), 1.0);
  d.ratio = 0.6;
  EXPECT_DOUBLE_EQ(lightestMassFactor(d), 0.36);
}

TEST(PileDisorder, ResizedGrainsCarryTheirMassAndInertia) {
  ParticleStore p = buildPile30({.bottomCount = 10});
  const double m0 = p.mass[0];
  DisorderSection d;
  d.size = 0.1;
  const std::vector<double> target = disorderedDiameters(p, d, kD0);
  resizeGrains(p, target, 0.5, kD0, m0, DisorderMass::Area);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double diameter = 0.5 * (kD0 + target[i]);
    EXPECT_DOUBLE_EQ(p.radius[i], 0.5 * diameter);
    EXPECT_DOUBLE_EQ(p.mass[i], m0 * diameter * diameter / (kD0 * kD0));
    EXPECT_DOUBLE_EQ(p.inertia[i], 0.5 * p.mass[i] * p.radius[i] * p.radius[i]);
    EXPECT_EQ(p.isFixed(i), p.layer[i] == 0);
    if (!p.isFixed(i)) {
      EXPECT_DOUBLE_EQ(p.invMass[i], 1.0 / p.mass[i]);
    }
  }
  resizeGrains(p, target, 1.0, kD0, m0, DisorderMass::Constant);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.mass[i], m0);
}

TEST(PileDisorder, VacanciesLeaveTheirSitesEmpty) {
  const ParticleStore full = buildPile30({.bottomCount = 20});
  const ParticleStore holed = buildPile30({.bottomCount = 20, .vacancies = {{2, 0}, {4, 7}}});
  EXPECT_EQ(holed.size() + 2, full.size());
  // Row 2 lost its leftmost grain, row 4 its rightmost (L - 12 = 8 grains).
  long row2 = 0, row4 = 0;
  for (std::size_t i = 0; i < holed.size(); ++i) {
    row2 += holed.layer[i] == 2;
    row4 += holed.layer[i] == 4;
  }
  EXPECT_EQ(row2, 13);
  EXPECT_EQ(row4, 7);
}

}  // namespace
}  // namespace granpile
