#include "granpile/scenario/scenario_parser.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

#include "granpile/core/errors.hpp"
#include "granpile/io/input_file.hpp"
#include "granpile/scenario/scenario_schema.hpp"

namespace granpile {
namespace {

std::string where(const ScenarioSpec& spec, const std::string& key, const toml::node& node) {
  if (auto it = spec.origin.find(key); it != spec.origin.end()) return it->second;
  return fmt::format("{}:{}:{}", spec.source, node.source().begin.line, node.source().begin.column);
}

std::string gotType(const toml::node& node) {
  std::ostringstream type;
  type << node.type();
  const bool vowel = std::string_view("aeiou").find(type.str().front()) != std::string_view::npos;
  return fmt::format("got {} {}", vowel ? "an" : "a", type.str());
}

KeyValue readValue(const ScenarioSpec& spec, const std::string& key, const ScenarioKey& decl,
                   const toml::node& node) {
  const auto bad = [&](std::string_view what) {
    return InputError(fmt::format("{}: {} must be {} ({})", where(spec, key, node), key,
                                  keyTypeName(decl.type), what));
  };
  const auto checked = [&](double v) {
    if (decl.allowed.accepts && !decl.allowed.accepts(v)) {
      throw InputError(fmt::format("{}: {} must be {} (got {})", where(spec, key, node), key,
                                   decl.allowed.text, v));
    }
  };
  switch (decl.type) {
    case KeyType::Integer:
      if (auto v = node.value_exact<int64_t>()) {
        checked(static_cast<double>(*v));
        return static_cast<long>(*v);
      }
      throw bad(gotType(node));
    case KeyType::Number: {
      double v = 0.0;
      if (auto i = node.value_exact<int64_t>()) {
        v = static_cast<double>(*i);
      } else if (auto d = node.value_exact<double>()) {
        v = *d;
      } else {
        throw bad(gotType(node));
      }
      if (!std::isfinite(v)) throw bad(fmt::format("got {}", v));
      checked(v);
      return v;
    }
    case KeyType::Boolean:
      if (auto b = node.value_exact<bool>()) return *b;
      throw bad(gotType(node));
    case KeyType::Text: {
      const auto s = node.value_exact<std::string>();
      if (!s) throw bad(gotType(node));
      if (decl.allowed.choices.empty()) return *s;
      const auto& choices = decl.allowed.choices;
      const auto it = std::find(choices.begin(), choices.end(), *s);
      if (it == choices.end()) {
        throw InputError(fmt::format("{}: {} must be {} (got \"{}\")", where(spec, key, node), key,
                                     decl.allowed.text, *s));
      }
      return static_cast<long>(it - choices.begin());
    }
    case KeyType::IntegerPairs: {
      const toml::array* list = node.as_array();
      if (list == nullptr) throw bad(gotType(node));
      IntegerPairs pairs;
      for (const toml::node& entry : *list) {
        const toml::array* pair = entry.as_array();
        const auto first =
            pair && pair->size() == 2 ? (*pair)[0].value_exact<int64_t>() : std::nullopt;
        const auto second =
            pair && pair->size() == 2 ? (*pair)[1].value_exact<int64_t>() : std::nullopt;
        if (!first || !second) {
          throw bad(fmt::format("entry {} is not a pair of integers", pairs.size() + 1));
        }
        pairs.push_back({static_cast<long>(*first), static_cast<long>(*second)});
      }
      return pairs;
    }
  }
  throw bad("unknown kind");
}

void applyTable(ScenarioSpec& spec, const toml::table& table, const std::string& prefix) {
  for (const auto& [name, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(name.str()) : fmt::format("{}.{}", prefix, name.str());
    if (const auto* sub = node.as_table()) {
      applyTable(spec, *sub, key);
      continue;
    }
    const ScenarioKey* decl = findScenarioKey(key);
    if (decl == nullptr) {
      const std::string near = nearestScenarioKey(key);
      throw InputError(
          fmt::format("{}: unknown key '{}'{}; 'granpile run --help-scenario' lists every key",
                      where(spec, key, node), key,
                      near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
    }
    decl->field.set(spec, readValue(spec, key, *decl, node));
    spec.origin.try_emplace(key, where(spec, key, node));
  }
}

// Puts one "--set a.b=value" into the parsed table, creating sub-tables as needed.
void applyOverride(toml::table& root, ScenarioSpec& spec, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(fmt::format("--set {}: expected key=value, e.g. --set contact.e=0.5", text));
  }
  const std::string key = text.substr(0, eq);
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + text.substr(eq + 1));
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"value", text.substr(eq + 1)}};  // a bare word is a string
  }
  if (parsed.get("value")->is_table()) {
    throw InputError(fmt::format(
        "--set {}: sets one key, not a table (a table would replace the file's whole [{}]); "
        "give each key on its own, e.g. --set {}.L=10",
        text, key, key));
  }
  toml::table* table = &root;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot - start);
    auto [it, inserted] = table->emplace(part, toml::table{});
    table = it->second.as_table();
    if (table == nullptr)
      throw InputError(fmt::format("--set {}: '{}' is not a table", text, part));
    start = dot + 1;
  }
  table->insert_or_assign(key.substr(start), *parsed.get("value"));
  spec.origin[key] = fmt::format("--set {}", text);
}

}  // namespace

ScenarioSpec parseScenarioText(std::string_view text, const std::string& sourceName,
                               const std::vector<std::string>& overrides) {
  ScenarioSpec spec;
  spec.source = sourceName;
  spec.text = std::string(text);
  spec.overrides = overrides;
  toml::table root;
  try {
    root = toml::parse(text, sourceName);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", sourceName,
                                 e.source().begin.line, e.source().begin.column, e.description()));
  }
  for (const auto& o : overrides) applyOverride(root, spec, o);
  applyTable(spec, root, "");
  return spec;
}

ScenarioSpec parseScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  return parseScenarioText(readInputFile(path, "scenario file"), path, overrides);
}

}  // namespace granpile
