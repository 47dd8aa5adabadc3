// The friction law of one contact: the spring force within Coulomb's limit, the reset at the
// limit (LAMMPS's linear_history rule), the rolling torque, and Mindlin's k_t ~ sqrt(delta)
// under the Hertz law.

#include <gtest/gtest.h>

#include <cmath>

#include "granpile/contact/frictional_pairs.hpp"

namespace granpile {
namespace {

Friction friction(double mu, double gamma = 0.0) {
  Friction f;
  f.coefficient = mu;
  f.damping = gamma;
  return f;
}

TEST(FrictionLaw, WithinTheLimitTheSpringAndDashpotActAsTheyAre) {
  const Friction f = friction(0.5, 0.02);
  const double kn = 700.0, kt = 2.0 / 7.0 * kn;
  // spring 1e-4 m moved by 2e-5 m, at v_t = 0.1 m/s, under F_n = 1 N: -k_t xi - gamma v_t.
  const SpringForce s = f.tangential(1e-4, 2e-5, 0.1, kn, 1.0);
  EXPECT_DOUBLE_EQ(s.spring, 1.2e-4);
  EXPECT_DOUBLE_EQ(s.force, -kt * 1.2e-4 - 0.02 * 0.1);
  EXPECT_FALSE(s.slip);
  EXPECT_DOUBLE_EQ(s.energy, 0.5 * kt * 1.2e-4 * 1.2e-4);
}

TEST(FrictionLaw, BeyondTheLimitTheSpringIsResetSoThatTheForceIsTheLimit) {
  const Friction f = friction(0.3, 0.05);
  const double kn = 1e4, kt = 2.0 / 7.0 * kn, vt = -0.2;
  for (const double fn : {2.0, -0.5}) {  // the limit takes |F_n|, dashpot and all
    const SpringForce s = f.tangential(-1e-3, -1e-3, vt, kn, fn);
    EXPECT_TRUE(s.slip);
    EXPECT_DOUBLE_EQ(s.force, 0.3 * std::abs(fn));  // opposes the negative slide
    EXPECT_DOUBLE_EQ(s.spring, -(0.3 * std::abs(fn) + 0.05 * vt) / kt);
    // Read again as it is: the force is at the limit, and counts as sliding.
    const SpringForce again = f.tangential(s.spring, 0.0, vt, kn, fn);
    EXPECT_NEAR(again.force, s.force, 1e-15);
    EXPECT_TRUE(again.slip);
  }
}

TEST(FrictionLaw, TheRollingTorqueIsASpringLimitedToMuRTimesReducedRadiusTimesFn) {
  Friction f;
  f.rollingCoefficient = 0.1;
  const double kn = 1e4, radius = 5e-4, fn = 0.3;
  const double kr = 2.25 * kn * std::pow(0.1 * radius, 2);
  const SpringForce small = f.rolling(0.0, 1e-3, kn, radius, fn);
  EXPECT_DOUBLE_EQ(small.force, -kr * 1e-3);
  EXPECT_FALSE(small.slip);
  const SpringForce large = f.rolling(0.0, 1.0, kn, radius, fn);
  EXPECT_TRUE(large.slip);
  EXPECT_DOUBLE_EQ(large.force, -0.1 * radius * fn);
  EXPECT_DOUBLE_EQ(large.spring, 0.1 * radius * fn / kr);
}

TEST(FrictionLaw, UnderHertzTheTangentialStiffnessGrowsAsTheSquareRootOfTheOverlap) {
  // Mindlin: k_t = ratio dF_n/d(delta) = ratio (3/2) k sqrt(delta); a spring moved by the same
  // slide at a four times larger overlap pushes back twice as hard.
  const HertzLaw law({1e8, 0.0});
  const Friction f = friction(10.0);
  ParticleStore p;
  p.add({0.0, 0.0}, 1e-3, 1e-5, false, 1);
  p.add({2e-3, 0.0}, 1e-3, 1e-5, false, 1);
  const std::vector<Vec2> moved = {{0.0, 0.0}, {0.0, 1e-7}};
  const std::vector<double> turned = {0.0, 0.0};
  const FrictionStep step{f, {}, {moved, turned, 1.0}, {}};
  const auto force = [&](double overlap) {
    return frictionalDiskForce(law, step, IndexPair{0, 1}, {1.0, 0.0}, overlap, {}, p).tangent;
  };
  const double ratio = 2.0 / 7.0;
  EXPECT_DOUBLE_EQ(force(1e-6).force, -ratio * 1.5e8 * std::sqrt(1e-6) * 1e-7);
  EXPECT_NEAR(force(4e-6).force / force(1e-6).force, 2.0, 1e-12);
}

}  // namespace
}  // namespace granpile
