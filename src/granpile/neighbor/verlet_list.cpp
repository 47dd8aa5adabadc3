#include "granpile/neighbor/verlet_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "granpile/core/errors.hpp"
#include "granpile/core/parallel.hpp"

namespace granpile {

VerletList::VerletList(double skin, bool keepsSprings) : skin_(skin), keepsSprings_(keepsSprings) {
  GRANPILE_ASSERT(skin > 0.0, "skin must be positive");
}

void VerletList::build(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  std::vector<IndexPair> oldPairs;
  std::vector<ContactSpring> oldSprings;
  if (keepsSprings_) {
    oldPairs.swap(pairs_);
    oldSprings.swap(springs_);
  }
  pairs_.clear();
  builtAt_.assign(particles.position.begin(), particles.position.end());
  ++builds_;
  buildPairs(particles);
  // The list grew by doubling: up to half of its room may be empty.
  if (pairs_.capacity() > pairs_.size() + pairs_.size() / 2) pairs_.shrink_to_fit();
  blocks_ = PairBlocks::of(pairs_, n);
  if (keepsSprings_) carrySprings(oldPairs, oldSprings);
}

void VerletList::carrySprings(std::span<const IndexPair> oldPairs,
                              std::span<const ContactSpring> old) {
  springs_.assign(pairs_.size(), ContactSpring{});
  const auto before = [](IndexPair a, IndexPair b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  };
  std::size_t k = 0;
  for (std::size_t m = 0; m < oldPairs.size(); ++m) {
    while (k < pairs_.size() && before(pairs_[k], oldPairs[m])) ++k;
    if (k < pairs_.size() && pairs_[k] == oldPairs[m]) springs_[k] = old[m];
  }
}

void VerletList::restore(std::vector<IndexPair> pairs, std::vector<Vec2> builtAt, long builds,
                         std::vector<ContactSpring> springs) {
  if (springs.size() != (keepsSprings_ ? pairs.size() : 0)) {
    throw InputError(
        fmt::format("a neighbour list of {} pairs with {} contact springs cannot "
                    "continue a run {} friction",
                    pairs.size(), springs.size(), keepsSprings_ ? "with" : "without"));
  }
  pairs_ = std::move(pairs);
  springs_ = std::move(springs);
  builtAt_ = std::move(builtAt);
  builds_ = builds;
  blocks_ = PairBlocks::of(pairs_, builtAt_.size());
}

void VerletList::buildPairs(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  if (n == 0) return;

  // Square cells at least as wide as the largest interaction range, so that every partner of a
  // particle lies in its own or one of the 8 adjacent cells. Non-finite positions (a blown-up
  // run, caught at the next check) are left out of the list.
  double maxRadius = 0.0;
  Vec2 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec2 hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 x = particles.position[i];
    if (!std::isfinite(x.x) || !std::isfinite(x.z)) continue;
    maxRadius = std::max(maxRadius, particles.radius[i]);
    lo = {std::min(lo.x, x.x), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.z, x.z)};
  }
  if (lo.x > hi.x) return;  // nothing finite
  double cell = 2.0 * maxRadius + skin_;
  // A grid of at most about 2N cells: a cloud spread far apart (grains flying off in a
  // blow-up) gets larger cells instead of exhausting memory.
  const double area = (hi.x - lo.x + cell) * (hi.z - lo.z + cell);
  cell = std::max(cell, std::sqrt(area / (2.0 * static_cast<double>(n) + 16.0)));
  const auto nx = static_cast<std::size_t>((hi.x - lo.x) / cell) + 1;
  const auto nz = static_cast<std::size_t>((hi.z - lo.z) / cell) + 1;

  // Counting sort of particles by cell.
  cellOf_.resize(n);
  cellStart_.assign(nx * nz + 1, 0);
  const auto noCell = static_cast<std::uint32_t>(nx * nz);  // for non-finite positions
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(particles.position[i].x) || !std::isfinite(particles.position[i].z)) {
      cellOf_[i] = noCell;
      continue;
    }
    const auto cx = static_cast<std::size_t>((particles.position[i].x - lo.x) / cell);
    const auto cz = static_cast<std::size_t>((particles.position[i].z - lo.z) / cell);
    cellOf_[i] = static_cast<std::uint32_t>(cz * nx + cx);
    ++cellStart_[cellOf_[i] + 1];
  }
  for (std::size_t c = 0; c < nx * nz; ++c) cellStart_[c + 1] += cellStart_[c];
  cellOrder_.resize(n);
  std::vector<std::uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (cellOf_[i] != noCell) cellOrder_[fill[cellOf_[i]]++] = static_cast<std::uint32_t>(i);
  }

  for (std::size_t i = 0; i < n; ++i) {
    if (cellOf_[i] == noCell) continue;
    const std::size_t cx = cellOf_[i] % nx;
    const std::size_t cz = cellOf_[i] / nx;
    const Vec2 pi = particles.position[i];
    const bool fixedI = particles.isFixed(i);
    const std::size_t first = pairs_.size();
    for (std::size_t z = (cz == 0 ? 0 : cz - 1); z <= std::min(cz + 1, nz - 1); ++z) {
      for (std::size_t x = (cx == 0 ? 0 : cx - 1); x <= std::min(cx + 1, nx - 1); ++x) {
        const std::size_t c = z * nx + x;
        for (std::uint32_t k = cellStart_[c]; k < cellStart_[c + 1]; ++k) {
          const std::uint32_t j = cellOrder_[k];
          if (j <= i || (fixedI && particles.isFixed(j))) continue;
          const double reach = particles.radius[i] + particles.radius[j] + skin_;
          if (lengthSquared(particles.position[j] - pi) < reach * reach) {
            pairs_.push_back({static_cast<std::uint32_t>(i), j});
          }
        }
      }
    }
    // Sorted by j within each i (a handful of entries): the list's order, and so the order of
    // the force sums, does not depend on the cell layout.
    std::sort(pairs_.begin() + static_cast<std::ptrdiff_t>(first), pairs_.end(),
              [](IndexPair a, IndexPair b) { return a.j < b.j; });
  }
}

bool VerletList::needsRebuild(const ParticleStore& particles) const {
  if (builtAt_.size() != particles.size()) return true;
  // Without an early exit: a branch-free maximum vectorises and threads, and the list is valid
  // on nearly every step, when the whole loop runs anyway.
  const double moved = parallelMax(
      static_cast<std::ptrdiff_t>(particles.size()),
      [&](std::ptrdiff_t i) { return lengthSquared(particles.position[i] - builtAt_[i]); });
  return moved > 0.25 * skin_ * skin_;  // (skin/2)^2
}

bool VerletList::update(const ParticleStore& particles) {
  if (!needsRebuild(particles)) return false;
  build(particles);
  return true;
}

std::vector<IndexPair> allPairsInContact(const ParticleStore& particles) {
  std::vector<IndexPair> out;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    for (std::size_t j = i + 1; j < particles.size(); ++j) {
      if (particles.isFixed(i) && particles.isFixed(j)) continue;
      const double reach = particles.radius[i] + particles.radius[j];
      if (lengthSquared(particles.position[j] - particles.position[i]) < reach * reach) {
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
      }
    }
  }
  return out;
}

}  // namespace granpile
