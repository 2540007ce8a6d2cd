#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test_support.hpp"
#include "uneven/config/loader.hpp"
#include "uneven/config/scenario.hpp"
#include "uneven/core/error.hpp"
#include "uneven/core/text.hpp"

namespace uneven::config {
namespace {

using test::TempDir;
using test::write_text;

/// Expects an InputError whose message contains every fragment.
template <typename F>
void expect_input_error(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& frag : fragments) EXPECT_NE(msg.find(frag), std::string::npos) << msg;
  }
}

TEST(Config, DefaultYamlEqualsBuiltInDefaults) {
  Config from_file;
  apply_file(from_file, test::source_dir() + "/configs/default.yaml");
  EXPECT_EQ(to_yaml(from_file), to_yaml(Config{}));
  // Every schema key is spelled out in default.yaml.
  EXPECT_EQ(from_file.sources.size(), parameter_keys().size());
}

TEST(Config, ReferenceProfileHasTheAuthorsSettings) {
  Config c;
  apply_file(c, test::source_dir() + "/configs/reference.yaml");
  validate(c);
  EXPECT_EQ(c.mapping.yaw_layout, YawLayout::kReference);
  EXPECT_EQ(c.mapping.unknown_policy, UnknownPolicy::kFree);
  EXPECT_EQ(c.mapping.min_points, 1);
  EXPECT_EQ(yaw_cell_count(c.mapping), 64);
  ASSERT_TRUE(c.mapping.crop_box);
  EXPECT_DOUBLE_EQ((*c.mapping.crop_box)[4], -0.01);
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  TempDir t;
  write_text(t.file("c.yaml"), "mapping:\n  xy_resolution: 0.1\n  xy_resolutoin: 0.1\n");
  Config c;
  expect_input_error(
      [&] { apply_file(c, t.file("c.yaml")); },
      {t.file("c.yaml") + ":3:", "unknown key 'mapping.xy_resolutoin'", "xy_resolution"});
}

TEST(Config, WrongTypeNamesFileLineAndKey) {
  TempDir t;
  write_text(t.file("c.yaml"), "limits:\n  v_max_mps: fast\n");
  Config c;
  expect_input_error([&] { apply_file(c, t.file("c.yaml")); },
                     {":2:", "limits.v_max_mps", "expected a finite number", "'fast'"});
  write_text(t.file("d.yaml"), "mapping:\n  bounds: [1, 2, 3]\n");
  expect_input_error([&] { apply_file(c, t.file("d.yaml")); },
                     {":2:", "mapping.bounds", "list of 4 numbers"});
  write_text(t.file("e.yaml"), "mapping:\n  yaw_cells: 6.5\n");
  expect_input_error([&] { apply_file(c, t.file("e.yaml")); }, {"mapping.yaw_cells", "integer"});
  write_text(t.file("f.yaml"), "mapping:\n  unknown_policy: maybe\n");
  expect_input_error([&] { apply_file(c, t.file("f.yaml")); }, {"free | occupied", "'maybe'"});
}

TEST(Config, DuplicateKeysAreRejected) {
  TempDir t;
  write_text(t.file("c.yaml"), "limits:\n  c_min: 0.8\n  c_min: 0.9\n");
  Config c;
  expect_input_error([&] { apply_file(c, t.file("c.yaml")); },
                     {":3:", "duplicate key 'limits.c_min'"});
}

TEST(Config, SyntaxErrorAndMissingFile) {
  TempDir t;
  write_text(t.file("c.yaml"), "limits: [1, 2\n");
  Config c;
  expect_input_error([&] { apply_file(c, t.file("c.yaml")); }, {t.file("c.yaml"), "invalid YAML"});
  expect_input_error([&] { apply_file(c, t.file("none.yaml")); }, {"none.yaml", "cannot open"});
}

TEST(Config, SetOverridesAndIsStrict) {
  Config c;
  apply_set(c, "mapping.xy_resolution=0.1");
  apply_set(c, "mapping.bounds=[-2, 2, -3, 3]");
  apply_set(c, "mapping.yaw_layout=reference");
  EXPECT_DOUBLE_EQ(c.mapping.xy_resolution, 0.1);
  ASSERT_TRUE(c.mapping.bounds);
  EXPECT_DOUBLE_EQ((*c.mapping.bounds)[3], 3.0);
  EXPECT_EQ(c.mapping.yaw_layout, YawLayout::kReference);
  EXPECT_EQ(c.sources.at("mapping.xy_resolution"), "--set");
  expect_input_error([&] { apply_set(c, "mapping.nope=1"); },
                     {"--set mapping.nope", "unknown key"});
  expect_input_error([&] { apply_set(c, "limits.c_min=abc"); }, {"limits.c_min", "finite number"});
  expect_input_error([&] { apply_set(c, "no_equals"); }, {"KEY=VALUE"});
}

