// The configuration schema: every key of configs/default.yaml with how it is read from YAML,
// printed, and the values it accepts (CONTRACT.md's names). The loader is yaml_loader.cpp.
#include "schema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"
#include "uneven/core/types.hpp"

namespace uneven::config::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

ValueRange above(double lo, std::string expected) { return {lo, kInf, true, false, expected}; }
ValueRange positive() { return above(0.0, "a value > 0"); }
ValueRange at_least(double lo, std::string expected) { return {lo, kInf, false, false, expected}; }
ValueRange within(double lo, double hi, std::string expected) {
  return {lo, hi, false, false, expected};
}
ValueRange count_at_least(int lo) { return at_least(lo, "an integer >= " + std::to_string(lo)); }
ValueRange count_within(int lo, int hi) {
  return within(lo, hi, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

template <typename Access>
Param make_double(std::string key, Access access, std::optional<ValueRange> range) {
  Param p{key, nullptr, nullptr, range, nullptr};
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    access(c) = as_double(n, file, key);
  };
  p.get = [access](const Config& c) { return format_double(access(const_cast<Config&>(c))); };
  if (range)
    p.outside = [access, r = *range](const Config& c) {
      const double v = access(const_cast<Config&>(c));
      return r.contains(v) ? std::string() : format_double(v);
    };
  return p;
}

template <typename Access>
Param make_int(std::string key, Access access, std::optional<ValueRange> range) {
  Param p{key, nullptr, nullptr, range, nullptr};
  if (range)
    p.outside = [access, r = *range](const Config& c) {
      const int v = access(const_cast<Config&>(c));
      return r.contains(v) ? std::string() : std::to_string(v);
    };
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    const long long v = as_int(n, file, key);
    if (v < -2147483647LL || v > 2147483647LL)
      throw InputError(where(file, n) + ": " + key + ": integer out of range");
    access(c) = static_cast<int>(v);
  };
  p.get = [access](const Config& c) { return std::to_string(access(const_cast<Config&>(c))); };
  return p;
}

template <typename Access>
Param make_string(std::string key, Access access) {
  Param p{key, nullptr, nullptr, std::nullopt, nullptr};
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    access(c) = n.IsNull() ? std::string() : detail::as_string(n, file, key);
  };
  p.get = [access](const Config& c) {
    const std::string& v = access(const_cast<Config&>(c));
    if (v.empty()) return std::string("\"\"");
    // Quoted when YAML would read it otherwise (or it holds quotes, colons or a hash).
    std::string q = "\"";
    for (char ch : v) {
      if (ch == '"' || ch == '\\') q += '\\';
      q += ch;
    }
    return q + "\"";
  };
  return p;
}

template <typename Access>
Param make_bool(std::string key, Access access) {
  Param p{key, nullptr, nullptr, std::nullopt, nullptr};
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    const std::string v = n.IsScalar() ? n.Scalar() : "";
    if (v == "true")
      access(c) = true;
    else if (v == "false")
      access(c) = false;
    else
      throw InputError(where(file, n) + ": " + key + ": expected true or false, got " +
                       (n.IsScalar() ? "'" + v + "'" : std::string("a non-scalar")));
  };
  p.get = [access](const Config& c) {
    return std::string(access(const_cast<Config&>(c)) ? "true" : "false");
  };
  return p;
}

template <typename Access>
Param make_seed(std::string key, Access access) {
  Param p{key, nullptr, nullptr, std::nullopt, nullptr};
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    const long long v = as_int(n, file, key);
    if (v < 0) throw InputError(where(file, n) + ": " + key + ": expected an integer >= 0");
    access(c) = static_cast<std::uint64_t>(v);
  };
  p.get = [access](const Config& c) { return std::to_string(access(const_cast<Config&>(c))); };
  return p;
}

/// N numbers from a YAML list; `expected` says what the key accepts, for the error.
template <size_t N>
std::array<double, N> read_numbers(const YAML::Node& n, const std::string& file,
                                   const std::string& key, const std::string& expected) {
  if (!n.IsSequence() || n.size() != N)
    throw InputError(where(file, n) + ": " + key + ": expected " + expected);
  std::array<double, N> v{};
  for (size_t i = 0; i < N; ++i) v[i] = as_double(n[i], file, key + "[" + std::to_string(i) + "]");
  return v;
}

