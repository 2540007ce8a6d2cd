#pragma once
/// Spatial index over the preprocessed terrain cloud: xy buckets for range gathering and a
/// 2-D kd-tree (nanoflann) for the nearest point in (x, y).
#include <cstdint>
#include <memory>
#include <vector>

#include "uneven/core/types.hpp"

namespace uneven::mapping {

class PointIndex {
 public:
  /// `bucket_m` is the edge of the xy buckets [m].
  PointIndex(const std::vector<Point3>& points, double bucket_m);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// Index (into points()) of the point nearest to (x, y) in the xy plane. Never fails: the
  /// cloud has at least one point.
  std::uint32_t nearest_xy(double x, double y) const;

  /// Calls f(first, last) for each run [first, last) of consecutive indices into points() whose
  /// buckets overlap the square [x +- r] x [y +- r] (one run per bucket row); together they are a
  /// superset of the points within r of (x, y).
  template <typename F>
  void for_each_run_near(double x, double y, double r, F&& f) const {
    const int bx0 = bucket_x(x - r), bx1 = bucket_x(x + r);
    const int by0 = bucket_y(y - r), by1 = bucket_y(y + r);
    for (int bx = bx0; bx <= bx1; ++bx) {
      const std::size_t row = static_cast<std::size_t>(bx) * nby_;
      f(static_cast<std::size_t>(start_[row + by0]),
        static_cast<std::size_t>(start_[row + by1 + 1]));
    }
  }
  /// Calls f(i) for every point whose bucket overlaps the square [x +- r] x [y +- r]
  /// (a superset of the points within r of (x, y)).
  template <typename F>
  void for_each_near(double x, double y, double r, F&& f) const {
    for_each_run_near(x, y, r, [&](std::size_t first, std::size_t last) {
      for (std::size_t k = first; k < last; ++k) f(k);
    });
  }

  /// Points sorted by bucket.
  const std::vector<Point3>& points() const { return points_; }

 private:
  int bucket_x(double x) const;
  int bucket_y(double y) const;

  std::vector<Point3> points_;
  std::vector<std::uint32_t> start_;  // bucket b holds points [start_[b], start_[b + 1])
  double x0_ = 0.0, y0_ = 0.0, inv_bucket_ = 1.0;
  int nbx_ = 1, nby_ = 1;
  struct KdTree;
  std::unique_ptr<KdTree> kd_;
};

}  // namespace uneven::mapping
