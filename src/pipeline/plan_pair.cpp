#include "uneven/pipeline/plan_pair.hpp"

#include <chrono>

#include "uneven/core/random.hpp"
#include "uneven/frontend/initial_guess.hpp"

namespace uneven::pipeline {

std::uint64_t pair_seed(const config::Config& config, int pair_id) {
  return pair_stream_seed(config.frontend.seed, pair_id);
}

PairPlan plan_pair(const frontend::FrontEnd& fe, const mapping::TerrainMap& map,
                   const config::Config& config, const PosePair& pair, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  PairPlan r;
  r.front = fe.plan(pair.start, pair.goal, seed);
  const auto t1 = std::chrono::steady_clock::now();
  r.front_end_ms = ms(t0, t1);
  if (r.front.status != PlanStatus::kOk) {
    r.status = r.front.status;
    r.message = r.front.message;
    r.plan_ms = r.front_end_ms;
    return r;
  }
  // One guess per direction of travel (a single one for forward-only front ends).
  const std::vector<InitialGuess> guesses =
      frontend::make_initial_guesses(r.front.path, config.backend, config.limits);
  const auto t2 = std::chrono::steady_clock::now();
  r.back = backend::optimize(guesses, map, config);
  const auto t3 = std::chrono::steady_clock::now();
  r.back_end_ms = ms(t2, t3);
  r.plan_ms = ms(t0, t3);
  r.status = r.back.status;
  r.message = r.back.message;
  return r;
}

}  // namespace uneven::pipeline
