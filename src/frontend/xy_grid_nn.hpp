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
#include <utility>
#include <vector>

namespace uneven::frontend::ompl_detail {

/// Exact nearest neighbours under the curve distance (Dubins or Reeds-Shepp): elements are
/// bucketed by (x, y) in a dense grid that grows with their extent, and since such a curve is never
/// shorter than the straight line, rings of buckets are searched outward until the next ring is
/// farther (in the plane) than the k-th best curve distance. Each distance is computed once per
/// query (OMPL's linear structure re-computes them inside a sort), and ties keep insertion order,
/// so results are deterministic.
template <typename T>
class XyGridNN : public ompl::NearestNeighbors<T> {
 public:
  using XyFn = std::function<std::pair<double, double>(const T&)>;
  XyGridNN(XyFn xy, double cell) : xy_(std::move(xy)), cell_(cell) {}
  bool reportsSortedResults() const override { return true; }
  void clear() override {
    heads_.clear();
    nodes_.clear();
    all_.clear();
    used_.clear();
    nx_ = ny_ = 0;
    have_ = false;
  }
  void add(const T& d) override {
    const auto [cx, cy] = cell_of(d);
    cover(cx, cy);
    std::int32_t& head = heads_[slot(cx, cy)];
    nodes_.push_back({d, nodes_.size(), head});
    head = static_cast<std::int32_t>(nodes_.size() - 1);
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
    if (!inside(cx, cy)) return false;
    for (std::int32_t* link = &heads_[slot(cx, cy)]; *link >= 0;
         link = &nodes_[static_cast<std::size_t>(*link)].next) {
      Node& n = nodes_[static_cast<std::size_t>(*link)];
      if (n.value == d) {
        *link = n.next;  // unlinked; its storage stays until clear()
        all_.erase(std::find(all_.begin(), all_.end(), d));
        return true;
      }
    }
    return false;
  }
  /// Queries for which `is_once(q)` holds (RRT*'s goal samples) get the nearest element not
  /// returned to such a query before: extending from a vertex toward the goal checks the same
  /// curve each time, and a vertex whose curve is blocked would otherwise shadow the goal from
  /// every vertex behind it until a nearer one appears (mountain pair 53: 4 853 iterations).
  void set_once_queries(std::function<bool(const T&)> is_once) { is_once_ = std::move(is_once); }
  T nearest(const T& q) const override {
    std::vector<T> v;
    const bool once = is_once_ && is_once_(q);
    search(q, 1, std::numeric_limits<double>::infinity(), v, once);
    if (v.empty() && once) search(q, 1, std::numeric_limits<double>::infinity(), v);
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
  /// An element in its cell's list (newest first; the order within a cell does not matter:
  /// hits are ranked by distance, then insertion).
  struct Node {
    T value;
    std::size_t seq;
    std::int32_t next;  // the cell's next node, -1 at the end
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
  bool inside(int cx, int cy) const {
    return cx >= ox_ && cx < ox_ + nx_ && cy >= oy_ && cy < oy_ + ny_;
  }
  std::size_t slot(int cx, int cy) const {
    return static_cast<std::size_t>(cx - ox_) * static_cast<std::size_t>(ny_) +
           static_cast<std::size_t>(cy - oy_);
  }
  /// Grows the dense array of cells to hold (cx, cy), with room on the side it grew (half the
  /// extent, at least kGrowCells) so that a growing tree re-lays it a few times only.
  void cover(int cx, int cy) {
    if (inside(cx, cy)) return;
    int x0 = ox_, x1 = ox_ + nx_, y0 = oy_, y1 = oy_ + ny_;  // half-open
    if (nx_ == 0) {
      x0 = cx - kGrowCells;
      x1 = cx + kGrowCells + 1;
      y0 = cy - kGrowCells;
      y1 = cy + kGrowCells + 1;
    }
    const int gx = std::max(kGrowCells, nx_ / 2), gy = std::max(kGrowCells, ny_ / 2);
    if (cx < x0) x0 = cx - gx;
    if (cx >= x1) x1 = cx + gx + 1;
    if (cy < y0) y0 = cy - gy;
    if (cy >= y1) y1 = cy + gy + 1;
    std::vector<std::int32_t> heads(
        static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0), -1);
    for (int x = ox_; x < ox_ + nx_; ++x)
      for (int y = oy_; y < oy_ + ny_; ++y)
        heads[static_cast<std::size_t>(x - x0) * static_cast<std::size_t>(y1 - y0) +
              static_cast<std::size_t>(y - y0)] = heads_[slot(x, y)];
    heads_ = std::move(heads);
    ox_ = x0;
    oy_ = y0;
    nx_ = x1 - x0;
    ny_ = y1 - y0;
  }
  /// The k nearest within `radius`; with `once`, among the elements not returned with `once`
  /// before, and marks the ones returned.
  void search(const T& q, std::size_t k, double radius, std::vector<T>& out,
              bool once = false) const {
    out.clear();
    if (all_.empty() || k == 0) return;
    const auto [qx, qy] = cell_of(q);
    const int max_ring = std::max({qx - lo_x_, hi_x_ - qx, qy - lo_y_, hi_y_ - qy, 0});
    std::priority_queue<Hit> best;  // max-heap of the k best so far
    // Plain locals, not a structured binding: a lambda may not capture one (C++17).
    const auto q_xy = xy_(q);
    const double px = q_xy.first, py = q_xy.second;
    auto consider = [&](int cx, int cy) {
      if (!inside(cx, cy)) return;
      for (std::int32_t i = heads_[slot(cx, cy)]; i >= 0;
           i = nodes_[static_cast<std::size_t>(i)].next) {
        const Node& item = nodes_[static_cast<std::size_t>(i)];
        if (once && item.seq < used_.size() && used_[item.seq]) continue;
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
    for (auto it = hits.rbegin(); it != hits.rend(); ++it) {
      out.push_back(it->value);
      if (once) {
        if (used_.size() <= it->seq) used_.resize(nodes_.size(), false);
        used_[it->seq] = true;
      }
    }
  }

  static constexpr int kGrowCells = 16;

  XyFn xy_;
  double cell_;
  // Cells in a dense array over the elements' extent (an empty cell costs one load: a ring
  // search crosses many), each the head of its list of nodes.
  std::vector<std::int32_t> heads_;
  int ox_ = 0, oy_ = 0, nx_ = 0, ny_ = 0;  // the array's first cell and size
  std::vector<Node> nodes_;
  std::vector<T> all_;
  std::function<bool(const T&)> is_once_;
  mutable std::vector<bool> used_;  // by seq: returned to a `once` query
  bool have_ = false;
  int lo_x_ = 0, hi_x_ = 0, lo_y_ = 0, hi_y_ = 0;
};

}  // namespace uneven::frontend::ompl_detail
