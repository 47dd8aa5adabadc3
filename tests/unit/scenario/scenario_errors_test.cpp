// Bad scenarios are rejected before anything runs, with the file, line, key and what is allowed.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <tuple>

#include "granpile/core/errors.hpp"
#include "granpile/relax/simulation.hpp"
#include "granpile/scenario/run_plan.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

using testing::HasSubstr;

std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    planRun(parseScenarioText(text, "bad.toml", overrides));
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ScenarioErrors, MissingFileIsNamed) {
  try {
    parseScenarioFile("/nonexistent/pile.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/pile.toml"));
  }
}

TEST(ScenarioErrors, SyntaxErrorNamesLine) {
  EXPECT_THAT(errorOf("[pile]\nL = 100\nd0 = = 3\n"), HasSubstr("bad.toml:3"));
}

TEST(ScenarioErrors, UnknownKeyIsNamedWithASuggestion) {
  const std::string msg = errorOf("[contact]\nstifness = 3.0\n");
  EXPECT_THAT(msg, HasSubstr("bad.toml:2"));
  EXPECT_THAT(msg, HasSubstr("contact.stifness"));
  EXPECT_THAT(msg, HasSubstr("contact.stiffness"));
}

TEST(ScenarioErrors, WrongTypeNamesKeyAndType) {
  const std::string msg = errorOf("[pile]\nL = \"hundred\"\n");
  EXPECT_THAT(msg, HasSubstr("bad.toml:2"));
  EXPECT_THAT(msg, HasSubstr("pile.L must be an integer"));
  EXPECT_THAT(errorOf("[pile]\nL = 100.5\n"), HasSubstr("pile.L must be an integer"));
}

TEST(ScenarioErrors, NonFiniteNumbersAreRejected) {
  EXPECT_THAT(errorOf("[pile]\nd0 = nan\n"), HasSubstr("pile.d0"));
  EXPECT_THAT(errorOf("[gravity]\ng = inf\n"), HasSubstr("gravity.g"));
}

TEST(ScenarioErrors, OutOfRangeValuesNameKeyAndRange) {
  EXPECT_THAT(errorOf("[pile]\nL = 3\n"),
              HasSubstr("bad.toml:2:5: pile.L must be in [4, 10000] (got 3)"));
  EXPECT_THAT(errorOf("[pile]\nd0 = 0\n"), HasSubstr("pile.d0 must be > 0"));
  EXPECT_THAT(errorOf("[pile]\nd0 = -1e-3\n"),
              HasSubstr("bad.toml:2:6: pile.d0 must be > 0 (got -0.001)"));
  EXPECT_THAT(errorOf("[contact]\nstiffness = -5.0\n"), HasSubstr("contact.stiffness must be > 0"));
  const std::string e = errorOf("[contact]\ne = 1.5\n");
  EXPECT_THAT(e, HasSubstr("contact.e must be one of 0 (linear), 0.5 (hertz)"));
  EXPECT_THAT(errorOf("[contact]\nrestitution = 1.5\n"), HasSubstr("contact.restitution"));
  EXPECT_THAT(errorOf("[relax]\nfactorisation = \"cholesky\"\n"),
              HasSubstr("relax.factorisation must be \"auto\", \"simplicial\" or "
                        "\"supernodal\" (got \"cholesky\")"));
}

TEST(ScenarioErrors, ContradictoryOptionsAreRejected) {
  EXPECT_THAT(errorOf("[contact]\nstiffness = 1e4\nmax_overlap = 1e-4\n"),
              HasSubstr("contradicts contact.stiffness"));
  EXPECT_THAT(errorOf("[contact]\nrestitution = 0.5\ndamping = 0.1\n"),
              HasSubstr("give only one of"));
  EXPECT_THAT(errorOf("[contact]\ne = 0.5\nrestitution = 0.5\n"),
              HasSubstr("contact.restitution is defined only for e = 0"));
}

TEST(ScenarioErrors, UnstableTimeStepIsRejectedWithTheLimit) {
  const std::string msg = errorOf("[relax]\ndt = 1e-4\n");
  EXPECT_THAT(msg, HasSubstr("bad.toml:2:6: relax.dt"));
  EXPECT_THAT(msg, HasSubstr("unstable"));
  EXPECT_THAT(msg, HasSubstr("needs dt <="));
}

