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
  parallelFor(static_cast<std::ptrdiff_t>(r_[0].size()), [&](std::ptrdiff_t k) {
    const auto i = static_cast<std::size_t>(k);
    predictOne(i);
    write(i, position, velocity);
  });
}

template class BasicGear5<Vec2>;
template class BasicGear5<double>;

}  // namespace granpile
