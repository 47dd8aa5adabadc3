#include "granpile/energy/pile_energy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "granpile/core/errors.hpp"
#include "granpile/core/parallel.hpp"

namespace granpile {
namespace {

// A contact's block b = k n n^T - (f/r)(I - n n^T), (xx, xz, zz): on both grains' diagonals,
// -b between them.
std::array<double, 3> contactBlock(Vec2 n, double dist, double f, double stiffness) {
  const double geometric = f / dist;
  return {stiffness * n.x * n.x - geometric * (1.0 - n.x * n.x),
          (stiffness + geometric) * n.x * n.z,
          stiffness * n.z * n.z - geometric * (1.0 - n.z * n.z)};
}

// A part of the Hessian's values holds at least this many entries: below it a second thread
// costs more than it saves.
constexpr long kMinHessianPart = 65536;

}  // namespace

PileEnergy::PileEnergy(const ParticleStore& particles, const ContactLaw& law, double gravity)
    : law_(withoutDamping(law)),
      gravity_(gravity),
      reference_(particles.position),
      radius_(particles.radius) {
  if (actsOnPolygons(law)) {
    throw InputError(
        fmt::format("the Newton solver handles the disk laws only, not {}", nameOf(law)));
  }
  unknown_.assign(particles.size(), -1);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.isFixed(i)) continue;
    unknown_[i] = static_cast<long>(2 * mobile_.size());
    mobile_.push_back(i);
  }
  mass_.resize(dofs());
  for (std::size_t k = 0; k < mobile_.size(); ++k) {
    mass_[static_cast<Eigen::Index>(2 * k)] = mass_[static_cast<Eigen::Index>(2 * k + 1)] =
        particles.mass[mobile_[k]];
  }
}

std::vector<std::int8_t> PileEnergy::sides() const {
  std::vector<double> x(mobile_.size());
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = reference_[mobile_[k]].x;
  std::vector<double> sorted = x;
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  std::vector<std::int8_t> side(2 * x.size(), 0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    side[2 * k] = side[2 * k + 1] = static_cast<std::int8_t>(x[k] >= *middle ? 1 : 0);
  }
  return side;
}

Vec2 PileEnergy::displacement(const Eigen::VectorXd& u, std::size_t i) const {
  const long k = unknown_[i];
  return k < 0 ? Vec2{} : Vec2{u[k], u[k + 1]};
}

void PileEnergy::place(const Eigen::VectorXd& u, ParticleStore& p) const {
  for (const std::size_t i : mobile_) p.position[i] = reference_[i] + displacement(u, i);
}

template <class Fn, class OnGap>
void PileEnergy::visitPairs(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                            const HeldPairs& held, std::size_t first, std::size_t end,
                            std::size_t block, Fn&& fn, OnGap&& onGap) const {
  std::visit(
      [&](const auto& l) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(l)>, AreaLaw>) {
          for (std::size_t k = first; k < end; ++k) {
            const IndexPair pair = pairs[k];
            // delta = R - |d| = -(|X_ij|^2 - R^2 + 2 X_ij.u_ij + u_ij^2)/(R + |d|): the first
            // term is a constant of the pair (its round-off is the same at every call), the
            // rest are small numbers with all their digits.
            const Vec2 lattice = reference_[pair.j] - reference_[pair.i];
            const Vec2 du = displacement(u, pair.j) - displacement(u, pair.i);
            const Vec2 d = lattice + du;
            const double dist = length(d);
            const double reach = radius_[pair.i] + radius_[pair.j];
            const double delta = -((dot(lattice, lattice) - reach * reach) +
                                   (2.0 * dot(lattice, du) + dot(du, du))) /
                                 (reach + dist);
            if (delta > 0.0) {
              const NormalForce f = l.evaluate(delta, 0.0);
              fn(block, k, (1.0 / dist) * d, dist, f.magnitude, l.elasticStiffness(delta),
                 f.energy);
            } else if (!held.held.empty() && held.held[k] != 0) {
              const double kh = held.stiffness;
              fn(block, k, (1.0 / dist) * d, dist, kh * delta, kh, 0.5 * kh * delta * delta);
            } else {
              onGap(k, delta);
            }
          }
        }
      },
      law_);
}

