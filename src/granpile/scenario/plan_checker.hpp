#pragma once
/// The failure of a scenario check: an InputError naming the key and where it was set.

#include <fmt/format.h>

#include <string>

#include "granpile/core/errors.hpp"
#include "granpile/scenario/scenario_spec.hpp"

namespace granpile {

/// Checks keys of one scenario against each other.
class PlanChecker {
 public:
  explicit PlanChecker(const ScenarioSpec& spec) : spec_(spec) {}

  /// Throws InputError "where: key message", where the key's origin ("file.toml:12", "--set").
  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    auto it = spec_.origin.find(key);
    const std::string where = it != spec_.origin.end() ? it->second : spec_.source;
    throw InputError(fmt::format("{}: {} {}", where, key, message));
  }
  /// Whether the scenario set `key`.
  bool given(const std::string& key) const { return spec_.origin.contains(key); }

 private:
  const ScenarioSpec& spec_;
};

}  // namespace granpile
