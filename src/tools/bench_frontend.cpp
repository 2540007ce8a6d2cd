// Front-end benchmark (issue 4): success rate, time and path length of each front end on a
// scenario's random pairs (whose starts and goals lie in the largest traversable region).
// Usage: bench_frontend SCENARIO.yaml [--pairs N] [--planners a,b,...] [--set KEY=VALUE]...
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_setup.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/path.hpp"
#include "uneven/core/random.hpp"
#include "uneven/core/stats.hpp"
#include "uneven/core/text.hpp"
#include "uneven/frontend/front_end.hpp"
#include "uneven/pipeline/world.hpp"

using namespace uneven;

int main(int argc, char** argv) {
  CLI::App app{"The front ends alone on a scenario's random pairs, one thread"};
  bench_tools::SetupOptions so;
  std::string planner_list = "rrtstar,informed_rrtstar,bitstar,hybrid_astar";
  bench_tools::add_setup_options(app, so);
  app.add_option("--planners", planner_list, "Front ends to run, comma-separated")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::vector<std::string> planners = split(planner_list, ',');
  log::set_level(log::Level::kWarn);
  try {
    const bench_tools::Setup setup = bench_tools::load_setup(so);
    const config::Scenario& sc = setup.scenario;
    const mapping::TerrainMap& map = setup.world->map();
    const std::vector<PosePair>& pairs = setup.local_pairs;
    std::printf("scenario %s: %zu pairs\n", sc.name.c_str(), pairs.size());
    std::printf("%-17s %8s %10s %10s %10s %10s %10s %10s %8s\n", "front end", "success", "mean ms",
                "median ms", "p95 ms", "first ms", "length m", "reverse m", "invalid");
    for (const auto& name : planners) {
      config::Config cfg = sc.config;
      config::apply_set(cfg, "frontend.planner=" + name);
      // Hybrid A*'s primitives drive forward: it is compared with the scenario's curves as is.
      if (name == "hybrid_astar") config::apply_set(cfg, "frontend.state_space=dubins");
      const auto fe = frontend::make_front_end(config::front_end_options(cfg), map);
      const frontend::PoseChecker checker(map, cfg.frontend.occupancy);
      std::vector<double> times, firsts, lengths, reverses;
      int ok = 0, invalid = 0, border_failures = 0, border_pairs = 0;
      // A forward-only car cannot turn around within 2 turning radii of the map border: count
      // the pairs whose start or goal lies there, and the failures among them.
      const double clearance = 2.0 * frontend::turning_radius(cfg.vehicle);
      const auto& gs = map.spec();
      auto near_border = [&](const Pose2& q) {
        return q.x - gs.x_min < clearance || gs.x_max() - q.x < clearance ||
               q.y - gs.y_min < clearance || gs.y_max() - q.y < clearance;
      };
      std::string failures;
      std::vector<std::pair<double, std::string>> slowest;  // (ms, description) of ok pairs
      for (const auto& p : pairs) {
        const bool border = near_border(p.start) || near_border(p.goal);
        border_pairs += border;
        const auto r = fe->plan(p.start, p.goal, pair_stream_seed(cfg.frontend.seed, p.id));
        if (r.status == PlanStatus::kOk) {
          ++ok;
          times.push_back(r.time_ms);
          firsts.push_back(r.first_solution_ms);
          lengths.push_back(r.length_m);
          reverses.push_back(reverse_length(r.path));
          if (frontend::first_invalid_pose(checker, r.path, 0.005) >= 0) ++invalid;
          char line[200];
          std::snprintf(
              line, sizeof line,
              "  slow pair %d: %.1f ms, first solution %.1f ms, %lld iterations, %.2f m\n", p.id,
              r.time_ms, r.first_solution_ms, r.iterations, r.length_m);
          slowest.emplace_back(r.time_ms, line);
        } else {
          border_failures += border;
          if (failures.size() < 1600) {
            char poses[160];
            std::snprintf(poses, sizeof poses, " [(%.2f, %.2f, %.2f) -> (%.2f, %.2f, %.2f)]%s",
                          p.start.x, p.start.y, p.start.yaw, p.goal.x, p.goal.y, p.goal.yaw,
                          border ? " near the border" : "");
            failures += "  pair " + std::to_string(p.id) + ": " + status_name(r.status) + " " +
                        r.message + poses + "\n";
          }
        }
      }
      const int interior = static_cast<int>(pairs.size()) - border_pairs;
      const int interior_failures = static_cast<int>(pairs.size()) - ok - border_failures;
      std::printf(
          "%-17s %7.1f%% %10.2f %10.2f %10.2f %10.2f %10.2f %10.2f %8d   interior pairs %d: "
          "%.1f%%\n",
          name.c_str(), 100.0 * ok / pairs.size(), mean_of(times), quantile_of(times, 0.5),
          quantile_of(times, 0.95), quantile_of(firsts, 0.5), mean_of(lengths), mean_of(reverses),
          invalid, interior,
          interior > 0 ? 100.0 * (interior - interior_failures) / interior : 0.0);
      std::fputs(failures.c_str(), stdout);
      std::sort(slowest.rbegin(), slowest.rend());
      for (std::size_t i = 0; i < std::min<std::size_t>(3, slowest.size()); ++i)
        std::fputs(slowest[i].second.c_str(), stdout);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
