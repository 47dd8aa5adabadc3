#include "granpile/analysis/stress.hpp"

#include <cmath>
#include <numbers>

namespace granpile {

namespace {
void addDyad(Stress2& s, Vec2 arm, Vec2 f, double scale) {
  s.xx += scale * arm.x * f.x;
  s.zz += scale * arm.z * f.z;
  s.xz += scale * arm.x * f.z;
  s.zx += scale * arm.z * f.x;
}
}  // namespace

std::vector<Stress2> particleStress(const ParticleStore& particles,
                                    std::span<const Contact> contacts, double volume,
                                    std::span<const double> cellVolumes) {
  std::vector<Stress2> stress(particles.size());
  const auto scale = [&](std::size_t i) {
    return 1.0 / (cellVolumes.empty() ? volume : cellVolumes[i]);
  };
  for (const Contact& c : contacts) {
    const Vec2 fOnJ = c.force();  // what i exerts on j
    addDyad(stress[c.i], c.point - particles.position[c.i], fOnJ, scale(c.i));
    addDyad(stress[c.j], c.point - particles.position[c.j], -fOnJ, scale(c.j));
  }
  return stress;
}

PrincipalStress principalAxes(const Stress2& s) {
  PrincipalStress p;
  p.plus = 0.5 * (s.xx + s.zz);
  p.minus = 0.5 * (s.xx - s.zz);
  p.star = 0.5 * (s.xz + s.zx);
  const double radius = std::hypot(p.minus, p.star);
  p.max = p.plus + radius;
  p.min = p.plus - radius;
  if (p.star == 0.0) {
    p.phiDeg = s.xx >= s.zz ? 0.0 : 90.0;
  } else {
    p.phiDeg = std::atan((p.max - s.xx) / p.star) * 180.0 / std::numbers::pi;
  }
  return p;
}

}  // namespace granpile