TEST(Config, ValidationRejectsBadValues) {
  auto bad = [](const std::string& set, std::initializer_list<std::string> frags) {
    expect_input_error([&] { load_config("", {set}); }, frags);
  };
  bad("mapping.xy_resolution=-0.05", {"mapping.xy_resolution", "> 0", "--set"});
  bad("mapping.xy_resolution=0", {"mapping.xy_resolution", "> 0"});
  bad("mapping.bounds=[1, 1, 0, 2]", {"mapping.bounds", "area > 0"});
  bad("mapping.bounds=[0, 1.03, 0, 1]", {"mapping.bounds", "whole multiples"});
  bad("mapping.ellipsoid=[0.2, 0, 0.1]", {"mapping.ellipsoid", "semi-axes > 0"});
  bad("mapping.yaw_cells=2", {"mapping.yaw_cells", "[4, 1024]"});
  bad("limits.c_min=1.5", {"limits.c_min", "(0, 1]"});
  bad("mapping.min_points=0", {"mapping.min_points"});
  bad("tracking.physics_hz=250", {"tracking.physics_hz", "whole multiple", "100 Hz"});
  bad("tracking.plant=gazebo", {"tracking.plant", "kinematic", "bullet"});
  bad("tracking.friction_mu=0", {"tracking.friction_mu", "> 0"});
  bad("tracking.latency_s=-0.01", {"tracking.latency_s", "[0, 1]"});
  EXPECT_NO_THROW(load_config("", {"tracking.plant=bullet", "tracking.physics_hz=500"}));
  EXPECT_NO_THROW(load_config("", {}));
}

/// `value` as the key's YAML: the number itself, or a list holding it first (the other elements
/// keep their default) for list keys.
std::string override_of(const Config& c, const std::string& key, double value) {
  const std::string text = value_text(c, key);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);  // exact: an open end must stay the end
  const std::string v = buf;
  // mapping.origin is the one ranged key whose default is `auto`: three numbers.
  if (text == "auto") return key + "=[" + v + ", " + v + ", " + v + "]";
  if (text[0] != '[') return key + "=" + v;
  return key + "=[" + v + text.substr(text.find_first_of(",]"));
}

TEST(Config, EverySchemaRangeRejectsTheValuesJustOutsideIt) {
  // The schema's ranges are what validate enforces: each end of each range, stepped over by
  // one, is an error naming the key and what the range expects; a closed end itself passes.
  int ranged = 0;
  for (const auto& key : parameter_keys()) {
    const auto range = parameter_range(key);
    if (!range) continue;
    ++ranged;
    ASSERT_FALSE(range->expected.empty()) << key;
    for (const bool low_end : {true, false}) {
      const double end = low_end ? range->lo : range->hi;
      if (!std::isfinite(end)) continue;
      const bool open = low_end ? range->lo_open : range->hi_open;
      const double step = std::max(1.0, std::round(std::abs(end) * 1e-3));  // whole: int keys
      const double outside = open ? end : (low_end ? end - step : end + step);
      Config c;
      apply_set(c, override_of(c, key, outside));
      expect_input_error([&] { check_ranges(c); }, {"--set: " + key, range->expected});
      if (!open) {
        Config inside;
        apply_set(inside, override_of(inside, key, end));
        EXPECT_NO_THROW(check_ranges(inside)) << key << " = " << end;
      }
    }
  }
  EXPECT_GT(ranged, 80);
  EXPECT_NO_THROW(check_ranges(Config{}));
}

TEST(Config, EveryNumericKeyDeclaresItsRange) {
  // A new numeric key without a range would go unchecked: only the seeds (any integer >= 0,
  // checked as they are read) have none.
  std::vector<std::string> unranged;
  const Config c;
  for (const auto& key : parameter_keys()) {
    const std::string text = value_text(c, key);
    const bool numeric = parse_double(text) || (text[0] == '[' && text != "[]");
    if (numeric && !parameter_range(key)) unranged.push_back(key);
  }
  EXPECT_EQ(unranged, (std::vector<std::string>{"frontend.seed", "tracking.seed"}));
}

