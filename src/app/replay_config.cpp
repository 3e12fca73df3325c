/// YAML overrides of the landing replay (README "mpc-replay config").
#include <vector>

#include "deckland/app/landing_profile_keys.hpp"
#include "deckland/app/yaml_config.hpp"
#include "replay_landing.hpp"

namespace deckland::app {

namespace {
void read_weight_set(YamlMap& m, mpc::WeightSet& w) {
  std::vector<double> base, alpha, beta;
  m.numbers("base", base, 12, 0.0, 1e9);
  m.numbers("alpha", alpha, 12, 0.0, 1e9);
  m.numbers("beta", beta, 12, 0.0, 1e3);
  for (std::size_t j = 0; j < 12; ++j) {
    if (!base.empty()) w.q[j].base = base[j];
    if (!alpha.empty()) w.q[j].alpha = alpha[j];
    if (!beta.empty()) w.q[j].beta = beta[j];
  }
  m.finish();
}
}  // namespace

void load_replay_config(const std::string& path, ReplayConfig& cfg) {
  YamlMap root = YamlMap::load_file(path);
  YamlMap m = root.map("mpc");
  m.number("r_du", cfg.mpc.r_du, 1e-9, 1e6);
  m.number("du_max", cfg.mpc.du_max, 1e-6, 1.0);
  m.number("min_altitude_m", cfg.mpc.min_altitude_m, 0.0, 100.0);
  m.number("water_level_z_m", cfg.mpc.water_level_z_m, -1e3, 1e3);
  m.number("slack_weight_linear", cfg.mpc.slack_weight_linear, 1e-6, 1e12);
  m.number("slack_weight_quadratic", cfg.mpc.slack_weight_quadratic, 1e-6, 1e12);
  m.integer("max_iterations", cfg.mpc.max_iterations, 1, 100000);
  std::vector<double> p;
  m.numbers("terminal_weight", p, 12, 0.0, 1e9);
  for (int j = 0; j < static_cast<int>(p.size()); ++j) {
    cfg.mpc.terminal_weight(j) = p[static_cast<std::size_t>(j)];
  }
  m.finish();

  YamlMap l = root.map("limits");
  l.number("max_tilt_rad", cfg.mpc.bounds.max_tilt_rad, 0.01, 1.4);
  l.number("max_horizontal_speed_mps", cfg.mpc.bounds.max_horizontal_speed_mps, 0.01, 50.0);
  l.number("max_vertical_speed_mps", cfg.mpc.bounds.max_vertical_speed_mps, 0.01, 50.0);
  l.number("max_euler_rate_radps", cfg.mpc.bounds.max_euler_rate_radps, 0.01, 20.0);
  l.finish();

  YamlMap w = root.map("weights");
  YamlMap descent = w.map("descent");
  read_weight_set(descent, cfg.planner.weights.descent);
  YamlMap flare = w.map("flare");
  read_weight_set(flare, cfg.planner.weights.flare);
  w.finish();

  // The scenario's `landing:` block: the same keys and ranges (landing_profile_keys.hpp).
  YamlMap land = root.map("landing");
  visit_landing_profile(land, cfg.landing);
  land.finish();

  YamlMap plan = root.map("planner");
  plan.boolean("tilt_consistent_reference", cfg.planner.tilt_consistent_reference);
  plan.number("flare_floor_m", cfg.planner.flare_floor_m, 0.0, 10.0);
  plan.finish();
  root.finish();
}

}  // namespace deckland::app
