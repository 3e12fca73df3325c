/// Scenario YAML <-> sim::Scenario. One schema, written once (scenario_schema.hpp), walked by
/// a Reader (YAML -> structs, validated) and by a Writer (structs -> the run.json echo), so
/// the echo always has the keys, names and units of the files; then the overrides, the
/// randomisation and the module checks of load_scenario.
#include "deckland/app/scenario_loader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "deckland/sea/wave_field.hpp"
#include "scenario_schema.hpp"

namespace deckland::app {
namespace {

using schema::kBig;
using schema::kDeg;
using schema::Options;

/// Reads a YamlMap into struct fields; every method leaves the field unchanged when the key
/// is absent.
class Reader {
 public:
  explicit Reader(YamlMap m) : m_(std::move(m)) {}
  static constexpr bool kReading = true;

  Reader map(const char* key) { return Reader(m_.map(key)); }
  void finish() const { m_.finish(); }
  bool has(const char* key) const { return m_.has(key); }

  void number(const char* key, double& v, double lo, double hi) { m_.number(key, v, lo, hi); }
  void integer(const char* key, int& v, int lo, int hi) { m_.integer(key, v, lo, hi); }
  void boolean(const char* key, bool& v) { m_.boolean(key, v); }
  void text(const char* key, std::string& v) { m_.string(key, v); }
  /// A `_deg` key into a radian field; the range is in degrees.
  void degrees(const char* key, double& rad, double lo_deg, double hi_deg) {
    if (!m_.has(key)) {
      return;
    }
    double deg = 0.0;
    m_.number(key, deg, lo_deg, hi_deg);
    rad = deg * kDeg;
  }
  template <class E>
  void choice(const char* key, E& v, Options<E> options) {
    std::string s;
    m_.string(key, s);
    if (!m_.has(key)) {
      return;
    }
    std::string names;
    for (const auto& [name, value] : options) {
      if (s == name) {
        v = value;
        return;
      }
      names += names.empty() ? "" : "|";
      names += name;
    }
    throw ConfigError(fmt::format("{}: expected one of {}, got '{}'", m_.where(key), names, s));
  }
  void vec(const char* key, Eigen::Vector2d& v, double lo, double hi) { read_vec(key, v, lo, hi); }
  void vec(const char* key, Eigen::Vector3d& v, double lo, double hi) { read_vec(key, v, lo, hi); }
  /// A first-order Gauss-Markov bias {sigma_<unit>: steady-state std, tau_s}.
  void bias(const char* key, sensing::BiasParams& b, const char* sigma_key, double scale,
            double sigma_hi) {
    Reader r = map(key);
    double sigma = b.steady_state_sigma() / scale;
    double tau = b.tau_s;
    r.number(sigma_key, sigma, 0.0, sigma_hi);
    r.number("tau_s", tau, 1e-3, kBig);
    r.finish();
    if (r.has(sigma_key) || r.has("tau_s")) {
      b = sensing::BiasParams::gauss_markov(sigma * scale, tau);
    }
  }
  YamlMap& yaml() { return m_; }
  /// A list of mappings into `items` (replacing them when the key is present), each read by
  /// visit_item(Reader&, T&) and finished.
  template <class T, class F>
  void list(const char* key, std::vector<T>& items, F&& visit_item) {
    if (!m_.has(key)) return;
    items.clear();
    for (YamlMap& item : m_.list_of_maps(key)) {
      Reader r(std::move(item));
      visit_item(r, items.emplace_back());
      r.finish();
    }
  }

 private:
  template <class Vec>
  void read_vec(const char* key, Vec& v, double lo, double hi) {
    std::vector<double> xs;
    m_.numbers(key, xs, static_cast<std::size_t>(Vec::RowsAtCompileTime), lo, hi);
    for (std::size_t i = 0; i < xs.size(); ++i) v[static_cast<Eigen::Index>(i)] = xs[i];
  }
  YamlMap m_;
};

/// Writes struct fields into a JSON object with the schema's keys and units.
class Writer {
 public:
  explicit Writer(nlohmann::json& j) : j_(&j) {
    if (!j_->is_object()) *j_ = nlohmann::json::object();
  }
  static constexpr bool kReading = false;