TEST(Config, ValidationRelatesKeysBeyondTheirRanges) {
  auto bad = [](std::initializer_list<std::string> sets, std::initializer_list<std::string> frags) {
    expect_input_error([&] { load_config("", sets); }, frags);
  };
  bad({"backend.boundary_speed_mps=2", "limits.v_max_mps=1"},
      {"backend.boundary_speed_mps", "limits.v_max_mps"});
  bad({"backend.phr_rho_init=10", "backend.phr_rho_max=5"}, {"backend.phr_rho_max", ">= backend"});
  bad({"frontend.planner=hybrid_astar", "frontend.state_space=dubins",
       "frontend.hybrid_steer_samples=4"},
      {"frontend.hybrid_steer_samples = 4", "odd"});
  bad({"mapping.crop_box=[0, 1, 0, 1, 2, 1]"}, {"mapping.crop_box", "each min < max"});
}

TEST(Scenario, ResolvesPathsAndAppliesOverridesInOrder) {
  TempDir t;
  write_text(t.file("base.yaml"), "mapping:\n  xy_resolution: 0.1\n  iterations: 3\n");
  write_text(t.file("s.yaml"),
             "name: demo\nterrain: clouds/t.pcd\nconfig: base.yaml\nmapping:\n  iterations: 4\n"
             "pairs:\n  list:\n    - {start: [0, 0, 0], goal: [1, 1, 0.5]}\n"
             "    - {start: [1, 0, 0], goal: [2, 1, 0]}\n");
  const Scenario s = load_scenario(t.file("s.yaml"), "", {"mapping.iterations=5"});
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.terrain, t.path() + "/clouds/t.pcd");
  EXPECT_DOUBLE_EQ(s.config.mapping.xy_resolution, 0.1);  // from the base
  EXPECT_EQ(s.config.mapping.iterations, 5);              // --set wins over the scenario
  ASSERT_EQ(s.pairs.list.size(), 2u);
  EXPECT_DOUBLE_EQ(s.pairs.list[0].goal.yaw, 0.5);
  EXPECT_EQ(s.pairs.list[1].id, 1);
}

TEST(Scenario, PairsFromCsvAndRandom) {
  TempDir t;
  write_text(t.file("p.csv"), "sx,sy,syaw,gx,gy,gyaw\n0,0,0,1,1,1\n-1,-1,0,2,2,0\n");
  write_text(t.file("s.yaml"), "terrain: t.pcd\npairs:\n  file: p.csv\n");
  const Scenario s = load_scenario(t.file("s.yaml"), "", {});
  ASSERT_EQ(s.pairs.list.size(), 2u);
  EXPECT_DOUBLE_EQ(s.pairs.list[1].goal.x, 2.0);
  write_text(t.file("r.yaml"),
             "terrain: t.pcd\npairs:\n  random: {count: 10, seed: 3, min_distance_m: 2}\n");
  const Scenario r = load_scenario(t.file("r.yaml"), "", {});
  EXPECT_EQ(r.pairs.kind, PairSource::Kind::kRandom);
  EXPECT_EQ(r.pairs.count, 10);
  EXPECT_EQ(r.pairs.seed, 3u);
}

TEST(Scenario, VariantNamesSurviveRunsCsv) {
  TempDir t;
  // A grid over a list-valued key: its name drops the list's commas (runs.csv's unquoted
  // fields would turn them into ';' and the summary would find no row of the variant).
  write_text(t.file("g.yaml"),
             "terrain: t.pcd\nmethod: putn\npairs:\n  random: {count: 2, seed: 1, min_distance_m: "
             "1}\ngrid:\n  methods.putn.mpc_r: [[0.2, 0.15], [0.02, 0.15]]\n");
  const Scenario g = load_scenario(t.file("g.yaml"), "", {});
  ASSERT_EQ(g.variants.size(), 2u);
  EXPECT_EQ(g.variants[0].name, "mpc_r=[0.2 0.15]");
  EXPECT_EQ(g.config.method, MethodKind::kPutn);
  EXPECT_DOUBLE_EQ(g.variants[1].config.methods.putn.mpc_r[0], 0.02);
  // A listed name with a comma is refused.
  write_text(t.file("c.yaml"),
             "terrain: t.pcd\npairs:\n  random: {count: 2, seed: 1, min_distance_m: 1}\n"
             "variants:\n  - {name: 'a,b', set: {method: wang}}\n");
  expect_input_error([&] { load_scenario(t.file("c.yaml"), "", {}); },
                     {t.file("c.yaml") + ":5:", "'a,b' holds a comma"});
}

