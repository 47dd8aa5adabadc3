#include "granpile/analysis/pile_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granpile {

PileFrame pileFrame(const ParticleStore& particles, double diameter, double gravity) {
  PileFrame f;
  double lo = std::numeric_limits<double>::max();
  double hi = std::numeric_limits<double>::lowest();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.layer[i] == 0) {
      lo = std::min(lo, particles.position[i].x);
      hi = std::max(hi, particles.position[i].x);
    } else if (!particles.isFixed(i)) {
      f.mobileWeight += particles.mass[i] * gravity;
    }
  }
  // A configuration without a fixed row (a grains file): its whole extent.
  if (lo > hi) {
    for (const Vec2 x : particles.position) {
      lo = std::min(lo, x.x);
      hi = std::max(hi, x.x);
    }
  }
  f.diameter = diameter;
  f.xLeft = lo - 0.5 * diameter;
  f.width = hi - lo + diameter;
  f.volume = std::sqrt(3.0) / 2.0 * diameter * diameter;
  return f;
}

namespace {

// The centre triangle of NetworkCounts.
struct CentreTriangle {
  double xCentre = 0.0;
  double zTop = std::numeric_limits<double>::lowest();

  explicit CentreTriangle(const ParticleStore& p) {
    double lo = std::numeric_limits<double>::max();
    double hi = std::numeric_limits<double>::lowest();
    for (std::size_t i = 0; i < p.size(); ++i) {
      zTop = std::max(zTop, p.position[i].z);
      if (p.layer[i] == 0) {
        lo = std::min(lo, p.position[i].x);
        hi = std::max(hi, p.position[i].x);
      }
    }
    xCentre = 0.5 * (lo + hi);
  }
  bool contains(Vec2 point) const {
    return std::abs(point.x - xCentre) * std::sqrt(3.0) < zTop - point.z;
  }
};

void countNetwork(const ParticleStore& p, std::span<const Contact> contacts, PileAnalysis& out) {
  const CentreTriangle triangle(p);
  auto region = [&](Vec2 point) -> RegionCounts& {
    return triangle.contains(point) ? out.network.centre : out.network.shoulders;
  };
  for (const Contact& c : contacts) {
    if (p.isFixed(c.i) && p.isFixed(c.j)) continue;
    RegionCounts& r = region(c.point);
    if (std::abs(c.normal.z) < 0.5) {
      ++r.horizontalClosed;
    } else {
      ++r.inclinedClosed;
    }
  }
  // Same-layer neighbours (adjacent in the by-layer, by-x order) that are not in contact.
  std::vector<bool> touching(p.size(), false);  // touching[i]: i touches i+1 in its layer
  for (const Contact& c : contacts) {
    if (c.j == c.i + 1 && p.layer[c.i] == p.layer[c.j]) touching[c.i] = true;
  }
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (p.layer[i] == 0 || p.layer[i] != p.layer[i + 1] || touching[i]) continue;
    ++region(0.5 * (p.position[i] + p.position[i + 1])).horizontalOpen;
  }
}

}  // namespace

PileAnalysis analysePile(const ParticleStore& particles, std::span<const Contact> contacts,
                         const PileFrame& frame) {
  PileAnalysis out;
  out.stress = particleStress(particles, contacts, frame.volume, frame.cellVolumes);
  out.volume = frame.cellVolumes.empty() ? std::vector<double>(particles.size(), frame.volume)
                                         : frame.cellVolumes;
  const double scale = frame.width / frame.mobileWeight;
  const double dX = frame.diameter / frame.width;
  double ratioSum = 0.0;
  int ratioCount = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    Stress2& s = out.stress[i];
    s = {s.xx * scale, s.zz * scale, s.xz * scale, s.zx * scale};
    out.principal.push_back(principalAxes(s));
    if (!particles.isFixed(i)) {
      out.maxStressAsymmetry = std::max(out.maxStressAsymmetry, std::abs(s.xz - s.zx));
    }
    out.X.push_back((particles.position[i].x - frame.xLeft) / frame.width);
    if (particles.layer[i] == 1) {
      out.row1SumSzzDx += s.zz * dX;
      if (std::abs(out.X.back() - 0.5) < 0.1 && s.zz != 0.0) {
        ratioSum += s.xx / s.zz;
        ++ratioCount;
      }
    }
  }
  out.row1CentreSxxOverSzz = ratioCount > 0 ? ratioSum / ratioCount : 0.0;

  // The fixed row carries the upward force it exerts on its mobile partners.
  double bottomLoad = 0.0;
  for (const Contact& c : contacts) {
    const double fzOnJ = c.force().z;
    if (particles.isFixed(c.i) && !particles.isFixed(c.j)) bottomLoad += fzOnJ;
    if (particles.isFixed(c.j) && !particles.isFixed(c.i)) bottomLoad -= fzOnJ;
  }
  out.bottomLoadOverWeight = bottomLoad / frame.mobileWeight;
  for (const Contact& c : contacts) out.slidingContacts += c.slip ? 1 : 0;
  countNetwork(particles, contacts, out);
  return out;
}

}  // namespace granpile