  Writer map(const char* key) { return Writer((*j_)[key]); }
  void finish() const {}
  bool has(const char* /*key*/) const { return false; }

  void number(const char* key, double& v, double, double) { put(key, v); }
  void integer(const char* key, int& v, int, int) { (*j_)[key] = v; }
  void boolean(const char* key, bool& v) { (*j_)[key] = v; }
  void text(const char* key, std::string& v) { (*j_)[key] = v; }
  void degrees(const char* key, double& rad, double, double) { put(key, rad / kDeg); }
  template <class E>
  void choice(const char* key, E& v, Options<E> options) {
    for (const auto& [name, value] : options) {
      if (v == value) {
        (*j_)[key] = name;
        return;
      }
    }
  }
  void vec(const char* key, Eigen::Vector2d& v, double, double) { (*j_)[key] = {v.x(), v.y()}; }
  void vec(const char* key, Eigen::Vector3d& v, double, double) {
    (*j_)[key] = {v.x(), v.y(), v.z()};
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& items, F&& visit_item) {
    nlohmann::json& a = (*j_)[key];
    a = nlohmann::json::array();
    for (T& item : items) {
      nlohmann::json o = nlohmann::json::object();
      Writer w(o);
      visit_item(w, item);
      a.push_back(std::move(o));
    }
  }
  void bias(const char* key, sensing::BiasParams& b, const char* sigma_key, double scale, double) {
    nlohmann::json& o = (*j_)[key];
    o = nlohmann::json::object();
    o[sigma_key] = b.steady_state_sigma() / scale;
    if (std::isfinite(b.tau_s)) o["tau_s"] = b.tau_s;
  }

 private:
  /// Non-finite values (e.g. an infinite mean time between bursts) are left out: the echo
  /// read back keeps the default.
  void put(const char* key, double v) {
    if (std::isfinite(v)) (*j_)[key] = v;
  }
  nlohmann::json* j_;
};

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h = (h ^ c) * 0x100000001b3ULL;
  }
  return h;
}

/// The `randomize` section of a document: key -> [lo, hi].
std::vector<RandomRange> read_ranges(YamlMap& root) {
  std::vector<RandomRange> ranges;
  YamlMap r = root.map("randomize");
  if (!r.node().IsMap()) return ranges;
  std::vector<std::string> keys;
  for (const auto& kv : r.node()) keys.push_back(kv.first.as<std::string>());
  for (const std::string& key : keys) {
    std::vector<double> lohi;
    r.numbers(key, lohi, 2, -1e9, 1e9);
    if (lohi[0] > lohi[1]) {
      throw ConfigError(fmt::format("{}: expected [lo, hi] with lo <= hi, got [{}, {}]",
                                    r.where(key), lohi[0], lohi[1]));
    }
    const std::string where = r.where(key);
    ranges.push_back({key, lohi[0], lohi[1], where.substr(0, where.rfind(": "))});
  }
  r.finish();
  return ranges;
}

/// Checks the module parameters the world would reject, naming the file.
void validate_modules(const sim::Scenario& s, const std::string& file) {
  try {
    s.validate();
    const sea::WaveField field(s.waves);
    s.usv.validate();
    s.boat.autopilot.validate();
    s.mission.validate(s.landing);
    s.touchdown.validate();
    s.feasibility.validate();
    s.planner.validate();
    s.mpc.validate();
    s.uav.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: invalid scenario: {}", file, e.what()));
  }
}

}  // namespace

double random_unit(std::uint64_t seed, const std::string& key) {
  const std::uint64_t h = splitmix64(splitmix64(seed) ^ fnv1a(key));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

ScenarioSource ScenarioSource::from_file(const std::string& path) {
  // An ifstream opens a directory and reads it as empty: that would fly the defaults.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(fmt::format("{}: expected a scenario file, got a directory", path));
  }
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(fmt::format("{}: cannot open the file", path));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  ScenarioSource src;
  src.path = path;
  src.text = ss.str();
  return src;
}