TEST(Config, MethodKeysNestAndRoundTrip) {
  Config c;
  apply_set(c, "method=krusi");
  apply_set(c, "methods.wang.rho_time=10");
  apply_set(c, "methods.putn.mpc_q=[1, 2, 3]");
  // The resolved YAML nests methods.<name>.<key> and reads back to the same configuration.
  const std::string yaml = to_yaml(c);
  EXPECT_NE(yaml.find("method: krusi\nmethods:\n  wang:\n"), std::string::npos) << yaml;
  TempDir t;
  write_text(t.file("c.yaml"), yaml);
  Config back;
  apply_file(back, t.file("c.yaml"));
  EXPECT_EQ(to_yaml(back), yaml);
  EXPECT_EQ(back.method, MethodKind::kKrusi);
  EXPECT_DOUBLE_EQ(back.methods.wang.rho_time, 10.0);
  EXPECT_DOUBLE_EQ(back.methods.putn.mpc_q[2], 3.0);
  // A key of one method under another names that method's keys.
  expect_input_error(
      [&] { apply_set(c, "methods.krusi.rho_time=1"); },
      {"methods.krusi.rho_time: unknown key", "known keys in methods.krusi:", "tube_m"});
}

TEST(Scenario, StrictErrors) {
  TempDir t;
  write_text(t.file("a.yaml"), "terrain: t.pcd\nplanner: fast\n");
  expect_input_error([&] { load_scenario(t.file("a.yaml"), "", {}); },
                     {":2:", "unknown key 'planner'"});
  write_text(t.file("b.yaml"), "name: x\n");
  expect_input_error([&] { load_scenario(t.file("b.yaml"), "", {}); }, {"missing key 'terrain'"});
  write_text(t.file("c.yaml"), "terrain: t.pcd\npairs:\n  random: {seed: 1}\n");
  expect_input_error([&] { load_scenario(t.file("c.yaml"), "", {}); }, {"missing key 'count'"});
  write_text(t.file("d.yaml"),
             "terrain: t.pcd\npairs:\n  list:\n    - {start: [0, 0], goal: [1, 1, 0]}\n");
  expect_input_error([&] { load_scenario(t.file("d.yaml"), "", {}); },
                     {":4:", "pairs.list[0].start", "[x, y, yaw]"});
  write_text(t.file("e.yaml"), "terrain: t.pcd\nmapping:\n  voxel_leaf_m: -1\n");
  expect_input_error([&] { load_scenario(t.file("e.yaml"), "", {}); },
                     {t.file("e.yaml") + ":3:", "mapping.voxel_leaf_m"});
  const std::string two = "terrain: t.pcd\nvariants:\n  - {name: a}\n  - {name: b, baseline: ";
  write_text(t.file("f.yaml"), two + "c}\n");
  expect_input_error([&] { load_scenario(t.file("f.yaml"), "", {}); },
                     {":5:", "'b' has baseline 'c'", "another variant"});
  write_text(t.file("g.yaml"), two + "b}\n");
  expect_input_error([&] { load_scenario(t.file("g.yaml"), "", {}); }, {"'b' has baseline 'b'"});
  write_text(t.file("h.yaml"), two + "a}\n");
  const auto sc = load_scenario(t.file("h.yaml"), "", {});
  ASSERT_EQ(sc.variants.size(), 2u);
  EXPECT_EQ(sc.variants[0].baseline, "");
  EXPECT_EQ(sc.variants[1].baseline, "a");
}

TEST(PairsCsv, RejectsMissingColumnsAndBadValues) {
  expect_input_error([] { parse_pairs_csv("sx,sy,syaw,gx,gy\n1,2,3,4,5\n", "p.csv"); },
                     {"p.csv:1", "missing column 'gyaw'"});
  expect_input_error([] { parse_pairs_csv("sx,sy,syaw,gx,gy,gyaw\n1,2,x,4,5,6\n", "p.csv"); },
                     {"p.csv:2", "column 'syaw'", "'x'"});
  expect_input_error([] { parse_pairs_csv("sx,sy,syaw,gx,gy,gyaw\n1,2,nan,4,5,6\n", "p.csv"); },
                     {"p.csv:2", "finite"});
  expect_input_error([] { parse_pairs_csv("sx,sy,syaw,gx,gy,gyaw\n1,2,3\n", "p.csv"); },
                     {"p.csv:2", "expected 6 fields"});
  expect_input_error([] { parse_pairs_csv("", "p.csv"); }, {"p.csv", "empty"});
  const auto p = parse_pairs_csv("gyaw,gy,gx,pair_id,sx,sy,syaw\n1,2,3,7,4,5,6\n", "p.csv");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].id, 7);
  EXPECT_DOUBLE_EQ(p[0].goal.x, 3.0);
  EXPECT_DOUBLE_EQ(p[0].start.yaw, 6.0);
}

}  // namespace
}  // namespace uneven::config
