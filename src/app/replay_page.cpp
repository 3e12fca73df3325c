#include "deckland/app/replay_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "deckland/app/yaml_config.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/sim/world.hpp"
#include "deckland/uav/uav_params.hpp"
#include "deckland/usv/usv_params.hpp"

namespace deckland::app {
namespace {

constexpr double kNaNd = std::numeric_limits<double>::quiet_NaN();

/// Rounds for the page (the trace has 6 significant digits; this keeps the page small).
double round_to(double v, double step) {
  return std::isfinite(v) ? std::round(v / step) * step : v;
}

/// A finite number or null (JSON has no NaN).
nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

std::vector<std::string_view> split_csv_line(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(line.substr(start));
      break;
    }
    out.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

double parse_double(std::string_view s) {
  if (s == "nan" || s == "NaN" || s.empty()) return std::numeric_limits<double>::quiet_NaN();
  try {
    std::size_t used = 0;
    const double v = std::stod(std::string(s), &used);
    return used == s.size() ? v : std::numeric_limits<double>::quiet_NaN();
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

/// plan.csv: blocks of mpc::kHorizon rows (k = 0..kHorizon-1) with one t_plan_s.
struct PlanTable {
  std::vector<double> t;    ///< plan times kept
  std::vector<double> xyz;  ///< kHorizon x 3 per plan kept
};

PlanTable read_plan_csv(const std::string& text, const std::string& source, double min_dt) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(fmt::format("{}: empty file", source));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::string expected = "t_plan_s,k,x_m,y_m,z_m,yaw_deg";
  if (line != expected) {
    throw ConfigError(fmt::format("{}:1: expected the header {}, got {}", source, expected, line));
  }
  PlanTable out;
  int lineno = 1, k_next = 0;
  double t_block = kNaNd, t_last_kept = -std::numeric_limits<double>::infinity();
  bool keep_block = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string_view> f = split_csv_line(line);
    const double t = f.size() == 6 ? parse_double(f[0]) : kNaNd;
    const double k = f.size() == 6 ? parse_double(f[1]) : kNaNd;
    if (f.size() != 6 || !std::isfinite(t) || k != static_cast<double>(k_next) ||
        (k_next > 0 && t != t_block) || (k_next == 0 && !(t > t_block || std::isnan(t_block)))) {
      throw ConfigError(fmt::format(
          "{}:{}: expected row k = {} of a plan ({} rows of t_plan_s,k,x_m,y_m,z_m,yaw_deg per "
          "plan, plans in time order), got '{}'",
          source, lineno, k_next, mpc::kHorizon, line));
    }
    if (k_next == 0) {
      t_block = t;
      keep_block = t - t_last_kept >= min_dt;
      if (keep_block) {
        t_last_kept = t;
        out.t.push_back(t);
      }
    }
    if (keep_block) {
      for (std::size_t c = 2; c < 5; ++c) out.xyz.push_back(round_to(parse_double(f[c]), 1e-3));
    }
    k_next = (k_next + 1) % mpc::kHorizon;
  }
  if (k_next != 0) {
    throw ConfigError(fmt::format("{}:{}: the last plan has {} of {} rows", source, lineno, k_next,
                                  mpc::kHorizon));
  }
  return out;
}

}  // namespace

RunSea run_sea(const nlohmann::json& run, const std::string& source) {
  if (!run.contains("waves") || !run["waves"].is_object()) {
    throw ConfigError(fmt::format(
        "{}: waves: expected the run's wave components (written by deckland simulate since "
        "the waves key was added); this run.json has none: run deckland simulate again",
        source));
  }
  const nlohmann::json& w = run["waves"];
  auto number = [&](const nlohmann::json& obj, const char* key, const std::string& where) {
    if (!obj.contains(key) || !obj[key].is_number()) {
      throw ConfigError(fmt::format("{}: {}.{}: expected a number, got {}", source, where, key,
                                    obj.contains(key) ? obj[key].dump() : "nothing"));
    }
    return obj[key].get<double>();
  };
  RunSea out;
  out.ramp_s = number(w, "ramp_s", "waves");
  // run.json files written before the ramp could start in the history have no key.
  out.ramp_start_s = w.contains("ramp_start_s") ? number(w, "ramp_start_s", "waves") : 0.0;
  if (!w.contains("components") || !w["components"].is_array()) {
    throw ConfigError(fmt::format("{}: waves.components: expected an array", source));
  }
  for (std::size_t i = 0; i < w["components"].size(); ++i) {
    const nlohmann::json& c = w["components"][i];
    const std::string where = fmt::format("waves.components[{}]", i);
    if (!c.is_object()) throw ConfigError(fmt::format("{}: {}: expected an object", source, where));
    sea::WaveComponent k;
    k.amplitude_m = number(c, "amplitude_m", where);
    k.omega_radps = number(c, "omega_radps", where);
    k.wavenumber_radpm = number(c, "wavenumber_radpm", where);
    k.steepness = number(c, "steepness", where);
    k.phase_rad = number(c, "phase_rad", where);
    const nlohmann::json& d = c.contains("direction") ? c["direction"] : nlohmann::json();
    if (!d.is_array() || d.size() != 2 || !d[0].is_number() || !d[1].is_number()) {
      throw ConfigError(
          fmt::format("{}: {}.direction: expected [x, y], got {}", source, where, d.dump()));
    }
    k.direction = Eigen::Vector2d(d[0].get<double>(), d[1].get<double>());
    out.components.push_back(k);
  }
  return out;
}

nlohmann::json replay_data(const nlohmann::json& run, const std::string& run_source,
                           const std::string& trace_csv, const std::string& trace_source,
                           const std::string& plan_csv, const std::string& plan_source,
                           double max_rate_hz) {
  if (run.value("schema", "") != "deckland.run.v1") {
    throw ConfigError(fmt::format("{}: schema: expected deckland.run.v1, got {}", run_source,
                                  run.contains("schema") ? run["schema"].dump() : "nothing"));
  }
  if (!(max_rate_hz > 0.0)) throw std::invalid_argument("replay_data: max_rate_hz must be > 0");

  // --- the trace
  std::size_t pos = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= trace_csv.size()) return false;
    std::size_t end = trace_csv.find('\n', pos);
    if (end == std::string::npos) end = trace_csv.size();
    line = std::string_view(trace_csv).substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    return true;
  };
  std::string_view header_line;
  if (!next_line(header_line)) throw ConfigError(fmt::format("{}: empty file", trace_source));
  const std::vector<std::string_view> header = split_csv_line(header_line);
  std::map<std::string, std::size_t, std::less<>> col;
  for (std::size_t i = 0; i < header.size(); ++i) col.emplace(std::string(header[i]), i);
  const std::vector<std::string> pose_cols = {"x_m",      "y_m",       "z_m",
                                              "roll_deg", "pitch_deg", "yaw_deg"};
  std::vector<std::string> required = {"t_s",   "ref_x_m", "ref_y_m",        "ref_z_m",
                                       "state", "phase",   "feet_in_contact"};
  for (const char* who : {"uav", "deck"}) {
    for (const std::string& c : pose_cols) required.push_back(fmt::format("{}_{}", who, c));
  }
  std::string missing;
  for (const std::string& c : required) {
    if (!col.contains(c)) missing += (missing.empty() ? "" : ", ") + c;
  }
  if (!missing.empty()) {
    throw ConfigError(fmt::format("{}:1: missing columns: {}", trace_source, missing));
  }

  const double t_contact =
      run.contains("first_contact_time_s") && run["first_contact_time_s"].is_number()
          ? run["first_contact_time_s"].get<double>()
          : std::numeric_limits<double>::quiet_NaN();
  std::vector<double> t, uav, deck, ref;
  std::vector<int> state_idx, phase_idx, feet;
  std::vector<std::string> states, phases;
  auto index_of = [](std::vector<std::string>& names, std::string_view name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return static_cast<int>(it - names.begin());
    names.emplace_back(name);
    return static_cast<int>(names.size() - 1);
  };
  const double min_dt = 1.0 / max_rate_hz - 1e-9;
  double t_last_kept = -std::numeric_limits<double>::infinity();
  double t_prev = -std::numeric_limits<double>::infinity();
  bool contact_row_kept = !std::isfinite(t_contact);
  std::string_view line;
  int lineno = 1;
  std::vector<std::string_view> last_fields;
  auto keep = [&](const std::vector<std::string_view>& f) {
    auto get = [&](const std::string& name) { return parse_double(f[col.at(name)]); };
    t.push_back(round_to(get("t_s"), 1e-3));
    for (const char* who : {"uav", "deck"}) {
      std::vector<double>& dst = std::string_view(who) == "uav" ? uav : deck;
      for (std::size_t k = 0; k < pose_cols.size(); ++k) {
        dst.push_back(round_to(get(fmt::format("{}_{}", who, pose_cols[k])), k < 3 ? 1e-3 : 1e-2));
      }
    }
    for (const char* c : {"ref_x_m", "ref_y_m", "ref_z_m"}) ref.push_back(round_to(get(c), 1e-3));
    state_idx.push_back(index_of(states, f[col.at("state")]));
    phase_idx.push_back(index_of(phases, f[col.at("phase")]));
    const double fc = get("feet_in_contact");
    feet.push_back(std::isfinite(fc) ? static_cast<int>(fc) : 0);
  };
  while (next_line(line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<std::string_view> f = split_csv_line(line);
    if (f.size() != header.size()) {
      throw ConfigError(fmt::format("{}:{}: expected {} fields, got {}", trace_source, lineno,
                                    header.size(), f.size()));
    }
    const double ti = parse_double(f[col.at("t_s")]);
    if (!std::isfinite(ti) || ti <= t_prev) {
      throw ConfigError(fmt::format("{}:{}: t_s: expected a time after {}, got {}", trace_source,
                                    lineno, t_prev, f[col.at("t_s")]));
    }
    t_prev = ti;
    const bool is_contact_row = !contact_row_kept && ti >= t_contact;
    const bool on_grid = ti - t_last_kept >= min_dt;
    if (on_grid || is_contact_row) {
      keep(f);
      if (on_grid) t_last_kept = ti;  // the contact row does not shift the grid
      if (is_contact_row) contact_row_kept = true;
      last_fields.clear();
    } else {
      last_fields = std::move(f);
    }
  }
  if (!last_fields.empty()) keep(last_fields);  // always end at the trace's last row
  if (t.size() < 2) throw ConfigError(fmt::format("{}: fewer than two rows", trace_source));

  auto num_array = [](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(num(x));
    return a;
  };
  nlohmann::json trace = {
      {"t", num_array(t)},     {"uav", num_array(uav)}, {"deck", num_array(deck)},
      {"ref", num_array(ref)}, {"state", state_idx},    {"phase", phase_idx},
      {"states", states},      {"phases", phases},      {"feet", feet}};

  // --- the planned horizons (plan.csv): kept at most max_rate_hz plans per second
  const PlanTable plans = read_plan_csv(plan_csv, plan_source, min_dt);

  // --- the sea: run.json's own components (the world's)
  const RunSea rs = run_sea(run, run_source);
  nlohmann::json components = nlohmann::json::array();
  for (const sea::WaveComponent& c : rs.components) {
    components.push_back({{"amplitude_m", c.amplitude_m},
                          {"omega_radps", c.omega_radps},
                          {"wavenumber_radpm", c.wavenumber_radpm},
                          {"direction", {c.direction.x(), c.direction.y()}},
                          {"steepness", c.steepness},
                          {"phase_rad", c.phase_rad}});
  }
  nlohmann::json sea_json = {{"ramp_s", rs.ramp_s},
                             {"ramp_start_s", rs.ramp_start_s},
                             {"components", components},
                             {"source", "run.json waves (the components the world used)"}};

  // --- geometry (module defaults; the pad size is the run's own)
  const usv::UsvParams usv_defaults{};
  const nlohmann::json crit = run.value("success_criteria", nlohmann::json::object());
  const nlohmann::json boat = {
      {"pad_length_m", crit.value("pad_length_m", usv_defaults.pad.length_m)},
      {"pad_width_m", crit.value("pad_width_m", usv_defaults.pad.width_m)},
      {"pad_above_cog_m", usv_defaults.pad.position_b.z()},
      {"pad_x_b_m", usv_defaults.pad.position_b.x()},
      {"pontoon_length_m", usv_defaults.pontoon.length_m},
      {"pontoon_radius_m", usv_defaults.pontoon.radius_m},
      {"pontoon_y_m", usv_defaults.pontoon.y_m},
      {"pontoon_z_b_m", usv_defaults.pontoon.z_m}};
  const uav::UavParams uav_defaults{};
  const nlohmann::json uav_geom = {{"arm_length_m", uav_defaults.arm_length_m},
                                   {"body_height_m", uav_defaults.body_height_m},
                                   {"landing_gear_height_m", uav_defaults.landing_gear_height_m},
                                   {"foot_half_span_m", uav_defaults.foot_half_span_m}};

  const nlohmann::json horizon = {
      {"kind", "plan"},
      {"steps", mpc::kHorizon},
      {"step_s", mpc::kStepS},
      {"plans", plans.t.size()},
      {"t", num_array(plans.t)},
      {"xyz", num_array(plans.xyz)},
      {"label", fmt::format("the MPC's planned horizon ({} x {:.1f} s) of the last planner cycle "
                            "(plan.csv)",
                            mpc::kHorizon, mpc::kStepS)}};

  nlohmann::json run_meta = nlohmann::json::object();
  for (const char* key : {"scenario_name", "description", "seed", "outcome", "success", "touchdown",
                          "first_contact_time_s", "first_contact_surface",
                          "touchdown_detected_time_s", "landed_time_s", "end_time_s", "metrics",
                          "success_criteria", "events", "planner_solve_time_s", "final_state"}) {
    if (run.contains(key)) run_meta[key] = run[key];
  }
  return {{"schema", "deckland.replay.v1"},
          {"run", run_meta},
          {"sea", sea_json},
          {"boat", boat},
          {"uav", uav_geom},
          {"horizon", horizon},
          {"trace", trace}};
}