template <class Fn, class OnGap>
void PileEnergy::forEachPair(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                             const HeldPairs& held, const PairBlocks& blocks, Fn&& fn,
                             OnGap&& onGap) const {
  // The even blocks at once, then the odd ones: their pairs share no grain.
  for (std::size_t parity = 0; parity < 2; ++parity) {
    parallelFor(
        static_cast<std::ptrdiff_t>((blocks.count() + 1 - parity) / 2),
        [&](std::ptrdiff_t b) {
          const std::size_t block = 2 * static_cast<std::size_t>(b) + parity;
          visitPairs(u, pairs, held, blocks.start[block], blocks.start[block + 1], block, fn,
                     onGap);
        },
        static_cast<std::ptrdiff_t>(pairs.size()));
  }
}

PairBlocks PileEnergy::blocksOf(std::span<const IndexPair> pairs) const {
  if (static_cast<std::ptrdiff_t>(pairs.size()) <= kMinParallelLoop) {
    return PairBlocks{{0, static_cast<std::uint32_t>(pairs.size())}, reference_.size()};
  }
  return PairBlocks::of(pairs, reference_.size());
}

double PileEnergy::energy(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                          const HeldPairs& held) const {
  double total = 0.0;
  for (std::size_t k = 0; k < mobile_.size(); ++k) {
    total += mass_[static_cast<Eigen::Index>(2 * k)] * gravity_ *
             u[static_cast<Eigen::Index>(2 * k + 1)];
  }
  const PairBlocks blocks = blocksOf(pairs);
  std::vector<double> perBlock(blocks.count(), 0.0);  // summed in block order after
  forEachContact(u, pairs, held, blocks,
                 [&](std::size_t block, std::size_t, Vec2, double, double, double, double energy) {
                   perBlock[block] += energy;
                 });
  for (const double e : perBlock) total += e;
  return total;
}

Eigen::VectorXd PileEnergy::gradient(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                                     const HeldPairs& held) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dofs());
  for (Eigen::Index k = 1; k < dofs(); k += 2) g[k] = mass_[k] * gravity_;
  // d Pi/d x_j = U'(delta) d delta/d x_j = -f n; d Pi/d x_i = +f n.
  const auto add = [&](std::size_t i, Vec2 v) {
    if (unknown_[i] < 0) return;
    g[unknown_[i]] += v.x;
    g[unknown_[i] + 1] += v.z;
  };
  forEachContact(u, pairs, held, blocksOf(pairs),
                 [&](std::size_t, std::size_t k, Vec2 n, double, double f, double, double) {
                   add(pairs[k].i, f * n);
                   add(pairs[k].j, -f * n);
                 });
  return g;
}

HessianPattern PileEnergy::hessianPattern(std::span<const IndexPair> pairs) const {
  // Written in compressed form at once: a triplet list and setFromTriplets would take three times
  // the matrix's memory, while the last factor is still held. Grain k's two
  // columns hold its own block, then the blocks of its partners with higher unknowns, ascending;
  // each block's slots are known as it is written.
  const std::size_t grains = mobile_.size();
  std::vector<int> firstPartner(grains + 1, 0);
  for (const IndexPair pair : pairs) {
    const long ui = unknown_[pair.i], uj = unknown_[pair.j];
    if (ui >= 0 && uj >= 0) ++firstPartner[static_cast<std::size_t>(std::min(ui, uj) / 2) + 1];
  }
  std::partial_sum(firstPartner.begin(), firstPartner.end(), firstPartner.begin());
  std::vector<std::pair<int, int>> partners(static_cast<std::size_t>(firstPartner.back()));
  std::vector<int> next(firstPartner.begin(), firstPartner.end() - 1);
  HessianPattern h;
  h.pairSlot.assign(pairs.size(), {-1, -1, -1, -1});  // a pair with a fixed grain has no block
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const long ui = unknown_[pairs[k].i], uj = unknown_[pairs[k].j];
    if (ui < 0 || uj < 0) continue;
    partners[static_cast<std::size_t>(next[static_cast<std::size_t>(std::min(ui, uj) / 2)]++)] = {
        static_cast<int>(std::max(ui, uj) / 2), static_cast<int>(k)};
  }
  h.lower.resize(dofs(), dofs());
  h.lower.resizeNonZeros(static_cast<Eigen::Index>(3 * grains + 4 * partners.size()));
  int* outer = h.lower.outerIndexPtr();
  int* inner = h.lower.innerIndexPtr();
  h.selfSlot.resize(grains);
  int entry = 0;
  for (std::size_t g = 0; g < grains; ++g) {
    const auto begin = partners.begin() + firstPartner[g];
    const auto end = partners.begin() + firstPartner[g + 1];
    std::sort(begin, end);
    const int self = static_cast<int>(2 * g);
    const auto count = static_cast<int>(end - begin);
    const int first = entry;                   // column 2g: rows 2g, 2g + 1, then the partners'
    const int second = first + 2 + 2 * count;  // column 2g + 1: row 2g + 1, then the partners'
    outer[self] = first;
    outer[self + 1] = second;
    inner[first] = self;
    inner[first + 1] = self + 1;
    inner[second] = self + 1;
    h.selfSlot[g] = {first, first + 1, second};
    for (int m = 0; m < count; ++m) {
      const auto [partner, pair] = begin[m];
      const int a = first + 2 + 2 * m, b = second + 1 + 2 * m;
      inner[a] = inner[b] = 2 * partner;
      inner[a + 1] = inner[b + 1] = 2 * partner + 1;
      h.pairSlot[static_cast<std::size_t>(pair)] = {a, b, a + 1, b + 1};
    }
    entry = second + 1 + 2 * count;
  }
  outer[dofs()] = entry;
  std::fill(h.lower.valuePtr(), h.lower.valuePtr() + entry, 0.0);
  cutIntoParts(pairs, h);
  return h;
}

