#include "granpile/world/pile_energy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "granpile/core/errors.hpp"

namespace granpile {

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
void PileEnergy::forEachPair(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                             const HeldPairs& held, Fn&& fn, OnGap&& onGap) const {
  std::visit(
      [&](const auto& l) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(l)>, AreaLaw>) {
          for (std::size_t k = 0; k < pairs.size(); ++k) {
            const IndexPair pair = pairs[k];
            // delta = R - |d| = -(|X_ij|^2 - R^2 + 2 X_ij.u_ij + u_ij^2)/(R + |d|): the first
            // term is a constant of the pair (its round-off is the same at every call), the rest
            // are small numbers with all their digits.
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
              fn(k, (1.0 / dist) * d, dist, f.magnitude, l.elasticStiffness(delta), f.energy);
            } else if (!held.held.empty() && held.held[k] != 0) {
              const double kh = held.stiffness;
              fn(k, (1.0 / dist) * d, dist, kh * delta, kh, 0.5 * kh * delta * delta);
            } else {
              onGap(k, delta);
            }
          }
        }
      },
      law_);
}

double PileEnergy::energy(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                          const HeldPairs& held) const {
  double total = 0.0;
  for (std::size_t k = 0; k < mobile_.size(); ++k) {
    total += mass_[static_cast<Eigen::Index>(2 * k)] * gravity_ *
             u[static_cast<Eigen::Index>(2 * k + 1)];
  }
  forEachContact(u, pairs, held, [&](std::size_t, Vec2, double, double, double, double energy) {
    total += energy;
  });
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
  forEachContact(u, pairs, held, [&](std::size_t k, Vec2 n, double, double f, double, double) {
    add(pairs[k].i, f * n);
    add(pairs[k].j, -f * n);
  });
  return g;
}

HessianPattern PileEnergy::hessianPattern(std::span<const IndexPair> pairs) const {
  // Written in compressed form at once: a triplet list and setFromTriplets took three times the
  // matrix's memory (920 MB at L = 3000, while the last factor was still held). Grain k's two
  // columns hold its own block, then the blocks of its partners with higher unknowns, ascending.
  const std::size_t grains = mobile_.size();
  std::vector<int> firstPartner(grains + 1, 0);
  for (const IndexPair pair : pairs) {
    const long ui = unknown_[pair.i], uj = unknown_[pair.j];
    if (ui >= 0 && uj >= 0) ++firstPartner[static_cast<std::size_t>(std::min(ui, uj) / 2) + 1];
  }
  std::partial_sum(firstPartner.begin(), firstPartner.end(), firstPartner.begin());
  std::vector<int> partners(static_cast<std::size_t>(firstPartner.back()));
  std::vector<int> next(firstPartner.begin(), firstPartner.end() - 1);
  for (const IndexPair pair : pairs) {
    const long ui = unknown_[pair.i], uj = unknown_[pair.j];
    if (ui < 0 || uj < 0) continue;
    partners[next[static_cast<std::size_t>(std::min(ui, uj) / 2)]++] =
        static_cast<int>(std::max(ui, uj) / 2);
  }
  HessianPattern h;
  h.lower.resize(dofs(), dofs());
  h.lower.resizeNonZeros(static_cast<Eigen::Index>(3 * grains + 4 * partners.size()));
  int* outer = h.lower.outerIndexPtr();
  int* inner = h.lower.innerIndexPtr();
  int entry = 0;
  for (std::size_t k = 0; k < grains; ++k) {
    const auto begin = partners.begin() + firstPartner[k];
    const auto end = partners.begin() + firstPartner[k + 1];
    std::sort(begin, end);
    const int self = static_cast<int>(2 * k);
    for (int column = self; column < self + 2; ++column) {
      outer[column] = entry;
      for (int row = column; row < self + 2; ++row) inner[entry++] = row;
      for (auto partner = begin; partner != end; ++partner) {
        inner[entry++] = 2 * *partner;
        inner[entry++] = 2 * *partner + 1;
      }
    }
  }
  outer[dofs()] = entry;
  std::fill(h.lower.valuePtr(), h.lower.valuePtr() + entry, 0.0);
  const auto slot = [&](long row, long col) {
    const int* begin = h.lower.innerIndexPtr() + h.lower.outerIndexPtr()[col];
    const int* end = h.lower.innerIndexPtr() + h.lower.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - h.lower.innerIndexPtr());
  };
  h.selfSlot.reserve(mobile_.size());
  for (long k = 0; k < dofs(); k += 2)
    h.selfSlot.push_back({slot(k, k), slot(k + 1, k), slot(k + 1, k + 1)});
  h.pairSlot.reserve(pairs.size());
  for (const IndexPair pair : pairs) {
    const long ui = unknown_[pair.i], uj = unknown_[pair.j];
    if (ui < 0 || uj < 0) {
      h.pairSlot.push_back({-1, -1, -1, -1});
      continue;
    }
    const long hi = std::max(ui, uj), lo = std::min(ui, uj);
    h.pairSlot.push_back({slot(hi, lo), slot(hi, lo + 1), slot(hi + 1, lo), slot(hi + 1, lo + 1)});
  }
  return h;
}

void PileEnergy::hessian(const Eigen::VectorXd& u, std::span<const IndexPair> pairs,
                         HessianPattern& h, const HeldPairs& held) const {
  if (h.pairSlot.size() != pairs.size()) {
    throw std::logic_error("PileEnergy::hessian: the pattern was built for other pairs");
  }
  double* value = h.lower.valuePtr();
  std::fill(value, value + h.lower.nonZeros(), 0.0);
  const auto addSelf = [&](long unknown, double xx, double zx, double zz) {
    if (unknown < 0) return;
    const std::array<int, 3>& s = h.selfSlot[static_cast<std::size_t>(unknown / 2)];
    value[s[0]] += xx;
    value[s[1]] += zx;
    value[s[2]] += zz;
  };
  forEachContact(u, pairs, held,
                 [&](std::size_t k, Vec2 n, double dist, double f, double stiffness, double) {
                   // The block b = k n n^T - (f/r)(I - n n^T): on both diagonals, -b between the
                   // grains.
                   const double geometric = f / dist;
                   const double xx = stiffness * n.x * n.x - geometric * (1.0 - n.x * n.x);
                   const double xz = (stiffness + geometric) * n.x * n.z;
                   const double zz = stiffness * n.z * n.z - geometric * (1.0 - n.z * n.z);
                   addSelf(unknown_[pairs[k].i], xx, xz, zz);
                   addSelf(unknown_[pairs[k].j], xx, xz, zz);
                   const std::array<int, 4>& s = h.pairSlot[k];
                   if (s[0] < 0) return;
                   value[s[0]] -= xx;
                   value[s[1]] -= xz;
                   value[s[2]] -= xz;
                   value[s[3]] -= zz;
                 });
}

std::vector<char> PileEnergy::pairsCloserThan(const Eigen::VectorXd& u,
                                              std::span<const IndexPair> pairs, double gap) const {
  std::vector<char> closer(pairs.size(), 0);
  forEachPair(
      u, pairs, {}, [&](std::size_t k, Vec2, double, double, double, double) { closer[k] = 1; },
      [&](std::size_t k, double delta) { closer[k] = delta > -gap ? 1 : 0; });
  return closer;
}

}  // namespace granpile
