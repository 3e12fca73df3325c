#include "deckland/app/timing_json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string_view>

#include "deckland/app/yaml_config.hpp"

namespace deckland::app {

namespace {

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json stats_json(const onboard::DurationHistogram& h) {
  return {{"count", h.count()},
          {"mean", number_or_null(h.mean_us())},
          {"median", number_or_null(h.quantile_us(0.5))},
          {"p99", number_or_null(h.quantile_us(0.99))},
          {"max", h.count() > 0 ? nlohmann::json(h.max_us()) : nlohmann::json()}};
}

nlohmann::json histogram_json(const onboard::DurationHistogram& h) {
  nlohmann::json bins = nlohmann::json::array();
  for (int i = 0; i < onboard::DurationHistogram::kBins; ++i) {
    if (h.bin(i) > 0) bins.push_back({i, h.bin(i)});
  }
  return {{"sum_us", h.sum_us()}, {"max_us", h.max_us()}, {"bins", bins}};
}

[[noreturn]] void fail(const std::string& where, const std::string& key, const char* expected,
                       const nlohmann::json& got) {
  std::string shown = got.is_discarded() ? "nothing" : got.dump();
  if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
  throw ConfigError(fmt::format("{}: {}: expected {}, got {}", where, key, expected, shown));
}

const nlohmann::json& member(const nlohmann::json& j, const char* name, const std::string& where,
                             const std::string& key) {
  static const nlohmann::json kNothing(nlohmann::json::value_t::discarded);
  if (!j.is_object()) fail(where, key, "an object", j);
  if (!j.contains(name)) fail(where, key + "." + name, "a value", kNothing);
  return j.at(name);
}

onboard::DurationHistogram histogram_from_json(const nlohmann::json& j, const std::string& where,
                                               const std::string& key) {
  onboard::DurationHistogram h;
  const nlohmann::json& bins = member(j, "bins", where, key);
  if (!bins.is_array()) fail(where, key + ".bins", "a list of [bin, count]", bins);
  // Non-negative integers: unsigned once parsed from text, possibly signed when built.
  auto count_of = [](const nlohmann::json& v) {
    if (v.is_number_unsigned()) return static_cast<long double>(v.get<std::uint64_t>());
    if (v.is_number_integer()) return static_cast<long double>(v.get<std::int64_t>());
    return -1.0L;
  };
  for (const auto& b : bins) {
    const bool pair = b.is_array() && b.size() == 2;
    const long double bin = pair ? count_of(b[0]) : -1.0L;
    const long double count = pair ? count_of(b[1]) : -1.0L;
    if (!(bin >= 0 && bin < onboard::DurationHistogram::kBins && count >= 0)) {
      fail(
          where, key + ".bins",
          fmt::format("[bin, count] with 0 <= bin < {}", onboard::DurationHistogram::kBins).c_str(),
          b);
    }
    const int i = static_cast<int>(bin);
    h.set_bin(i, h.bin(i) + static_cast<std::uint64_t>(count));
  }
  const nlohmann::json& sum = member(j, "sum_us", where, key);
  const nlohmann::json& max = member(j, "max_us", where, key);
  if (!sum.is_number() || !(sum.get<double>() >= 0.0))
    fail(where, key + ".sum_us", "a number >= 0", sum);
  if (!max.is_number() || !(max.get<double>() >= 0.0))
    fail(where, key + ".max_us", "a number >= 0", max);
  h.set_totals(sum.get<double>(), max.get<double>());
  return h;
}

}  // namespace

nlohmann::json timing_stats_json(const onboard::CycleTimings& t) {
  nlohmann::json phases = nlohmann::json::object();
  for (std::size_t i = 0; i < kTimedPhaseKeys.size(); ++i) {
    phases[std::string(kTimedPhaseKeys[i])] = stats_json(t.planner_solve_us[i]);
  }
  return {{"planner_solve_us", phases},
          {"onboard_cycle_us", stats_json(t.cycle_us)},
          {"onboard_cycle_cpu_us", stats_json(t.cycle_cpu_us)}};
}

nlohmann::json timing_histograms_json(const onboard::CycleTimings& t) {
  nlohmann::json phases = nlohmann::json::object();
  for (std::size_t i = 0; i < kTimedPhaseKeys.size(); ++i) {
    phases[std::string(kTimedPhaseKeys[i])] = histogram_json(t.planner_solve_us[i]);
  }
  return {{"planner_solve_us", phases},
          {"onboard_cycle_us", histogram_json(t.cycle_us)},
          {"onboard_cycle_cpu_us", histogram_json(t.cycle_cpu_us)}};
}

onboard::CycleTimings timing_from_histograms_json(const nlohmann::json& j,
                                                  const std::string& where) {
  onboard::CycleTimings t;
  const nlohmann::json& phases = member(j, "planner_solve_us", where, "histograms");
  for (std::size_t i = 0; i < kTimedPhaseKeys.size(); ++i) {
    const std::string name(kTimedPhaseKeys[i]);
    t.planner_solve_us[i] =
        histogram_from_json(member(phases, name.c_str(), where, "histograms.planner_solve_us"),
                            where, "histograms.planner_solve_us." + name);
  }
  t.cycle_us = histogram_from_json(member(j, "onboard_cycle_us", where, "histograms"), where,
                                   "histograms.onboard_cycle_us");
  // Shards written before the CPU time was recorded have none: an empty histogram.
  if (j.contains("onboard_cycle_cpu_us")) {
    t.cycle_cpu_us =
        histogram_from_json(j["onboard_cycle_cpu_us"], where, "histograms.onboard_cycle_cpu_us");
  }
  return t;
}

nlohmann::json campaign_timing_json(const std::map<std::string, onboard::CycleTimings>& groups,
                                    int jobs, int repeats) {
  onboard::CycleTimings all;
  nlohmann::json per_group = nlohmann::json::object();
  for (const auto& [name, t] : groups) {
    all.merge(t);
    nlohmann::json g = timing_stats_json(t);
    g["histograms"] = timing_histograms_json(t);
    per_group[name] = g;
  }
  nlohmann::json j = timing_stats_json(all);
  j["groups"] = per_group;
  j["jobs"] = jobs;
  j["repeats"] = repeats;
  j["measured"] =
      "std::chrono::steady_clock around every planner solve (by the phase its cycle ended in) "
      "and every whole on-board cycle (onboard::Pilot::cycle), and the cycle's thread CPU time "
      "(CLOCK_THREAD_CPUTIME_ID), with `jobs` landings at once; each run flown `repeats` "
      "times, the timings of its flight with the lowest cycle maximum kept; "
      "quantiles are histogram bin edges, at most 2.5 % above the exact value";
  return j;
}

std::map<std::string, onboard::CycleTimings> campaign_timing_from_json(const nlohmann::json& j,
                                                                       const std::string& where) {
  std::map<std::string, onboard::CycleTimings> out;
  const nlohmann::json& groups = member(j, "groups", where, "timing");
  if (!groups.is_object()) fail(where, "timing.groups", "an object", groups);
  for (const auto& [name, g] : groups.items()) {
    out[name] =
        timing_from_histograms_json(member(g, "histograms", where, "timing.groups." + name), where);
  }
  return out;
}

}  // namespace deckland::app
