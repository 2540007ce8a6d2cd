// The front end's grid nearest-neighbour structure against OMPL's exhaustive one.
#include <gtest/gtest.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>

#include <cmath>
#include <memory>
#include <vector>

#include "uneven/core/random.hpp"
#include "xy_grid_nn.hpp"

namespace uneven::frontend::ompl_detail {
namespace {

struct Pt {
  double x, y, yaw;
};

/// Never below the planar distance (what the grid's pruning relies on), asymmetric like a
/// Dubins distance: the planar length plus a turning term that depends on the direction.
double curve_like(const Pt* a, const Pt* b) {
  const double planar = std::hypot(b->x - a->x, b->y - a->y);
  const double heading = std::atan2(b->y - a->y, b->x - a->x);
  return planar + 0.3 * std::abs(std::remainder(heading - a->yaw, 2 * M_PI)) +
         0.1 * std::abs(std::remainder(b->yaw - a->yaw, 2 * M_PI));
}

TEST(XyGridNN, NearestKAndRadiusQueriesEqualOmplsLinearSearch) {
  Rng rng(3);
  std::vector<std::unique_ptr<Pt>> store;
  XyGridNN<const Pt*> grid([](const Pt* const& p) { return std::make_pair(p->x, p->y); }, 0.5);
  ompl::NearestNeighborsLinear<const Pt*> linear;
  grid.setDistanceFunction(curve_like);
  linear.setDistanceFunction(curve_like);
  auto point = [&rng] {
    return Pt{rng.uniform(-6, 6), rng.uniform(-4, 4), rng.uniform(-M_PI, M_PI)};
  };
  for (int i = 0; i < 1500; ++i) {
    store.push_back(std::make_unique<Pt>(point()));
    // Now and then one far out on either side, so that the grid grows its cells in every
    // direction while it holds elements.
    if (i % 150 == 149) {
      store.back()->x += (i / 150 % 2 ? -1 : 1) * (12.0 + i / 100);
      store.back()->y += (i / 300 % 2 ? -1 : 1) * (9.0 + i / 120);
    }
    grid.add(store.back().get());
    linear.add(store.back().get());
    // Every so often remove one, as RRT* never does but the interface allows.
    if (i % 97 == 96) {
      const Pt* gone = store[static_cast<std::size_t>(i / 2)].get();
      ASSERT_TRUE(grid.remove(gone));
      ASSERT_TRUE(linear.remove(gone));
    }
  }
  ASSERT_EQ(grid.size(), linear.size());
  int nonempty_radius = 0;
  for (int q = 0; q < 300; ++q) {
    // Queries inside and well outside the points' extent.
    Pt query = point();
    if (q % 10 == 0) query.x += 20.0;
    std::vector<const Pt*> a, b;
    for (std::size_t k : {1u, 7u, 40u}) {
      grid.nearestK(&query, k, a);
      linear.nearestK(&query, k, b);
      ASSERT_EQ(a, b) << "query " << q << ", k " << k;
    }
    EXPECT_EQ(grid.nearest(&query), linear.nearest(&query));
    for (double r : {0.3, 1.0, 2.5}) {
      grid.nearestR(&query, r, a);
      linear.nearestR(&query, r, b);
      ASSERT_EQ(a, b) << "query " << q << ", radius " << r;
      nonempty_radius += !a.empty();
    }
  }
  EXPECT_GT(nonempty_radius, 300);  // the radius queries found neighbours, not only nothing
  std::vector<const Pt*> all;
  grid.list(all);
  EXPECT_EQ(all.size(), linear.size());
}

TEST(XyGridNN, OnceQueriesGetEachElementOnceNearestFirst) {
  Rng rng(5);
  std::vector<std::unique_ptr<Pt>> store;
  XyGridNN<const Pt*> grid([](const Pt* const& p) { return std::make_pair(p->x, p->y); }, 0.5);
  ompl::NearestNeighborsLinear<const Pt*> linear;
  grid.setDistanceFunction(curve_like);
  linear.setDistanceFunction(curve_like);
  for (int i = 0; i < 200; ++i) {
    store.push_back(
        std::make_unique<Pt>(Pt{rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-M_PI, M_PI)}));
    grid.add(store.back().get());
    linear.add(store.back().get());
  }
  const Pt goal{1.0, 0.5, 0.3}, other{-1.0, -0.5, 2.0};
  grid.set_once_queries([&goal](const Pt* const& q) { return q == &goal; });
  std::vector<const Pt*> ranked;
  linear.nearestK(&goal, store.size(), ranked);
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    ASSERT_EQ(grid.nearest(&goal), ranked[i]) << "once-query " << i;
    // Other queries are plain nearest-neighbour queries in between.
    ASSERT_EQ(grid.nearest(&other), linear.nearest(&other));
  }
  // All used: the nearest again.
  EXPECT_EQ(grid.nearest(&goal), ranked.front());
  // Elements added later are new to the once-queries.
  store.push_back(std::make_unique<Pt>(Pt{1.0, 0.5, 0.3}));
  grid.add(store.back().get());
  EXPECT_EQ(grid.nearest(&goal), store.back().get());
}

}  // namespace
}  // namespace uneven::frontend::ompl_detail
