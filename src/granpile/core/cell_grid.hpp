#pragma once
/// CellGrid: the points near a point, by square cells.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "granpile/core/vec2.hpp"

namespace granpile {

/// Points by square cells, for the neighbourhood of a point: a dense grid over the points'
/// bounding box, each cell's points contiguous (a counting sort).
class CellGrid {
 public:
  /// Cells as wide as `radius`: the points within it of q lie in q's cell or the 8 around it.
  /// The grid refers to `points`, which must outlive it.
  CellGrid(const std::vector<Vec2>& points, double radius) : points_(points), cell_(radius) {
    if (points.empty()) return;
    low_ = points[0];
    Vec2 high = points[0];
    for (const Vec2 q : points) {
      low_ = {std::min(low_.x, q.x), std::min(low_.z, q.z)};
      high = {std::max(high.x, q.x), std::max(high.z, q.z)};
    }
    columns_ = static_cast<long>((high.x - low_.x) / cell_) + 1;
    rows_ = static_cast<long>((high.z - low_.z) / cell_) + 1;
    first_.assign(static_cast<std::size_t>(columns_ * rows_ + 1), 0);
    for (const Vec2 q : points) ++first_[static_cast<std::size_t>(cellOf(q) + 1)];
    for (std::size_t c = 1; c < first_.size(); ++c) first_[c] += first_[c - 1];
    order_.resize(points.size());
    std::vector<std::size_t> next(first_.begin(), first_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      order_[next[static_cast<std::size_t>(cellOf(points[i]))]++] = i;
    }
  }
  /// fn(index) for every point within the radius of q.
  template <class Fn>
  void near(Vec2 q, Fn&& fn) const {
    const long cx = static_cast<long>(std::floor((q.x - low_.x) / cell_));
    const long cz = static_cast<long>(std::floor((q.z - low_.z) / cell_));
    for (long z = std::max(0L, cz - 1); z <= std::min(rows_ - 1, cz + 1); ++z) {
      for (long x = std::max(0L, cx - 1); x <= std::min(columns_ - 1, cx + 1); ++x) {
        const auto c = static_cast<std::size_t>(z * columns_ + x);
        for (std::size_t k = first_[c]; k < first_[c + 1]; ++k) {
          if (lengthSquared(points_[order_[k]] - q) <= cell_ * cell_) fn(order_[k]);
        }
      }
    }
  }

 private:
  long cellOf(Vec2 q) const {
    return static_cast<long>((q.z - low_.z) / cell_) * columns_ +
           static_cast<long>((q.x - low_.x) / cell_);
  }
  const std::vector<Vec2>& points_;
  double cell_;
  Vec2 low_{};
  long columns_ = 0, rows_ = 0;
  std::vector<std::size_t> first_;  // cell c holds order_[first_[c]] to order_[first_[c + 1] - 1]
  std::vector<std::size_t> order_;
};

}  // namespace granpile
