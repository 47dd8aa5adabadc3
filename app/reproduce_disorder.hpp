#pragma once
/// `granpile reproduce --disorder`: Luding's set-up (Phys. Rev. E 55, 4720 (1997)) on the paper's
/// L = 100 pile. Ensembles of size disorder grown to r = 2/3000, 2/300 and 1/30 against the
/// monodisperse pile, and single vacancies in row 7, R = 3, 5, 7 grains from the right end,
/// under the linear and the Hertz law against their intact piles, and one disordered pile with
/// all its files; then the figures and
/// report-disorder.md/html (python/disorder_report.py).

#include <filesystem>
#include <string>

namespace granpile {

/// The runs into `out` from `scenarioDir`'s linear.toml and hertz.toml, `realisations` per
/// ensemble; returns the worst exit status.
int reproduceDisorderCommand(const std::filesystem::path& out, const std::string& scenarioDir,
                             long realisations);

}  // namespace granpile