LoadedScenario load_scenario(const ScenarioSource& source,
                             const std::optional<std::uint64_t>& seed) {
  YamlMap root = YamlMap::load_string(source.text, source.path);
  for (const Override& o : source.overrides) {
    root.apply_override(o.assignment, o.origin);
  }
  LoadedScenario out;
  root.seed("seed", out.file_seed);
  out.seed = seed.value_or(out.file_seed);

  // Randomisation: the file's ranges, replaced or extended by the extra ones.
  std::vector<RandomRange> ranges = read_ranges(root);
  for (const RandomRange& extra : source.extra_ranges) {
    bool replaced = false;
    for (RandomRange& r : ranges) {
      if (r.key == extra.key) {
        r = extra;
        replaced = true;
      }
    }
    if (!replaced) ranges.push_back(extra);
  }
  for (const RandomRange& r : ranges) {
    const double u = source.fixed_unit.value_or(random_unit(out.seed, r.key));
    const double value = r.lo + u * (r.hi - r.lo);
    root.apply_override(fmt::format("{}={:.17g}", r.key, value),
                        fmt::format("{}: randomize {}", r.origin, r.key));
    out.randomized.emplace_back(r.key, value);
  }

  sim::Scenario& s = out.scenario;
  {
    // The default name is the file's stem.
    std::string stem = source.path.substr(source.path.find_last_of('/') + 1);
    s.name = stem.substr(0, stem.rfind(".yaml"));
  }
  Reader reader(root);
  schema::visit_scenario(reader, s, out.description);
  root.finish();

  s.planner.faa = s.method == sim::Method::kMpcFaa;
  validate_modules(s, source.path);
  return out;
}

LoadedScenario load_scenario_file(const std::string& path, const std::vector<std::string>& set,
                                  const std::optional<std::uint64_t>& seed) {
  ScenarioSource src = ScenarioSource::from_file(path);
  for (const std::string& a : set) {
    src.overrides.push_back({a, ""});
  }
  return load_scenario(src, seed);
}

nlohmann::json scenario_to_json(const sim::Scenario& scenario) {
  sim::Scenario s = scenario;  // the visitor takes mutable references
  nlohmann::json j = nlohmann::json::object();
  Writer w(j);
  std::string description;
  schema::visit_scenario(w, s, description);
  j.erase("description");
  return j;
}

nlohmann::json success_criteria_json(const sim::Scenario& s) {
  const sim::SuccessCriteria& c = s.success;
  return {{"rule",
           "first contact on the pad (not the water or the hull) with the UAV centre inside the "
           "pad rectangle shrunk by pad_margin_m, vertical impact <= max_vertical_impact_mps, "
           "|roll error| <= max_roll_error_deg, |pitch error| <= max_pitch_error_deg, within "
           "time_limit_s; then, judged to the end, no bounce above max_bounce_m, no tip-over, "
           "no slide off the pad, no later hull or water contact, and settled (four feet on the "
           "pad, motors idle) for settle_hold_s within max_after_contact_s of the contact"},
          {"pad_length_m", s.usv.pad.length_m},
          {"pad_width_m", s.usv.pad.width_m},
          {"pad_margin_m", c.pad_margin_m},
          {"max_vertical_impact_mps", c.max_vertical_impact_mps},
          {"max_roll_error_deg", c.max_roll_error_deg},
          {"max_pitch_error_deg", c.max_pitch_error_deg},
          {"forbid_water_contact", c.forbid_water_contact},
          {"forbid_hull_contact", c.forbid_hull_contact},
          {"max_bounce_m", c.max_bounce_m},
          {"settle_hold_s", c.settle_hold_s},
          {"max_after_contact_s", s.max_after_contact_s},
          {"time_limit_s", s.time_limit_s}};
}

}  // namespace deckland::app
