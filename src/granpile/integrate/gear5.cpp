#include "granpile/integrate/gear5.hpp"

#include "granpile/core/errors.hpp"
#include "granpile/core/parallel.hpp"

namespace granpile {

template <class T>
BasicGear5<T>::BasicGear5(double dt) : dt_(dt) {
  GRANPILE_ASSERT(dt > 0.0, "time step must be positive");
}

template <class T>
void BasicGear5<T>::start(std::span<const T> position, std::span<const T> velocity) {
  GRANPILE_ASSERT(position.size() == velocity.size(), "position and velocity sizes differ");
  r_[0].assign(position.begin(), position.end());
  r_[1].resize(velocity.size());
  for (std::size_t i = 0; i < velocity.size(); ++i) r_[1][i] = dt_ * velocity[i];
  for (int k = 2; k < 6; ++k) r_[k].assign(position.size(), T{});
}

template <class T>
void BasicGear5<T>::setDerivative(int k, std::size_t i, T value) {
  GRANPILE_ASSERT(k >= 2 && k <= 5, "only derivatives 2..5 can be set");
  double scale = 1.0;
  for (int m = 1; m <= k; ++m) scale *= dt_ / m;
  r_[k][i] = scale * value;
}

template <class T>
void BasicGear5<T>::setPositionAndVelocity(std::span<const T> position,
                                           std::span<const T> velocity) {
  for (std::size_t i = 0; i < r_[0].size(); ++i) {
    r_[0][i] = position[i];
    r_[1][i] = dt_ * velocity[i];
  }
}

template <class T>
void BasicGear5<T>::restore(const std::array<std::vector<T>, 6>& scaled, std::span<T> position,
                            std::span<T> velocity) {
  r_ = scaled;
  const double invDt = 1.0 / dt_;
  for (std::size_t i = 0; i < r_[0].size(); ++i) {
    position[i] = r_[0][i];
    velocity[i] = invDt * r_[1][i];
  }
}

template <class T>
void BasicGear5<T>::predict(std::span<T> position, std::span<T> velocity) {
  const double invDt = 1.0 / dt_;
  parallelFor(static_cast<std::ptrdiff_t>(r_[0].size()), [&](std::ptrdiff_t i) {
    T& r0 = r_[0][i];
    T& r1 = r_[1][i];
    T& r2 = r_[2][i];
    T& r3 = r_[3][i];
    T& r4 = r_[4][i];
    const T r5 = r_[5][i];
    r0 += r1 + r2 + r3 + r4 + r5;
    r1 += 2.0 * r2 + 3.0 * r3 + 4.0 * r4 + 5.0 * r5;
    r2 += 3.0 * r3 + 6.0 * r4 + 10.0 * r5;
    r3 += 4.0 * r4 + 10.0 * r5;
    r4 += 5.0 * r5;
    position[i] = r0;
    velocity[i] = invDt * r1;
  });
}

template class BasicGear5<Vec2>;
template class BasicGear5<double>;

}  // namespace granpile
