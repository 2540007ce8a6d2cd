#include "uneven/methods/proposed.hpp"

#include <chrono>

#include "uneven/frontend/initial_guess.hpp"

namespace uneven::methods {

PairPlan plan_pair(const frontend::FrontEnd& fe, const mapping::TerrainMap& map,
                   const config::BackEndOptions& config, const PosePair& pair, std::uint64_t seed) {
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
  // The safety net grows with the path, as its pieces do (a 150 m field path needs more than a
  // 10 m one): backend.time_limit_s per backend::kTimeLimitLength_m of path, never less.
  double length = 0.0;
  for (const InitialGuess& g : guesses) length += g.length_m;
  const double scale = std::max(1.0, length / backend::kTimeLimitLength_m);
  r.back = backend::optimize(guesses, map, config, config.backend.time_limit_s * scale);
  const auto t3 = std::chrono::steady_clock::now();
  r.back_end_ms = ms(t2, t3);
  r.plan_ms = ms(t0, t3);
  r.status = r.back.status;
  r.message = r.back.message;
  return r;
}

}  // namespace uneven::methods
