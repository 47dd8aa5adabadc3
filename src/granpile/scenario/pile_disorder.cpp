#include "granpile/scenario/pile_disorder.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace granpile {
namespace {

// std::mt19937_64's sequence is fixed by the standard; its distributions are not, so the
// mapping to numbers is written out here: 53 random bits for a uniform in [0, 1).
class PortableRandom {
 public:
  explicit PortableRandom(long seed) : engine_(static_cast<std::uint64_t>(seed)) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // A standard normal number (Box-Muller; 1 - u keeps the logarithm finite).
  double normal() {
    const double u = 1.0 - uniform();
    const double v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
  }

 private:
  std::mt19937_64 engine_;
};

constexpr double kGaussianCut = 3.0;  // gaussian xi is truncated at +-3 r

double drawXi(PortableRandom& random, const DisorderSection& d) {
  switch (d.distribution) {
    case SizeDistribution::Uniform:
      return d.size * (random.uniform() - 0.5);
    case SizeDistribution::Gaussian:
      while (true) {
        const double x = random.normal();
        if (std::abs(x) <= kGaussianCut) return d.size * x;
      }
    case SizeDistribution::Bidisperse:
      return random.uniform() < d.fraction ? d.ratio - 1.0 : 0.0;
  }
  return 0.0;
}

}  // namespace

std::vector<double> disorderedDiameters(const ParticleStore& particles,
                                        const DisorderSection& disorder, double d0) {
  PortableRandom random(disorder.seed);
  std::vector<double> diameters(particles.size(), d0);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.isFixed(i) && !disorder.bottom) continue;
    diameters[i] = d0 * (1.0 + drawXi(random, disorder));
  }
  return diameters;
}

double lightestMassFactor(const DisorderSection& d) {
  if (d.mass == DisorderMass::Constant) return 1.0;
  const double smallest = d.distribution == SizeDistribution::Uniform ? 1.0 - 0.5 * d.size
                          : d.distribution == SizeDistribution::Gaussian
                              ? 1.0 - kGaussianCut * d.size
                              : std::min(1.0, d.ratio);
  return smallest * smallest;
}

void resizeGrains(ParticleStore& p, std::span<const double> target, double fraction, double d0,
                  double massOfD0, DisorderMass rule) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = d0 + fraction * (target[i] - d0);
    p.resizeDisk(i, 0.5 * d,
                 rule == DisorderMass::Area ? massOfD0 * (d / d0) * (d / d0) : massOfD0);
  }
}

}  // namespace granpile