template <class Fn>
void PileEnergy::forEachBlockEntry(std::span<const IndexPair> pairs, Fn&& fn) const {
  // (row, column) in the whole H's lower triangle: a grain's own block from its first unknown g
  // in HessianPattern::selfSlot's order, a pair block between first unknowns lo < hi in
  // pairSlot's.
  for (std::size_t g = 0; g < mobile_.size(); ++g) {
    const auto first = static_cast<long>(2 * g);
    const std::array<std::pair<long, long>, 3> own{
        {{first, first}, {first + 1, first}, {first + 1, first + 1}}};
    for (std::size_t m = 0; m < own.size(); ++m) fn(false, g, m, own[m]);
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const long ui = unknown_[pairs[k].i], uj = unknown_[pairs[k].j];
    if (ui < 0 || uj < 0) continue;
    const long lo = std::min(ui, uj), hi = std::max(ui, uj);
    const std::array<std::pair<long, long>, 4> between{
        {{hi, lo}, {hi, lo + 1}, {hi + 1, lo}, {hi + 1, lo + 1}}};
    for (std::size_t m = 0; m < between.size(); ++m) fn(true, k, m, between[m]);
  }
}

HessianPattern PileEnergy::hessianPattern(std::span<const IndexPair> pairs,
                                          const MirrorBasis& basis) const {
  // Each column's rows by a counting sort of the entries' places, then sorted and merged.
  const auto forEachPlace = [&](auto&& fn) {
    forEachBlockEntry(pairs, [&](bool, std::size_t, std::size_t, std::pair<long, long> entry) {
      const std::pair<int, int> place = basis.target(entry.first, entry.second).first;
      if (place.first >= 0) fn(place);
    });
  };
  const auto n = static_cast<std::size_t>(basis.size());
  std::vector<int> start(n + 1, 0);
  forEachPlace(
      [&](std::pair<int, int> place) { ++start[static_cast<std::size_t>(place.first) + 1]; });
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> rows(static_cast<std::size_t>(start.back()));
  std::vector<int> next(start.begin(), start.end() - 1);
  forEachPlace([&](std::pair<int, int> place) {
    rows[static_cast<std::size_t>(next[static_cast<std::size_t>(place.first)]++)] = place.second;
  });
  HessianPattern h;
  h.lower.resize(basis.size(), basis.size());
  int* outer = h.lower.outerIndexPtr();
  int merged = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const auto first = rows.begin() + start[c];
    const auto last = rows.begin() + start[c + 1];
    std::sort(first, last);
    outer[c] = merged;
    merged = static_cast<int>(std::unique_copy(first, last, rows.begin() + merged) - rows.begin());
  }
  outer[n] = merged;
  h.lower.resizeNonZeros(merged);
  std::copy(rows.begin(), rows.begin() + merged, h.lower.innerIndexPtr());
  std::fill(h.lower.valuePtr(), h.lower.valuePtr() + merged, 0.0);
  placeBlocks(pairs, basis, h);
  return h;
}

