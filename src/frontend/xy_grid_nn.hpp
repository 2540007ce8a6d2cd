#pragma once
// Private to the front-end module: an exact nearest-neighbour structure for OMPL's RRT family
// under curve distances (tests/frontend/test_xy_grid_nn.cpp checks it against OMPL's linear
// search).
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

namespace uneven::frontend::ompl_detail {

/// Exact nearest neighbours under the curve distance (Dubins or Reeds-Shepp): elements are
/// bucketed by (x, y), and since such a curve is never shorter than the straight line, rings of
/// buckets are searched outward until the next ring is farther (in the plane) than the k-th best
/// curve distance.
/// Each distance is computed once per query (OMPL's linear structure re-computes them inside a
/// sort), and ties keep insertion order, so results are deterministic.
template <typename T>
class XyGridNN : public ompl::NearestNeighbors<T> {
 public:
  using XyFn = std::function<std::pair<double, double>(const T&)>;
  XyGridNN(XyFn xy, double cell) : xy_(std::move(xy)), cell_(cell) {}
  bool reportsSortedResults() const override { return true; }
  void clear() override {
    cells_.clear();
    all_.clear();
    seq_ = 0;
    have_ = false;
  }
  void add(const T& d) override {
    const auto [cx, cy] = cell_of(d);
    cells_[key(cx, cy)].push_back({d, seq_++});
    all_.push_back(d);
    if (!have_) {
      lo_x_ = hi_x_ = cx;
      lo_y_ = hi_y_ = cy;
      have_ = true;
    }
    lo_x_ = std::min(lo_x_, cx);
    hi_x_ = std::max(hi_x_, cx);
    lo_y_ = std::min(lo_y_, cy);
    hi_y_ = std::max(hi_y_, cy);
  }
  bool remove(const T& d) override {
    const auto [cx, cy] = cell_of(d);
    auto it = cells_.find(key(cx, cy));
    if (it == cells_.end()) return false;
    auto& v = it->second;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i].value == d) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        all_.erase(std::find(all_.begin(), all_.end(), d));
        return true;
      }
    return false;
  }
  T nearest(const T& q) const override {
    std::vector<T> v;
    nearestK(q, 1, v);
    if (v.empty()) throw ompl::Exception("XyGridNN: no elements");
    return v.front();
  }
  void nearestK(const T& q, std::size_t k, std::vector<T>& nbh) const override {
    search(q, k, std::numeric_limits<double>::infinity(), nbh);
  }
  void nearestR(const T& q, double radius, std::vector<T>& nbh) const override {
    search(q, std::numeric_limits<std::size_t>::max(), radius, nbh);
  }
  std::size_t size() const override { return all_.size(); }
  void list(std::vector<T>& data) const override { data = all_; }

 private:
  struct Item {
    T value;
    std::size_t seq;
  };
  struct Hit {
    double d;
    std::size_t seq;
    T value;
    bool operator<(const Hit& o) const { return d < o.d || (d == o.d && seq < o.seq); }
  };
  std::pair<int, int> cell_of(const T& d) const {
    const auto [x, y] = xy_(d);
    return {static_cast<int>(std::floor(x / cell_)), static_cast<int>(std::floor(y / cell_))};
  }
  static std::int64_t key(int cx, int cy) {
    return static_cast<std::int64_t>(
        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
        static_cast<std::uint32_t>(cy));
  }
  void search(const T& q, std::size_t k, double radius, std::vector<T>& out) const {
    out.clear();
    if (all_.empty() || k == 0) return;
    const auto [qx, qy] = cell_of(q);
    const int max_ring = std::max({qx - lo_x_, hi_x_ - qx, qy - lo_y_, hi_y_ - qy, 0});
    std::priority_queue<Hit> best;  // max-heap of the k best so far
    // Plain locals, not a structured binding: a lambda may not capture one (C++17).
    const auto q_xy = xy_(q);
    const double px = q_xy.first, py = q_xy.second;
    auto consider = [&](int cx, int cy) {
      const auto it = cells_.find(key(cx, cy));
      if (it == cells_.end()) return;
      for (const Item& item : it->second) {
        // The straight line is a lower bound: skip the curve (tens of trigonometric calls for
        // Reeds-Shepp) when even it cannot enter the result (equal may still win a tie on seq).
        const auto [ix, iy] = xy_(item.value);
        const double lower = std::hypot(ix - px, iy - py);
        if (lower > radius || (best.size() == k && lower > best.top().d)) continue;
        const double d = this->distFun_(item.value, q);
        if (d > radius) continue;
        const Hit h{d, item.seq, item.value};
        if (best.size() < k) {
          best.push(h);
        } else if (h < best.top()) {
          best.pop();
          best.push(h);
        }
      }
    };
    for (int r = 0; r <= max_ring; ++r) {
      // Every point of ring r is at least (r - 1) cells away in the plane.
      const double lower = std::max(0, r - 1) * cell_;
      if (lower > radius) break;
      if (best.size() == k && lower > best.top().d) break;
      if (r == 0) {
        consider(qx, qy);
        continue;
      }
      for (int dx = -r; dx <= r; ++dx) {
        consider(qx + dx, qy - r);
        consider(qx + dx, qy + r);
      }
      for (int dy = -r + 1; dy <= r - 1; ++dy) {
        consider(qx - r, qy + dy);
        consider(qx + r, qy + dy);
      }
    }
    std::vector<Hit> hits;
    hits.reserve(best.size());
    while (!best.empty()) {
      hits.push_back(best.top());
      best.pop();
    }
    for (auto it = hits.rbegin(); it != hits.rend(); ++it) out.push_back(it->value);
  }

  XyFn xy_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<Item>> cells_;
  std::vector<T> all_;
  std::size_t seq_ = 0;
  bool have_ = false;
  int lo_x_ = 0, hi_x_ = 0, lo_y_ = 0, hi_y_ = 0;
};

}  // namespace uneven::frontend::ompl_detail