std::string script_safe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  auto starts_with_ci = [&](std::size_t i, std::string_view word) {
    if (i + word.size() > text.size()) return false;
    for (std::size_t k = 0; k < word.size(); ++k) {
      const char c = text[i + k];
      const char lower = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
      if (lower != word[k]) return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    out.push_back(text[i]);
    if (text[i] == '<' && (starts_with_ci(i, "</script") || starts_with_ci(i, "<!--"))) {
      out.push_back('\\');
    }
  }
  return out;
}

std::string json_script_safe(const nlohmann::json& data) {
  const std::string text = data.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";  // '<' only occurs inside JSON strings
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string build_replay_html(std::string_view page_template, std::string_view viewer_js,
                              std::string_view three_js, std::string_view orbit_js,
                              const nlohmann::json& data) {
  const std::string title = data["run"].value("scenario_name", std::string("run"));
  std::string safe_title;
  for (char c : title) {
    if (c == '<') {
      safe_title += "&lt;";
    } else if (c == '&') {
      safe_title += "&amp;";
    } else {
      safe_title.push_back(c);
    }
  }
  const std::vector<std::pair<std::string_view, std::string>> fills = {
      {"@TITLE@", safe_title},
      {"@THREE_JS@", script_safe(three_js)},
      {"@ORBIT_JS@", script_safe(orbit_js)},
      {"@DATA@", json_script_safe(data)},
      {"@VIEWER_JS@", script_safe(viewer_js)}};
  // Locate every placeholder in the template first, so filled text is never searched.
  std::vector<std::pair<std::size_t, std::size_t>> at;  // (position, fill index)
  for (std::size_t k = 0; k < fills.size(); ++k) {
    const std::size_t p = page_template.find(fills[k].first);
    if (p == std::string_view::npos) {
      throw std::runtime_error(fmt::format("replay template: no {}", fills[k].first));
    }
    if (page_template.find(fills[k].first, p + 1) != std::string_view::npos) {
      throw std::runtime_error(fmt::format("replay template: {} appears twice", fills[k].first));
    }
    at.emplace_back(p, k);
  }
  std::sort(at.begin(), at.end());
  std::string out;
  std::size_t size = page_template.size();
  for (const auto& f : fills) size += f.second.size();
  out.reserve(size);
  std::size_t from = 0;
  for (const auto& [p, k] : at) {
    out.append(page_template.substr(from, p - from));
    out.append(fills[k].second);
    from = p + fills[k].first.size();
  }
  out.append(page_template.substr(from));
  return out;
}

}  // namespace deckland::app
