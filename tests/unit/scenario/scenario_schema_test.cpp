// The schema is the one list of keys: the summary's scenario echo, the enumerated keys' choices
// and their validation all come from it.

#include "granpile/scenario/scenario_schema.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "granpile/core/errors.hpp"
#include "granpile/scenario/scenario_parser.hpp"

namespace granpile {
namespace {

using testing::HasSubstr;

const nlohmann::json* at(const nlohmann::json& root, std::string_view dotted) {
  const nlohmann::json* node = &root;
  std::string_view rest = dotted;
  while (true) {
    const auto dot = rest.find('.');
    const std::string part(rest.substr(0, dot));
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
    if (dot == std::string_view::npos) return node;
    rest.remove_prefix(dot + 1);
  }
}

TEST(ScenarioSchema, TheEchoHoldsEveryKey) {
  const nlohmann::json echo = scenarioJson(parseScenarioText("", "x"));
  long checked = 0;
  for (const ScenarioKey& key : scenarioKeys()) {
    EXPECT_NE(at(echo, key.name), nullptr) << key.name << " is missing from the echo";
    ++checked;
  }
  EXPECT_GE(checked, 30);
  EXPECT_EQ(echo["source"], "x");
}

// Each key set in a file comes back in the echo with the value given: numbers, booleans, text
// and the enumerated keys by name.
TEST(ScenarioSchema, TheEchoReturnsTheValuesGiven) {
  const ScenarioSpec spec = parseScenarioText(
      "name = \"mine\"\n[pile]\nL = 40\nshape = \"polygon\"\npolygon_size = \"inscribed\"\n"
      "[contact]\ne = 1\nmodulus = 3e5\n[relax]\nmethod = \"fire\"\nfactorisation = "
      "\"supernodal\"\nmirror_symmetry = false\n",
      "x");
  const nlohmann::json echo = scenarioJson(spec);
  EXPECT_EQ(*at(echo, "name"), "mine");
  EXPECT_EQ(*at(echo, "pile.L"), 40);
  EXPECT_EQ(*at(echo, "pile.shape"), "polygon");
  EXPECT_EQ(*at(echo, "pile.polygon_size"), "inscribed");
  EXPECT_EQ(*at(echo, "contact.modulus"), 3e5);
  EXPECT_TRUE(at(echo, "contact.stiffness")->is_null());  // unset optional
  EXPECT_EQ(*at(echo, "relax.method"), "fire");
  EXPECT_EQ(*at(echo, "relax.factorisation"), "supernodal");
  EXPECT_EQ(*at(echo, "relax.mirror_symmetry"), false);
}

// An enumerated key is held as its enum, and a value outside its choices is refused with them.
TEST(ScenarioSchema, EnumeratedKeysTakeTheirChoicesOnly) {
  long checked = 0;
  for (const ScenarioKey& key : scenarioKeys()) {
    const auto& choices = key.allowed.choices;
    if (choices.empty()) continue;
    ++checked;
    for (std::size_t k = 0; k < choices.size(); ++k) {
      const ScenarioSpec spec =
          parseScenarioText("", "x", {fmt::format("{}=\"{}\"", key.name, choices[k])});
      EXPECT_EQ(key.field.get(spec), static_cast<long>(k)) << key.name << " " << choices[k];
      EXPECT_THAT(key.allowed.text, HasSubstr(fmt::format("\"{}\"", choices[k])));
    }
    try {
      parseScenarioText("", "x", {fmt::format("{}=\"nonsense\"", key.name)});
      ADD_FAILURE() << key.name << " took \"nonsense\"";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(fmt::format("{} must be {} (got \"nonsense\")", key.name,
                                                  key.allowed.text)));
    }
  }
  // pile.builder, pile.shape, pile.polygon_size, relax.method, relax.factorisation,
  // disorder.distribution, disorder.mass, disorder.protocol, analysis.volume, fields.kernel
  EXPECT_EQ(checked, 10);
}

}  // namespace
}  // namespace granpile