void PileEnergy::placeBlocks(std::span<const IndexPair> pairs, const MirrorBasis& basis,
                             HessianPattern& h) const {
  const int* outer = h.lower.outerIndexPtr();
  const int* inner = h.lower.innerIndexPtr();
  h.selfSlot.resize(mobile_.size());
  h.selfFactor.resize(mobile_.size());
  h.pairSlot.assign(pairs.size(), {-1, -1, -1, -1});
  h.pairFactor.assign(pairs.size(), {0, 0, 0, 0});
  forEachBlockEntry(pairs, [&](bool pair, std::size_t k, std::size_t m,
                               std::pair<long, long> entry) {
    int& slot = pair ? h.pairSlot[k][m] : h.selfSlot[k][m];
    std::int8_t& factor = pair ? h.pairFactor[k][m] : h.selfFactor[k][m];
    const auto [at, f] = basis.target(entry.first, entry.second);
    slot = -1;
    factor = 0;
    if (at.first < 0) return;
    const int* first = inner + outer[at.first];
    const int* last = inner + outer[at.first + 1];
    const int* found = std::lower_bound(first, last, at.second);
    if (found == last || *found != at.second) {
      throw std::logic_error("PileEnergy::placeBlocks: the pattern lacks an entry of the block");
    }
    slot = static_cast<int>(found - inner);
    factor = f;
  });
  cutIntoParts(pairs, h);
}

// One part per thread, of about equal numbers of entries, and none below kMinHessianPart
// entries. The pairs that write to a part are then a short range of a Verlet list (sorted by
// i, in a pile numbered layer by layer, whose columns follow the grains), and the two ranges
// overlap by a small fraction of the list. A list in another order, whose ranges would add up
// to more than twice its length, gets one part.
void PileEnergy::cutIntoParts(std::span<const IndexPair> pairs, HessianPattern& h) const {
  const auto entries = static_cast<long>(h.lower.nonZeros());
  const auto parts = static_cast<std::size_t>(
      std::clamp<long>(entries / kMinHessianPart, 1, omp_get_max_threads()));
  const auto onePart = [&] {
    h.partStart = {0, static_cast<int>(entries)};
    h.partPairs = {{0, pairs.size()}};
  };
  if (parts == 1) {
    onePart();
    return;
  }
  h.partStart.resize(parts + 1);
  for (std::size_t p = 0; p <= parts; ++p) {
    h.partStart[p] = static_cast<int>(entries * static_cast<long>(p) / static_cast<long>(parts));
  }
  const auto partOf = [&](int slot) {
    return static_cast<std::size_t>(std::upper_bound(h.partStart.begin(), h.partStart.end(), slot) -
                                    h.partStart.begin() - 1);
  };
  h.partPairs.assign(parts, {pairs.size(), 0});
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    int lowest = std::numeric_limits<int>::max(), highest = -1;
    const auto note = [&](int slot) {
      if (slot < 0) return;
      lowest = std::min(lowest, slot);
      highest = std::max(highest, slot);
    };
    for (const long unknown : {unknown_[pairs[k].i], unknown_[pairs[k].j]}) {
      if (unknown < 0) continue;
      for (const int slot : h.selfSlot[static_cast<std::size_t>(unknown / 2)]) note(slot);
    }
    for (const int slot : h.pairSlot[k]) note(slot);
    if (highest < 0) continue;
    for (std::size_t p = partOf(lowest); p <= partOf(highest); ++p) {
      h.partPairs[p][0] = std::min(h.partPairs[p][0], k);
      h.partPairs[p][1] = k + 1;
    }
  }
  std::size_t visited = 0;
  for (std::array<std::size_t, 2>& range : h.partPairs) {
    if (range[0] >= range[1]) range = {0, 0};
    visited += range[1] - range[0];
  }
  if (visited > 2 * pairs.size()) onePart();
}