template <size_t N>
std::string numbers_text(const std::array<double, N>& v) {
  std::string s = "[";
  for (size_t i = 0; i < N; ++i) s += (i ? ", " : "") + format_double(v[i]);
  return s + "]";
}

/// "[i] = v" of the first element of `v` outside `r`, or empty.
template <size_t N>
std::string first_outside(const std::array<double, N>& v, const ValueRange& r) {
  for (size_t i = 0; i < N; ++i)
    if (!r.contains(v[i])) return "[" + std::to_string(i) + "] = " + format_double(v[i]);
  return {};
}

template <size_t N, typename Access>
Param make_array(std::string key, Access access, std::optional<ValueRange> range) {
  Param p{key, nullptr, nullptr, range, nullptr};
  if (range)
    p.outside = [access, r = *range](const Config& c) {
      return first_outside(access(const_cast<Config&>(c)), r);
    };
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    access(c) = read_numbers<N>(n, file, key, "a list of " + std::to_string(N) + " numbers");
  };
  p.get = [access](const Config& c) { return numbers_text(access(const_cast<Config&>(c))); };
  return p;
}

/// A list of N numbers or the word `auto` (stored as an empty optional).
template <size_t N, typename Access>
Param make_auto_array(std::string key, Access access, std::optional<ValueRange> range) {
  Param p{key, nullptr, nullptr, range, nullptr};
  if (range)
    p.outside = [access, r = *range](const Config& c) {
      const auto& v = access(const_cast<Config&>(c));
      return v ? first_outside(*v, r) : std::string();
    };
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    if (n.IsScalar() && n.Scalar() == "auto")
      access(c).reset();
    else
      access(c) =
          read_numbers<N>(n, file, key, "auto or a list of " + std::to_string(N) + " numbers");
  };
  p.get = [access](const Config& c) {
    const auto& v = access(const_cast<Config&>(c));
    return v ? numbers_text(*v) : std::string("auto");
  };
  return p;
}

/// `all` (stored as an empty list) or a list of distinct integer codes in [0, 255].
template <typename Access>
Param make_code_list(std::string key, Access access) {
  Param p{key, nullptr, nullptr, std::nullopt, nullptr};
  p.set = [key, access](Config& c, const YAML::Node& n, const std::string& file) {
    std::vector<int>& out = access(c);
    out.clear();
    if (n.IsScalar() && n.Scalar() == "all") return;
    if (!n.IsSequence() || n.size() == 0)
      throw InputError(where(file, n) + ": " + key +
                       ": expected all or a non-empty list of integers in [0, 255]");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string at = key + "[" + std::to_string(i) + "]";
      const long long v = as_int(n[i], file, at);
      if (v < 0 || v > 255)
        throw InputError(where(file, n[i]) + ": " + at + ": expected an integer in [0, 255], got " +
                         std::to_string(v));
      if (std::find(out.begin(), out.end(), static_cast<int>(v)) != out.end())
        throw InputError(where(file, n[i]) + ": " + at + ": " + std::to_string(v) +
                         " is listed twice");
      out.push_back(static_cast<int>(v));
    }
  };
  p.get = [access](const Config& c) {
    const std::vector<int>& v = access(const_cast<Config&>(c));
    if (v.empty()) return std::string("all");
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + "]";
  };
  return p;
}

template <typename E, typename Access>
Param make_enum(std::string key, Access access, std::vector<std::pair<std::string, E>> names) {
  Param p{key, nullptr, nullptr, std::nullopt, nullptr};
  p.set = [key, access, names](Config& c, const YAML::Node& n, const std::string& file) {
    const std::string s = detail::as_string(n, file, key);
    for (const auto& [name, value] : names) {
      if (name == s) {
        access(c) = value;
        return;
      }
    }
    std::string allowed;
    for (const auto& [name, value] : names) allowed += (allowed.empty() ? "" : " | ") + name;
    throw InputError(where(file, n) + ": " + key + ": expected one of " + allowed + ", got '" + s +
                     "'");
  };
  p.get = [access, names](const Config& c) {
    const E v = access(const_cast<Config&>(c));
    for (const auto& [name, value] : names)
      if (value == v) return name;
    return std::string("?");
  };
  return p;
}

}  // namespace

#define UNEVEN_FIELD(path) \
  [](Config & c) -> auto& { return c.path; }

