#include "uneven/mapping/point_index.hpp"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

namespace uneven::mapping {

namespace {
/// nanoflann dataset adaptor over the xy of the sorted points.
struct XyAdaptor {
  const std::vector<Point3>* pts;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return dim == 0 ? (*pts)[i].x : (*pts)[i].y;
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, XyAdaptor>,
                                                 XyAdaptor, 2, std::uint32_t>;
}  // namespace

struct PointIndex::KdTree {
  XyAdaptor adaptor;
  Tree tree;
  explicit KdTree(const std::vector<Point3>* pts)
      : adaptor{pts}, tree(2, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

PointIndex::PointIndex(const std::vector<Point3>& points, double bucket_m) {
  float lo_x = points.front().x, hi_x = lo_x, lo_y = points.front().y, hi_y = lo_y;
  for (const auto& p : points) {
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  }
  x0_ = lo_x;
  y0_ = lo_y;
  inv_bucket_ = 1.0 / bucket_m;
  // Bucket count is bounded (at most 4096 per axis) so that huge clouds cost memory linearly.
  const double span = std::max(hi_x - lo_x, hi_y - lo_y);
  if (span * inv_bucket_ > 4095.0) inv_bucket_ = 4095.0 / span;
  nbx_ = static_cast<int>(std::floor((hi_x - lo_x) * inv_bucket_)) + 1;
  nby_ = static_cast<int>(std::floor((hi_y - lo_y) * inv_bucket_)) + 1;

  // Counting sort by bucket (stable: the order within a bucket is the input order).
  const std::size_t nb = static_cast<std::size_t>(nbx_) * nby_;
  std::vector<std::uint32_t> bucket_of(points.size());
  start_.assign(nb + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t b =
        static_cast<std::size_t>(bucket_x(points[i].x)) * nby_ + bucket_y(points[i].y);
    bucket_of[i] = static_cast<std::uint32_t>(b);
    ++start_[b + 1];
  }
  for (std::size_t b = 0; b < nb; ++b) start_[b + 1] += start_[b];
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  points_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) points_[fill[bucket_of[i]]++] = points[i];
  kd_ = std::make_unique<KdTree>(&points_);
}

PointIndex::~PointIndex() = default;

int PointIndex::bucket_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - x0_) * inv_bucket_)), 0, nbx_ - 1);
}
int PointIndex::bucket_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - y0_) * inv_bucket_)), 0, nby_ - 1);
}

std::uint32_t PointIndex::nearest_xy(double x, double y) const {
  const float q[2] = {static_cast<float>(x), static_cast<float>(y)};
  std::uint32_t idx = 0;
  float d2 = 0.0f;
  nanoflann::KNNResultSet<float, std::uint32_t> result(1);
  result.init(&idx, &d2);
  kd_->tree.findNeighbors(result, q, nanoflann::SearchParams());
  return idx;
}

}  // namespace uneven::mapping
