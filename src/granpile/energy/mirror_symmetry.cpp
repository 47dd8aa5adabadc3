#include "granpile/energy/mirror_symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace granpile {
namespace {

bool imagesOfEachOther(const ParticleStore& p, std::size_t i, std::size_t j, double tolerance) {
  if (p.radius[i] != p.radius[j] || p.mass[i] != p.mass[j] || p.isFixed(i) != p.isFixed(j)) {
    return false;
  }
  const Vec2 a = p.position[i];
  const Vec2 b = p.position[j];
  // A fixed disk stays where it is, so its image must be exact for the state to stay symmetric.
  if (p.isFixed(i)) return b.x == -a.x && b.z == a.z;
  return std::abs(b.x + a.x) <= tolerance && std::abs(b.z - a.z) <= tolerance;
}

}  // namespace

std::optional<MirrorSymmetry> MirrorSymmetry::find(const ParticleStore& p, double tolerance) {
  const std::size_t n = p.size();
  if (n == 0) return std::nullopt;
  double reach = 0.0, halfWidth = 0.0;
  double bottom = p.position[0].z, top = bottom;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.isPolygon(i)) return std::nullopt;
    reach = std::max(reach, 2.0 * p.radius[i]);
    halfWidth = std::max(halfWidth, std::abs(p.position[i].x));
    bottom = std::min(bottom, p.position[i].z);
    top = std::max(top, p.position[i].z);
  }
  if (!(reach > 2.0 * tolerance)) return std::nullopt;
  // A grid of cells over the box [-halfWidth, halfWidth] x [bottom, top], symmetric about the
  // axis, a diameter wide at least (a cell holds a few disks) and about n cells at most; an image
  // is looked for in the 3 x 3 cells around (-x, z).
  const double cell =
      std::max(reach, std::sqrt(2.0 * halfWidth * (top - bottom) / static_cast<double>(n)));
  const auto columns = static_cast<std::int64_t>(2.0 * halfWidth / cell) + 1;
  const auto rows = static_cast<std::int64_t>((top - bottom) / cell) + 1;
  const auto cellOf = [&](double x, double z) {
    return std::pair{
        std::clamp(static_cast<std::int64_t>((x + halfWidth) / cell), std::int64_t{0}, columns - 1),
        std::clamp(static_cast<std::int64_t>((z - bottom) / cell), std::int64_t{0}, rows - 1)};
  };
  std::vector<std::size_t> start(static_cast<std::size_t>(columns * rows) + 1, 0);
  std::vector<std::size_t> cellIndex(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [cx, cz] = cellOf(p.position[i].x, p.position[i].z);
    cellIndex[i] = static_cast<std::size_t>(cz * columns + cx);
    ++start[cellIndex[i] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::size_t> byCell(n);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) byCell[next[cellIndex[i]]++] = i;
  std::vector<std::size_t> imageParticle(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [cx, cz] = cellOf(-p.position[i].x, p.position[i].z);
    for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, rows - 1); ++z) {
      for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, columns - 1);
           ++x) {
        const auto c = static_cast<std::size_t>(z * columns + x);
        for (std::size_t k = start[c]; k < start[c + 1] && imageParticle[i] == n; ++k) {
          if (imagesOfEachOther(p, i, byCell[k], tolerance)) imageParticle[i] = byCell[k];
        }
      }
    }
    if (imageParticle[i] == n) return std::nullopt;
  }
  MirrorSymmetry mirror;
  std::vector<std::size_t> grainOf(n, n);
  std::size_t mobile = 0;
  for (std::size_t i = 0; i < n; ++i) mobile += p.isFixed(i) ? 0 : 1;
  mirror.particle_.reserve(mobile);
  mirror.x_.reserve(mobile);
  mirror.image_.reserve(mobile);
  for (std::size_t i = 0; i < n; ++i) {
    if (p.isFixed(i)) continue;
    grainOf[i] = mirror.particle_.size();
    mirror.particle_.push_back(static_cast<std::uint32_t>(i));
    mirror.x_.push_back(p.position[i].x);
  }
  for (const std::size_t i : mirror.particle_) {
    if (imageParticle[imageParticle[i]] != i) return std::nullopt;  // not one map
    mirror.image_.push_back(static_cast<std::uint32_t>(grainOf[imageParticle[i]]));
  }
  return mirror;
}

void MirrorSymmetry::symmetrise(ParticleStore& p) const {
  for (std::size_t g = 0; g < grains(); ++g) {
    const std::size_t h = image_[g];
    if (h < g) continue;
    Vec2& a = p.position[particle_[g]];
    Vec2& b = p.position[particle_[h]];
    if (h == g) {
      a.x = 0.0;
      continue;
    }
    const Vec2 mean{0.5 * (a.x - b.x), 0.5 * (a.z + b.z)};
    a = mean;
    b = {-mean.x, mean.z};
  }
}

MirrorBasis::MirrorBasis(const MirrorSymmetry& mirror, Parity parity)
    : coordinate_(2 * mirror.grains(), -1), sign_(2 * mirror.grains(), 0) {
  // The image's entry for (ux, uz): (-1, +1) symmetric, (+1, -1) antisymmetric.
  const std::int8_t imageSign[2] = {static_cast<std::int8_t>(parity == Parity::Symmetric ? -1 : 1),
                                    static_cast<std::int8_t>(parity == Parity::Symmetric ? 1 : -1)};
  int next = 0;
  for (std::size_t g = 0; g < mirror.grains(); ++g) {
    const std::size_t h = mirror.image(g);
    if (h < g) continue;
    for (std::size_t c = 0; c < 2; ++c) {
      // On the axis a component that its image negates is zero.
      if (h == g && imageSign[c] < 0) continue;
      coordinate_[2 * g + c] = next;
      sign_[2 * g + c] = 1;
      if (h != g) {
        coordinate_[2 * h + c] = next;
        sign_[2 * h + c] = imageSign[c];
      }
      distance_.push_back(std::abs(mirror.x()[g]));
      ++next;
    }
  }
  size_ = next;
}

Eigen::VectorXd MirrorBasis::reduce(const Eigen::VectorXd& v) const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(size_);
  for (std::size_t r = 0; r < coordinate_.size(); ++r) {
    if (coordinate_[r] >= 0) y[coordinate_[r]] += sign_[r] * v[static_cast<Eigen::Index>(r)];
  }
  return y;
}

Eigen::VectorXd MirrorBasis::expand(const Eigen::VectorXd& y) const {
  Eigen::VectorXd u(static_cast<Eigen::Index>(coordinate_.size()));
  for (std::size_t r = 0; r < coordinate_.size(); ++r) {
    u[static_cast<Eigen::Index>(r)] = coordinate_[r] >= 0 ? sign_[r] * y[coordinate_[r]] : 0.0;
  }
  return u;
}

Eigen::VectorXd MirrorBasis::reduceDiagonal(const Eigen::VectorXd& m) const {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(size_);
  for (std::size_t r = 0; r < coordinate_.size(); ++r) {
    if (coordinate_[r] >= 0) d[coordinate_[r]] += m[static_cast<Eigen::Index>(r)];
  }
  return d;
}

std::vector<std::int8_t> MirrorBasis::sides() const {
  std::vector<double> sorted = distance_;
  if (sorted.empty()) return {};
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  std::vector<std::int8_t> side(distance_.size());
  for (std::size_t q = 0; q < side.size(); ++q) side[q] = distance_[q] >= *middle ? 1 : 0;
  return side;
}

}  // namespace granpile
