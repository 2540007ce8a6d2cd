// Planner benchmark (issue 5): front end + back end on a scenario's random pairs, summarised as
// success, timings (mean, median, p95; front/back), mean |kappa| and the worst dense violation.
// Usage: bench_planner SCENARIO.yaml [--pairs N] [--set KEY=VALUE]... [--csv FILE]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bench_setup.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/log.hpp"
#include "uneven/core/stats.hpp"
#include "uneven/pipeline/evaluate.hpp"
#include "uneven/pipeline/world.hpp"

using namespace uneven;

int main(int argc, char** argv) {
  CLI::App app{"Front end + back end on a scenario's random pairs, one thread"};
  bench_tools::SetupOptions so;
  std::string csv;
  bench_tools::add_setup_options(app, so);
  app.add_option("--csv", csv, "Also write one row per pair to this file");
  CLI11_PARSE(app, argc, argv);
  log::set_level(log::Level::kWarn);
  try {
    const bench_tools::Setup setup = bench_tools::load_setup(so);
    const config::Scenario& sc = setup.scenario;
    const std::vector<PosePair>& pairs = setup.local_pairs;
    const auto method = setup.world->make_method(sc.config);
    std::ofstream out;
    if (!csv.empty()) {
      out.open(csv);
      out << "pair_id,status,front_end_ms,back_end_ms,plan_ms,kappa_mean,duration_s,max_rel_"
             "violation,evaluations,outer,message\n";
    }
    std::map<std::string, int> counts;
    std::vector<double> plan, front, back, kappa, duration, viol;
    int path_found = 0;
    for (const auto& p : pairs) {
      const methods::MethodResult r = method->plan(p, pipeline::pair_seed(sc.config, p.id));
      ++counts[status_name(r.status)];
      if (!r.path.empty()) ++path_found;
      if (r.status == PlanStatus::kOk) {
        plan.push_back(r.plan_ms);
        front.push_back(r.front_end_ms);
        back.push_back(r.back_end_ms);
        kappa.push_back(r.untimed ? r.untimed->kappa_mean : r.assessment.kappa_mean);
        duration.push_back(r.assessment.duration_s);
      }
      if (r.has_trajectory) viol.push_back(r.assessment.max_rel_violation());
      if (out) {
        std::string msg = r.message;
        std::replace(msg.begin(), msg.end(), ',', ';');
        out << p.id << "," << status_name(r.status) << "," << r.front_end_ms << "," << r.back_end_ms
            << "," << r.plan_ms << "," << r.assessment.kappa_mean << "," << r.assessment.duration_s
            << "," << r.assessment.max_rel_violation() << "," << r.evaluations << ","
            << r.outer_iterations << "," << msg << "\n";
      }
    }
    const double n = static_cast<double>(pairs.size());
    std::printf("%s (%s): %zu pairs, path found %d; statuses:", sc.name.c_str(), method->name(),
                pairs.size(), path_found);
    for (const auto& [k, v] : counts) std::printf(" %s %d", k.c_str(), v);
    std::printf("\n  success %.1f%% of pairs, %.1f%% of pairs with a path\n",
                100.0 * counts["ok"] / n, path_found ? 100.0 * counts["ok"] / path_found : 0.0);
    std::printf("  plan ms    mean %.1f  median %.1f  p95 %.1f\n", mean_of(plan),
                quantile_of(plan, 0.5), quantile_of(plan, 0.95));
    std::printf("  front ms   mean %.1f  median %.1f  p95 %.1f\n", mean_of(front),
                quantile_of(front, 0.5), quantile_of(front, 0.95));
    std::printf("  back ms    mean %.1f  median %.1f  p95 %.1f\n", mean_of(back),
                quantile_of(back, 0.5), quantile_of(back, 0.95));
    std::printf("  trajectory duration mean %.2f s\n", mean_of(duration));
    std::printf("  kappa_mean %.3f 1/m   worst dense violation (trajectories returned) %.4f\n",
                mean_of(kappa), viol.empty() ? 0.0 : *std::max_element(viol.begin(), viol.end()));
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