const std::vector<Param>& schema() {
  static const std::vector<Param> kParams = {
      make_enum<MethodKind>("method", UNEVEN_FIELD(method),
                            {{"proposed", MethodKind::kProposed},
                             {"wang", MethodKind::kWang},
                             {"krusi", MethodKind::kKrusi},
                             {"putn", MethodKind::kPutn}}),
      make_double("methods.wang.grid_m", UNEVEN_FIELD(methods.wang.grid_m), positive()),
      make_double("methods.wang.voxel_m", UNEVEN_FIELD(methods.wang.voxel_m), positive()),
      make_double("methods.wang.cost_scale", UNEVEN_FIELD(methods.wang.cost_scale),
                  at_least(0.0, "a value >= 0")),
      make_double("methods.wang.cost_floor", UNEVEN_FIELD(methods.wang.cost_floor),
                  at_least(0.0, "a value >= 0")),
      make_double("methods.wang.cost_cap", UNEVEN_FIELD(methods.wang.cost_cap), positive()),
      make_double("methods.wang.field_radius_m", UNEVEN_FIELD(methods.wang.field_radius_m),
                  positive()),
      make_double("methods.wang.heuristic_factor", UNEVEN_FIELD(methods.wang.heuristic_factor),
                  within(0.0, 10.0, "a factor in [0, 10]")),
      make_double("methods.wang.astar_field_bias", UNEVEN_FIELD(methods.wang.astar_field_bias),
                  at_least(0.0, "a value >= 0")),
      make_double("methods.wang.astar_height_bias", UNEVEN_FIELD(methods.wang.astar_height_bias),
                  at_least(0.0, "a value >= 0")),
      make_int("methods.wang.astar_max_expansions", UNEVEN_FIELD(methods.wang.astar_max_expansions),
               count_at_least(1)),
      make_double("methods.wang.piece_length_m", UNEVEN_FIELD(methods.wang.piece_length_m),
                  positive()),
      make_double("methods.wang.lift_m", UNEVEN_FIELD(methods.wang.lift_m),
                  at_least(0.0, "a value >= 0")),
      make_int("methods.wang.samples_per_piece", UNEVEN_FIELD(methods.wang.samples_per_piece),
               count_within(1, 128)),
      make_double("methods.wang.clearance_m", UNEVEN_FIELD(methods.wang.clearance_m), positive()),
      make_double("methods.wang.rho_time", UNEVEN_FIELD(methods.wang.rho_time),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.wang.rho_obstacle", UNEVEN_FIELD(methods.wang.rho_obstacle),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.wang.rho_velocity", UNEVEN_FIELD(methods.wang.rho_velocity),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.wang.rho_acceleration", UNEVEN_FIELD(methods.wang.rho_acceleration),
                  at_least(0.0, "a weight >= 0")),
      make_int("methods.wang.max_evaluations", UNEVEN_FIELD(methods.wang.max_evaluations),
               count_at_least(1)),
      make_double("methods.wang.ftol_rel", UNEVEN_FIELD(methods.wang.ftol_rel), positive()),
      make_int("methods.krusi.connect_iterations", UNEVEN_FIELD(methods.krusi.connect_iterations),
               count_at_least(1)),
      make_int("methods.krusi.max_iterations", UNEVEN_FIELD(methods.krusi.max_iterations),
               count_at_least(0)),
      make_double("methods.krusi.tube_m", UNEVEN_FIELD(methods.krusi.tube_m), positive()),
      make_int("methods.krusi.density_window", UNEVEN_FIELD(methods.krusi.density_window),
               count_at_least(1)),
      make_double("methods.krusi.density_threshold", UNEVEN_FIELD(methods.krusi.density_threshold),
                  within(0.0, 1.0, "a rate in [0, 1] (new vertices per iteration)")),
      make_double("methods.krusi.offset_spacing_m", UNEVEN_FIELD(methods.krusi.offset_spacing_m),
                  positive()),
      make_int("methods.krusi.offsets_per_side", UNEVEN_FIELD(methods.krusi.offsets_per_side),
               count_within(0, 20)),
      make_double("methods.krusi.offset_initial_m", UNEVEN_FIELD(methods.krusi.offset_initial_m),
                  positive()),
      make_int("methods.krusi.offset_iterations", UNEVEN_FIELD(methods.krusi.offset_iterations),
               count_within(0, 20)),
      make_double("methods.krusi.weight_curvature", UNEVEN_FIELD(methods.krusi.weight_curvature),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.krusi.weight_roughness", UNEVEN_FIELD(methods.krusi.weight_roughness),
                  at_least(0.0, "a weight >= 0")),
      make_enum<SpeedProfile>(
          "methods.krusi.speed_profile", UNEVEN_FIELD(methods.krusi.speed_profile),
          {{"none", SpeedProfile::kNone}, {"curvature_limited", SpeedProfile::kCurvatureLimited}}),
      make_double("methods.putn.voxel_m", UNEVEN_FIELD(methods.putn.voxel_m), positive()),
      make_double("methods.putn.step_size_m", UNEVEN_FIELD(methods.putn.step_size_m), positive()),
      make_double("methods.putn.h_surf_car_m", UNEVEN_FIELD(methods.putn.h_surf_car_m),
                  at_least(0.0, "a value >= 0")),
      make_double("methods.putn.neighbor_radius_m", UNEVEN_FIELD(methods.putn.neighbor_radius_m),
                  positive()),
      make_double("methods.putn.goal_bias", UNEVEN_FIELD(methods.putn.goal_bias),
                  within(0.0, 1.0, "a probability in [0, 1]")),
      make_double("methods.putn.goal_threshold_m", UNEVEN_FIELD(methods.putn.goal_threshold_m),
                  positive()),
      make_int("methods.putn.iterations_per_call", UNEVEN_FIELD(methods.putn.iterations_per_call),
               count_at_least(1)),
      make_int("methods.putn.max_calls", UNEVEN_FIELD(methods.putn.max_calls), count_at_least(1)),
      make_double("methods.putn.radius_fit_plane_m", UNEVEN_FIELD(methods.putn.radius_fit_plane_m),
                  positive()),
      make_double("methods.putn.w_fit_plane", UNEVEN_FIELD(methods.putn.w_fit_plane),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.putn.w_flatness", UNEVEN_FIELD(methods.putn.w_flatness),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.putn.w_slope", UNEVEN_FIELD(methods.putn.w_slope),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.putn.w_sparsity", UNEVEN_FIELD(methods.putn.w_sparsity),
                  at_least(0.0, "a weight >= 0")),
      make_double("methods.putn.ratio_min", UNEVEN_FIELD(methods.putn.ratio_min),
                  within(0.0, 1.0, "a share in [0, 1]")),
      make_double("methods.putn.ratio_max", UNEVEN_FIELD(methods.putn.ratio_max),
                  within(0.0, 1.0, "a share in [0, 1]")),
      make_double("methods.putn.conv_thre", UNEVEN_FIELD(methods.putn.conv_thre),
                  at_least(0.0, "a value >= 0")),
      make_int("methods.putn.gpr_max_points", UNEVEN_FIELD(methods.putn.gpr_max_points),
               count_within(1, 5000)),
      make_int("methods.putn.mpc_horizon", UNEVEN_FIELD(methods.putn.mpc_horizon),
               count_within(1, 100)),
      make_double("methods.putn.mpc_step_s", UNEVEN_FIELD(methods.putn.mpc_step_s), positive()),
      make_array<3>("methods.putn.mpc_q", UNEVEN_FIELD(methods.putn.mpc_q),
                    at_least(0.0, "weights >= 0")),
      make_array<2>("methods.putn.mpc_r", UNEVEN_FIELD(methods.putn.mpc_r),
                    at_least(0.0, "weights >= 0")),
      make_int("methods.putn.mpc_max_evaluations", UNEVEN_FIELD(methods.putn.mpc_max_evaluations),
               count_at_least(1)),
      make_double("methods.putn.mpc_replan_s", UNEVEN_FIELD(methods.putn.mpc_replan_s),
                  within(0.01, 10.0,
                         "a period in [0.01, 10] s (a multiple of the 0.01 s integration step)")),
      make_double("vehicle.wheelbase_m", UNEVEN_FIELD(vehicle.wheelbase_m), positive()),
      make_double("vehicle.max_steer_rad", UNEVEN_FIELD(vehicle.max_steer_rad),
                  ValueRange{0.0, kPi / 2, true, true, "a value in (0, pi/2)"}),
      make_double("vehicle.max_steer_rate_radps", UNEVEN_FIELD(vehicle.max_steer_rate_radps),
                  positive()),
      make_double("vehicle.steer_lag_s", UNEVEN_FIELD(vehicle.steer_lag_s),
                  at_least(0.0, "a value >= 0")),
      make_double("vehicle.height_m", UNEVEN_FIELD(vehicle.height_m), positive()),
      make_double("limits.v_max_mps", UNEVEN_FIELD(limits.v_max_mps), positive()),
      make_double("limits.a_lon_mps2", UNEVEN_FIELD(limits.a_lon_mps2), positive()),
      make_double("limits.a_lat_mps2", UNEVEN_FIELD(limits.a_lat_mps2), positive()),
      make_double("limits.c_min", UNEVEN_FIELD(limits.c_min),
                  ValueRange{0.0, 1.0, true, false, "a value in (0, 1]"}),
      make_double("limits.sigma_max", UNEVEN_FIELD(limits.sigma_max), positive()),
      make_auto_array<4>("mapping.bounds", UNEVEN_FIELD(mapping.bounds), std::nullopt),
      make_auto_array<3>("mapping.origin", UNEVEN_FIELD(mapping.origin),
                         within(-1e8, 1e8, "auto or [x, y, z] with |values| <= 1e8 [m]")),
      make_double("mapping.xy_resolution", UNEVEN_FIELD(mapping.xy_resolution), positive()),
      make_int(
          "mapping.yaw_cells", UNEVEN_FIELD(mapping.yaw_cells),
          within(4, 1024,
                 "an integer in [4, 1024] (the periodic ring has resolution 2 pi / yaw_cells)")),
      make_enum<YawLayout>(
          "mapping.yaw_layout", UNEVEN_FIELD(mapping.yaw_layout),
          {{"periodic", YawLayout::kPeriodic}, {"reference", YawLayout::kReference}}),
      make_array<3>("mapping.ellipsoid", UNEVEN_FIELD(mapping.ellipsoid),
                    above(0.0, "semi-axes > 0 [m]")),
      make_int("mapping.iterations", UNEVEN_FIELD(mapping.iterations), count_within(1, 20)),
      make_double("mapping.forward_offset_m", UNEVEN_FIELD(mapping.forward_offset_m),
                  at_least(0.0, "a value >= 0")),
      make_double("mapping.sigma_scale", UNEVEN_FIELD(mapping.sigma_scale), positive()),
      make_int("mapping.min_points", UNEVEN_FIELD(mapping.min_points), count_at_least(1)),
      make_enum<UnknownPolicy>(
          "mapping.unknown_policy", UNEVEN_FIELD(mapping.unknown_policy),
          {{"free", UnknownPolicy::kFree}, {"occupied", UnknownPolicy::kOccupied}}),
      make_enum<SurfaceChoice>("mapping.surface", UNEVEN_FIELD(mapping.surface),
                               {{"nearest", SurfaceChoice::kNearest},
                                {"lowest", SurfaceChoice::kLowest},
                                {"highest", SurfaceChoice::kHighest}}),
      make_auto_array<6>("mapping.crop_box", UNEVEN_FIELD(mapping.crop_box), std::nullopt),
      make_double("mapping.voxel_leaf_m", UNEVEN_FIELD(mapping.voxel_leaf_m),
                  at_least(0.0, "a value >= 0 (0 disables)")),
      make_code_list("mapping.las_classes", UNEVEN_FIELD(mapping.las_classes)),
      make_string("mapping.cache_dir", UNEVEN_FIELD(mapping.cache_dir)),
      make_double("mapping.cache_max_mb", UNEVEN_FIELD(mapping.cache_max_mb),
                  at_least(0.0, "a size >= 0 [MB] (0 = no cap)")),
      make_double("mapping.memory_mb", UNEVEN_FIELD(mapping.memory_mb),
                  above(0.0, "a size > 0 [MB]")),
      make_int("mapping.tile_cells", UNEVEN_FIELD(mapping.tile_cells), count_within(1, 1024)),
      make_int("mapping.tile_yaws", UNEVEN_FIELD(mapping.tile_yaws), count_within(1, 1024)),
      make_enum<FrontEndKind>("frontend.planner", UNEVEN_FIELD(frontend.planner),
                              {{"rrtstar", FrontEndKind::kRrtStar},
                               {"informed_rrtstar", FrontEndKind::kInformedRrtStar},
                               {"bitstar", FrontEndKind::kBitStar},
                               {"hybrid_astar", FrontEndKind::kHybridAStar}}),
      make_enum<OccupancyRule>(
          "frontend.occupancy", UNEVEN_FIELD(frontend.occupancy),
          {{"yaw_aware", OccupancyRule::kYawAware}, {"any_yaw", OccupancyRule::kAnyYaw}}),
      make_enum<StateSpaceKind>(
          "frontend.state_space", UNEVEN_FIELD(frontend.state_space),
          {{"dubins", StateSpaceKind::kDubins}, {"reeds_shepp", StateSpaceKind::kReedsShepp}}),
      make_double(
          "frontend.reverse_penalty", UNEVEN_FIELD(frontend.reverse_penalty),
          within(1.0, 100.0,
                 "a factor in [1, 100] (reverse driving may cost more than forward, not less)")),
      make_bool("frontend.require_standstill", UNEVEN_FIELD(frontend.require_standstill)),
      make_seed("frontend.seed", UNEVEN_FIELD(frontend.seed)),
      make_int("frontend.max_iterations", UNEVEN_FIELD(frontend.max_iterations), count_at_least(1)),
      make_double("frontend.iterations_per_m", UNEVEN_FIELD(frontend.iterations_per_m),
                  within(0.0, 1e6, "a value in [0, 1e6] [1/m]")),
      make_double("frontend.sampling_margin_m", UNEVEN_FIELD(frontend.sampling_margin_m),
                  at_least(0.0, "a value >= 0 [m]")),
      make_int("frontend.refine_iterations", UNEVEN_FIELD(frontend.refine_iterations),
               count_at_least(0)),
      make_double("frontend.time_limit_s", UNEVEN_FIELD(frontend.time_limit_s), positive()),
      make_double("frontend.range_m", UNEVEN_FIELD(frontend.range_m), positive()),
      make_double("frontend.goal_bias", UNEVEN_FIELD(frontend.goal_bias),
                  within(0.0, 1.0, "a probability in [0, 1]")),
      make_double("frontend.endpoint_bias", UNEVEN_FIELD(frontend.endpoint_bias),
                  within(0.0, 1.0, "a probability in [0, 1]")),
      make_double("frontend.guide_bias", UNEVEN_FIELD(frontend.guide_bias),
                  within(0.0, 1.0, "a probability in [0, 1]")),
      make_double("frontend.guide_min_distance_m", UNEVEN_FIELD(frontend.guide_min_distance_m),
                  at_least(0.0, "a distance >= 0")),
      make_double("frontend.guide_step_m", UNEVEN_FIELD(frontend.guide_step_m), positive()),
      make_double("frontend.guide_width_m", UNEVEN_FIELD(frontend.guide_width_m), positive()),
      make_double("frontend.guide_after", UNEVEN_FIELD(frontend.guide_after),
                  within(0.0, 1.0, "a share of the iteration budget in [0, 1]")),
      make_bool("frontend.guide_chain", UNEVEN_FIELD(frontend.guide_chain)),
      make_bool("frontend.direct_curve", UNEVEN_FIELD(frontend.direct_curve)),
      make_double("frontend.rewire_factor", UNEVEN_FIELD(frontend.rewire_factor),
                  ValueRange{0.0, 10.0, true, false, "a value in (0, 10]"}),
      make_double(
          "frontend.check_step_cells", UNEVEN_FIELD(frontend.check_step_cells),
          ValueRange{0.0, 1.0, true, false, "a value in (0, 1] (at most one grid cell per check)"}),
      make_double(
          "frontend.turning_radius_factor", UNEVEN_FIELD(frontend.turning_radius_factor),
          within(1.0, 5.0,
                 "a factor in [1, 5] (the front end may not turn tighter than the vehicle)")),
      make_bool("frontend.simplify", UNEVEN_FIELD(frontend.simplify)),
      make_int("frontend.hybrid_heading_bins", UNEVEN_FIELD(frontend.hybrid_heading_bins),
               count_within(8, 1024)),
      make_double("frontend.hybrid_cell_m", UNEVEN_FIELD(frontend.hybrid_cell_m), positive()),
      make_double("frontend.hybrid_step_m", UNEVEN_FIELD(frontend.hybrid_step_m), positive()),
      make_int("frontend.hybrid_steer_samples", UNEVEN_FIELD(frontend.hybrid_steer_samples),
               within(3, 31, "an odd integer in [3, 31] (straight ahead is always one of them)")),
      make_double("frontend.hybrid_shot_distance_m", UNEVEN_FIELD(frontend.hybrid_shot_distance_m),
                  at_least(0.0, "a value >= 0")),
      make_int("frontend.hybrid_max_expansions", UNEVEN_FIELD(frontend.hybrid_max_expansions),
               count_at_least(1)),
      make_double("frontend.hybrid_steer_weight", UNEVEN_FIELD(frontend.hybrid_steer_weight),
                  at_least(0.0, "a value >= 0")),
      make_double("frontend.hybrid_sigma_weight", UNEVEN_FIELD(frontend.hybrid_sigma_weight),
                  at_least(0.0, "a value >= 0")),
      make_double("backend.piece_length_m", UNEVEN_FIELD(backend.piece_length_m), positive()),
      make_int("backend.yaw_pieces_per_piece", UNEVEN_FIELD(backend.yaw_pieces_per_piece),
               count_within(1, 8)),
      make_double("backend.mean_speed_mps", UNEVEN_FIELD(backend.mean_speed_mps), positive()),
      make_double("backend.time_factor", UNEVEN_FIELD(backend.time_factor), positive()),
      make_double("backend.boundary_speed_mps", UNEVEN_FIELD(backend.boundary_speed_mps),
                  at_least(0.0, "a value in [0, limits.v_max_mps]")),
      make_enum<BackendDriver>("backend.driver", UNEVEN_FIELD(backend.driver),
                               {{"phr", BackendDriver::kPhr}, {"auglag", BackendDriver::kAuglag}}),
      make_enum<TerrainModel>("backend.terrain_model", UNEVEN_FIELD(backend.terrain_model),
                              {{"full", TerrainModel::kFull}, {"flat", TerrainModel::kFlat}}),
      make_enum<RoughnessCost>(
          "backend.roughness_cost", UNEVEN_FIELD(backend.roughness_cost),
          {{"sigma", RoughnessCost::kSigma}, {"sigma_squared", RoughnessCost::kSigmaSquared}}),
      make_int("backend.samples_per_piece", UNEVEN_FIELD(backend.samples_per_piece),
               count_within(2, 128)),
      make_double("backend.weight_jerk", UNEVEN_FIELD(backend.weight_jerk),
                  at_least(0.0, "a weight >= 0")),
      make_double("backend.weight_roughness", UNEVEN_FIELD(backend.weight_roughness),
                  at_least(0.0, "a weight >= 0")),
      make_double("backend.weight_time", UNEVEN_FIELD(backend.weight_time),
                  at_least(0.0, "a weight >= 0")),
      make_double("backend.curvature_delta", UNEVEN_FIELD(backend.curvature_delta), positive()),
      make_double("backend.constraint_tolerance", UNEVEN_FIELD(backend.constraint_tolerance),
                  positive()),
      make_double("backend.phr_rho_init", UNEVEN_FIELD(backend.phr_rho_init), positive()),
      make_double("backend.phr_rho_growth", UNEVEN_FIELD(backend.phr_rho_growth),
                  at_least(1.0, "a factor >= 1")),
      make_double("backend.phr_rho_max", UNEVEN_FIELD(backend.phr_rho_max), positive()),
      make_int("backend.max_outer_iterations", UNEVEN_FIELD(backend.max_outer_iterations),
               count_at_least(1)),
      make_int("backend.inner_max_evaluations", UNEVEN_FIELD(backend.inner_max_evaluations),
               count_at_least(1)),
      make_int("backend.lbfgs_memory", UNEVEN_FIELD(backend.lbfgs_memory), count_within(1, 1024)),
      make_double("backend.inner_ftol_rel", UNEVEN_FIELD(backend.inner_ftol_rel), positive()),
      make_int("backend.auglag_max_evaluations", UNEVEN_FIELD(backend.auglag_max_evaluations),
               count_at_least(1)),
      make_int("backend.dense_refinements", UNEVEN_FIELD(backend.dense_refinements),
               count_within(0, 3)),
      make_int("backend.stall_refinements", UNEVEN_FIELD(backend.stall_refinements),
               count_within(0, 3)),
      make_double("backend.time_limit_s", UNEVEN_FIELD(backend.time_limit_s), positive()),
      make_double("tracking.sim_dt_s", UNEVEN_FIELD(tracking.sim_dt_s), positive()),
      make_int("tracking.sim_substeps", UNEVEN_FIELD(tracking.sim_substeps), count_within(1, 100)),
      make_double("tracking.mpc_dt_s", UNEVEN_FIELD(tracking.mpc_dt_s), positive()),
      make_int("tracking.mpc_horizon", UNEVEN_FIELD(tracking.mpc_horizon), count_within(1, 200)),
      make_array<3>("tracking.mpc_q", UNEVEN_FIELD(tracking.mpc_q), at_least(0.0, "weights >= 0")),
      make_array<2>("tracking.mpc_r", UNEVEN_FIELD(tracking.mpc_r), above(0.0, "weights > 0")),
      make_array<2>("tracking.mpc_rd", UNEVEN_FIELD(tracking.mpc_rd),
                    at_least(0.0, "weights >= 0")),
      make_double("tracking.mpc_v_max_mps", UNEVEN_FIELD(tracking.mpc_v_max_mps), positive()),
      make_double("tracking.mpc_dv_max_mps", UNEVEN_FIELD(tracking.mpc_dv_max_mps), positive()),
      make_double("tracking.mpc_dsteer_max_rad", UNEVEN_FIELD(tracking.mpc_dsteer_max_rad),
                  positive()),
      make_enum<MpcSolver>("tracking.mpc_solver", UNEVEN_FIELD(tracking.mpc_solver),
                           {{"active_set", MpcSolver::kActiveSet},
                            {"admm", MpcSolver::kAdmm},
                            {"slsqp", MpcSolver::kSlsqp}}),
      make_int("tracking.mpc_max_iterations", UNEVEN_FIELD(tracking.mpc_max_iterations),
               count_at_least(1)),
      make_int("tracking.mpc_max_evaluations", UNEVEN_FIELD(tracking.mpc_max_evaluations),
               count_at_least(1)),
      make_double("tracking.speed_gain_per_s", UNEVEN_FIELD(tracking.speed_gain_per_s), positive()),
      make_double("tracking.settle_s", UNEVEN_FIELD(tracking.settle_s),
                  at_least(0.0, "a value >= 0")),
      make_double("tracking.divergence_m", UNEVEN_FIELD(tracking.divergence_m), positive()),
      make_double("tracking.noise_position_m", UNEVEN_FIELD(tracking.noise_position_m),
                  at_least(0.0, "a standard deviation >= 0")),
      make_double("tracking.noise_yaw_rad", UNEVEN_FIELD(tracking.noise_yaw_rad),
                  at_least(0.0, "a standard deviation >= 0")),
      make_double("tracking.noise_speed_mps", UNEVEN_FIELD(tracking.noise_speed_mps),
                  at_least(0.0, "a standard deviation >= 0")),
      make_double("tracking.noise_steer_rad", UNEVEN_FIELD(tracking.noise_steer_rad),
                  at_least(0.0, "a standard deviation >= 0")),
      make_seed("tracking.seed", UNEVEN_FIELD(tracking.seed)),
      make_enum<PlantKind>("tracking.plant", UNEVEN_FIELD(tracking.plant),
                           {{"kinematic", PlantKind::kKinematic}, {"bullet", PlantKind::kBullet}}),
      make_enum<TrackingProtocol>(
          "tracking.protocol", UNEVEN_FIELD(tracking.protocol),
          {{"ours", TrackingProtocol::kOurs}, {"authors", TrackingProtocol::kAuthors}}),
      make_double("tracking.physics_hz", UNEVEN_FIELD(tracking.physics_hz), positive()),
      make_double("tracking.friction_mu", UNEVEN_FIELD(tracking.friction_mu), positive()),
      make_double("tracking.drive_force_max_n", UNEVEN_FIELD(tracking.drive_force_max_n),
                  positive()),
      make_double("tracking.latency_s", UNEVEN_FIELD(tracking.latency_s),
                  within(0.0, 1.0, "a value in [0, 1] s")),
      make_double("tracking.mass_kg", UNEVEN_FIELD(tracking.mass_kg), positive()),
      make_double("tracking.track_m", UNEVEN_FIELD(tracking.track_m), positive()),
      make_double("tracking.wheel_radius_m", UNEVEN_FIELD(tracking.wheel_radius_m), positive()),
      make_double("tracking.suspension_stiffness_npm",
                  UNEVEN_FIELD(tracking.suspension_stiffness_npm), positive()),
      make_double("tracking.suspension_damping_ratio",
                  UNEVEN_FIELD(tracking.suspension_damping_ratio),
                  within(0.0, 10.0, "a value in [0, 10]")),
      make_int("bench.jobs", UNEVEN_FIELD(bench.jobs),
               at_least(0, "an integer >= 0 (0 = all cores)")),
      make_double("bench.pair_timeout_s", UNEVEN_FIELD(bench.pair_timeout_s), positive()),
  };
  return kParams;
}

#undef UNEVEN_FIELD

}  // namespace uneven::config::detail
