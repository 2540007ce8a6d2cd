#pragma once
/// The method `proposed`: this project's planner, one start-goal query through the front end,
/// the initial guesses and the back end (DESIGN.md sections 3 and 4).
#include <cstdint>

#include "uneven/backend/optimizer.hpp"
#include "uneven/config/config.hpp"
#include "uneven/frontend/front_end.hpp"

namespace uneven::methods {

struct PairPlan {
  PlanStatus status = PlanStatus::kError;  ///< the first stage that failed, else the back end's
  std::string message;
  frontend::FrontEndResult front;
  backend::BackendResult back;
  double front_end_ms = 0.0, back_end_ms = 0.0;
  double plan_ms = 0.0;  ///< front end + initial guess + back end (CONTRACT.md section 8)
};

/// Plans `pair` with the front end `fe` (made for `map`), the initial guesses and the back end
/// of `back_end`. `seed` picks the front end's RNG stream. Never throws for planning outcomes.
PairPlan plan_pair(const frontend::FrontEnd& fe, const mapping::TerrainMap& map,
                   const config::BackEndOptions& back_end, const PosePair& pair,
                   std::uint64_t seed);

}  // namespace uneven::methods