TEST(ScenarioErrors, OverridesAreNamedAsSuch) {
  EXPECT_THAT(errorOf("", {"contact.e=2"}), HasSubstr("--set contact.e=2: contact.e"));
  EXPECT_THAT(errorOf("", {"contact.ee=2"}), HasSubstr("unknown key 'contact.ee'"));
  EXPECT_THAT(errorOf("", {"novalue"}), HasSubstr("expected key=value"));
}

TEST(ScenarioParser, OverridesReplaceFileValues) {
  const ScenarioSpec s = parseScenarioText("[pile]\nL = 100\n[contact]\ne = 0\n", "ok.toml",
                                           {"pile.L=40", "contact.e=0.5"});
  EXPECT_EQ(s.pile.bottomCount, 40);
  EXPECT_EQ(s.contact.exponent, 0.5);
  EXPECT_EQ(s.origin.at("pile.L"), "--set pile.L=40");
}

TEST(ScenarioPlan, DerivesStiffnessFromTheDesignOverlap) {
  const RunPlan plan = planRun(parseScenarioText("[contact]\ne = 0.5\nmax_overlap = 2e-4\n", "x"));
  const double fmax = 33 * plan.derived.mass * 9.81 / std::sqrt(3.0);
  EXPECT_NEAR(plan.derived.stiffness * std::pow(2e-4 * 1.5e-3, 1.5), fmax, 1e-9 * fmax);
  EXPECT_NEAR(plan.settings.dt, plan.derived.contactTime / 50.0, 1e-18);
}

// Newton chooses its factorisation by the unknowns it factorises: half of them in a
// mirror-symmetric pile, all of them with relax.mirror_symmetry = false.
TEST(ScenarioPlan, NewtonFactorisesSupernodallyFromTenThousandUnknowns) {
  const auto kindAt = [](int L, const std::string& factorisation, bool mirror) {
    RunPlan plan = planRun(
        parseScenarioText("", "x",
                          {"pile.L=" + std::to_string(L), "relax.method=\"newton\"",
                           "relax.factorisation=" + factorisation,
                           std::string("relax.mirror_symmetry=") + (mirror ? "true" : "false")}));
    std::size_t unknowns = 0;
    for (std::size_t i = 0; i < plan.world.particles.size(); ++i) {
      unknowns += plan.world.particles.isFixed(i) ? 0 : 2;
    }
    plan.settings.maxSteps = 0;  // Newton chooses the kind before its first step
    Simulation sim(plan.world, plan.settings);
    return std::pair{mirror ? unknowns / 2 : unknowns, sim.relax().newton->cholesky};
  };
  for (const auto& [mirror, small, large] : {std::tuple{false, 160, 190}, {true, 230, 270}}) {
    const auto [below, smallKind] = kindAt(small, "\"auto\"", mirror);
    EXPECT_LT(below, 10000u) << mirror;
    EXPECT_EQ(smallKind, CholeskyKind::Simplicial) << mirror;
    const auto [above, largeKind] = kindAt(large, "\"auto\"", mirror);
    EXPECT_GE(above, 10000u) << mirror;
    EXPECT_EQ(largeKind, CholeskyKind::Supernodal) << mirror << " " << above;
  }
  EXPECT_EQ(kindAt(190, "\"simplicial\"", false).second, CholeskyKind::Simplicial);
  EXPECT_EQ(kindAt(40, "\"supernodal\"", true).second, CholeskyKind::Supernodal);
}

TEST(ScenarioPlan, RestitutionGivesTheAnalyticDashpot) {
  const RunPlan plan = planRun(parseScenarioText("[contact]\nrestitution = 0.5\n", "x"));
  const double m = 0.5 * plan.derived.mass;  // reduced mass of two grains
  const double k = plan.derived.stiffness;
  const double mu = plan.derived.damping;
  const double gamma = mu / (2.0 * m);
  const double omega = std::sqrt(k / m - gamma * gamma);
  EXPECT_NEAR(std::exp(-gamma * std::numbers::pi / omega), 0.5, 1e-12);
}

}  // namespace
}  // namespace granpile