void PileEnergy::hessian(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                         HessianPattern& h, const HeldPairs& held) const {
  if (h.pairSlot.size() != pairs.size()) {
    throw std::logic_error("PileEnergy::hessian: the pattern was built for other pairs");
  }
  double* value = h.lower.valuePtr();
  // A mirror block has factors, and slots -1; the loop is compiled for each kind.
  const auto write = [&](auto mirrorBlock) {
    constexpr bool block = decltype(mirrorBlock)::value;
    parallelFor(
        static_cast<std::ptrdiff_t>(h.partPairs.size()),
        [&](std::ptrdiff_t part) {
          const int first = h.partStart[static_cast<std::size_t>(part)];
          const int end = h.partStart[static_cast<std::size_t>(part) + 1];
          std::fill(value + first, value + end, 0.0);
          // Entries of other parts, and slots -1 (no place in a block), are not this part's: one
          // unsigned comparison tells both.
          double* const own = value + first;
          const auto size = static_cast<unsigned>(end - first);
          const auto add = [&](int slot, std::int8_t factor, double v) {
            const auto at = static_cast<unsigned>(slot - first);
            if (at < size) own[at] += block ? static_cast<double>(factor) * v : v;
          };
          const auto addSelf = [&](long unknown, double xx, double zx, double zz) {
            if (unknown < 0) return;
            const auto g = static_cast<std::size_t>(unknown / 2);
            const std::array<int, 3>& s = h.selfSlot[g];
            const std::array<std::int8_t, 3> f =
                block ? h.selfFactor[g] : std::array<std::int8_t, 3>{};
            add(s[0], f[0], xx);
            add(s[1], f[1], zx);
            add(s[2], f[2], zz);
          };
          const std::array<std::size_t, 2> range = h.partPairs[static_cast<std::size_t>(part)];
          visitPairs(
              u, pairs, held, range[0], range[1], 0,
              [&](std::size_t, std::size_t k, Vec2 n, double dist, double f, double stiffness,
                  double) {
                const auto [xx, xz, zz] = contactBlock(n, dist, f, stiffness);
                addSelf(unknown_[pairs[k].i], xx, xz, zz);
                addSelf(unknown_[pairs[k].j], xx, xz, zz);
                const std::array<int, 4>& s = h.pairSlot[k];
                const std::array<std::int8_t, 4> w =
                    block ? h.pairFactor[k] : std::array<std::int8_t, 4>{};
                add(s[0], w[0], -xx);
                add(s[1], w[1], -xz);
                add(s[2], w[2], -xz);
                add(s[3], w[3], -zz);
              },
              [](std::size_t, double) {});
        },
        static_cast<std::ptrdiff_t>(h.lower.nonZeros()));
  };
  if (h.isMirrorBlock()) {
    write(std::true_type{});
  } else {
    write(std::false_type{});
  }
}

Eigen::SparseMatrix<double> PileEnergy::localHessian(const Eigen::VectorXd& u,
                                                     std::span<const IndexPair> pairs,
                                                     std::span<const int> localGrain,
                                                     int grains) const {
  const Eigen::Index size = 2 * static_cast<Eigen::Index>(grains);
  // Summed where they repeat; first the whole diagonal.
  std::vector<Eigen::Triplet<double>> entries(static_cast<std::size_t>(size));
  for (int l = 0; l < size; ++l) entries[static_cast<std::size_t>(l)] = {l, l, 0.0};
  const auto addSelf = [&](int l, const std::array<double, 3>& b) {
    entries.emplace_back(2 * l, 2 * l, b[0]);
    entries.emplace_back(2 * l + 1, 2 * l, b[1]);
    entries.emplace_back(2 * l + 1, 2 * l + 1, b[2]);
  };
  // One block of pairs, on one thread: the entries go to one list.
  const PairBlocks one{{0, static_cast<std::uint32_t>(pairs.size())}, reference_.size()};
  forEachContact(
      u, pairs, {}, one,
      [&](std::size_t, std::size_t k, Vec2 n, double dist, double f, double stiffness, double) {
        const std::array<double, 3> b = contactBlock(n, dist, f, stiffness);
        const int li = localGrain[pairs[k].i], lj = localGrain[pairs[k].j];
        if (li >= 0) addSelf(li, b);
        if (lj >= 0) addSelf(lj, b);
        if (li < 0 || lj < 0) return;
        const int lo = std::min(li, lj), hi = std::max(li, lj);
        entries.emplace_back(2 * hi, 2 * lo, -b[0]);
        entries.emplace_back(2 * hi, 2 * lo + 1, -b[1]);
        entries.emplace_back(2 * hi + 1, 2 * lo, -b[1]);
        entries.emplace_back(2 * hi + 1, 2 * lo + 1, -b[2]);
      });
  Eigen::SparseMatrix<double> lower(size, size);
  lower.setFromTriplets(entries.begin(), entries.end());
  return lower;
}

std::vector<char> PileEnergy::pairsCloserThan(const Eigen::VectorXd& u,
                                              std::span<const IndexPair> pairs, double gap) const {
  std::vector<char> closer(pairs.size(), 0);
  forEachPair(
      u, pairs, {}, blocksOf(pairs),
      [&](std::size_t, std::size_t k, Vec2, double, double, double, double) { closer[k] = 1; },
      [&](std::size_t k, double delta) { closer[k] = delta > -gap ? 1 : 0; });
  return closer;
}

}  // namespace granpile
