#include "deckland/app/campaign.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "deckland/app/simulate.hpp"
#include "deckland/app/timing_json.hpp"
#include "deckland/sim/world.hpp"

namespace deckland::app {
namespace {

/// After this many landings a campaign samples its resident memory (summary.json resources).
constexpr int kRssSampleAfter = 100;

/// The process's resident set now [KiB] (Linux /proc/self/status VmRSS; -1 elsewhere).
long resident_kib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  }
  return -1;
}

/// The process's peak resident set [KiB] (getrusage; Linux reports KiB).
long peak_resident_kib() {
  rusage u{};
  return getrusage(RUSAGE_SELF, &u) == 0 ? u.ru_maxrss : -1;
}

/// A YAML node as one line of flow YAML, the value side of an override.
std::string flow_yaml(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

int line_of(const YAML::Node& n) {
  return n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
}

/// "file:line" part of YamlMap::where().
std::string file_line(const YamlMap& m, const std::string& key) {
  const std::string w = m.where(key);
  return w.substr(0, w.rfind(": "));
}

}  // namespace

long CampaignSpec::total_runs() const {
  long n = 0;
  for (const auto& g : groups) n += g.runs;
  return n;
}

CampaignSpec load_campaign(const std::string& path, const std::optional<int>& runs,
                           const std::optional<std::uint64_t>& seed) {
  namespace fs = std::filesystem;
  YamlMap root = YamlMap::load_file(path);
  CampaignSpec spec;
  spec.path = path;
  {
    const std::string stem = fs::path(path).stem().string();
    spec.name = stem;
  }
  root.string("name", spec.name);
  root.string("description", spec.description);
  root.seed("seed", spec.seed);
  if (seed) spec.seed = *seed;
  int default_runs = 100;
  root.integer("runs", default_runs, 0, 1000000);
  std::vector<YamlMap> groups = root.list_of_maps("groups");
  if (groups.empty()) {
    throw ConfigError(
        fmt::format("{}: expected a list of at least one group, got none", root.where("groups")));
  }
  const fs::path base = fs::path(path).parent_path();
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    YamlMap& g = groups[gi];
    CampaignGroup group;
    std::string scenario;
    g.string("scenario", scenario);
    if (scenario.empty()) {
      throw ConfigError(fmt::format("{}: groups[{}].scenario: expected a scenario file, got none",
                                    file_line(g, "scenario"), gi));
    }
    const fs::path scenario_path =
        fs::path(scenario).is_absolute() ? fs::path(scenario) : base / scenario;
    try {
      group.source = ScenarioSource::from_file(scenario_path.string());
    } catch (const ConfigError& e) {
      throw ConfigError(
          fmt::format("{}: groups[{}].scenario: {}", file_line(g, "scenario"), gi, e.what()));
    }
    group.name = fs::path(scenario).stem().string();
    g.string("name", group.name);
    if (group.name.empty() || group.name.find_first_of(",\n\"") != std::string::npos) {
      throw ConfigError(
          fmt::format("{}: groups[{}].name: expected a name without commas or "
                      "quotes, got '{}'",
                      file_line(g, "name"), gi, group.name));
    }
    group.runs = default_runs;
    g.integer("runs", group.runs, 0, 1000000);
    // Paired groups (an ablation): this group's runs take the seeds of group seed_group's,
    // the same landings with the group's own overrides.
    group.seed_group = static_cast<int>(gi);
    g.integer("seed_group", group.seed_group, 0, static_cast<int>(groups.size()) - 1);
    if (runs) group.runs = *runs;
    YamlMap set = g.map("set");
    if (set.node().IsMap()) {
      for (const auto& kv : set.node()) {
        const std::string key = kv.first.as<std::string>();
        group.source.overrides.push_back(
            {key + "=" + flow_yaml(kv.second),
             fmt::format("{}:{}: groups[{}].set", path, line_of(kv.first), gi)});
      }
    }
    YamlMap rnd = g.map("randomize");
    if (rnd.node().IsMap()) {
      for (const auto& kv : rnd.node()) {
        const std::string key = kv.first.as<std::string>();
        std::vector<double> lohi;
        rnd.numbers(key, lohi, 2, -1e9, 1e9);
        if (lohi[0] > lohi[1]) {
          throw ConfigError(fmt::format("{}: expected [lo, hi] with lo <= hi, got [{}, {}]",
                                        rnd.where(key), lohi[0], lohi[1]));
        }
        group.source.extra_ranges.push_back({key, lohi[0], lohi[1], file_line(rnd, key)});
      }
    }
    g.finish();
    // Check the group now: overrides and both ends of every range.
    for (const double u : {0.0, 1.0}) {
      ScenarioSource check = group.source;
      check.fixed_unit = u;
      const LoadedScenario loaded = load_scenario(check, spec.seed);
      group.method = std::string(sim::to_string(loaded.scenario.method));
      group.success_criteria = success_criteria_json(loaded.scenario);
    }
    for (const auto& other : spec.groups) {
      if (other.name == group.name) {
        throw ConfigError(
            fmt::format("{}: groups[{}].name: expected a name not used by another "
                        "group, got '{}'",
                        file_line(g, "name"), gi, group.name));
      }
    }
    spec.groups.push_back(std::move(group));
  }
  root.finish();
  return spec;
}

namespace {
/// The same landing: every field equal, NaN metrics matching NaN.
bool same_landing(const RunRecord& a, const RunRecord& b) {
  if (a.group != b.group || a.method != b.method || a.seed != b.seed ||
      a.touchdown != b.touchdown || a.success != b.success || a.outcome != b.outcome) {
    return false;
  }
  for (std::size_t m = 0; m < a.metrics.size(); ++m) {
    const double x = a.metrics[m], y = b.metrics[m];
    if (!(x == y) && !(std::isnan(x) && std::isnan(y))) return false;
  }
  return true;
}
}  // namespace

RunRecord run_campaign_run(const CampaignSpec& spec, int group_index, int run_index,
                           onboard::CycleTimings* timings) {
  const CampaignGroup& g = spec.groups.at(static_cast<std::size_t>(group_index));
  const std::uint64_t seed = derive_seed(spec.seed, g.seed_group, run_index);
  const LoadedScenario loaded = load_scenario(g.source, seed);
  const sim::RunResult result = sim::run_landing(loaded.scenario, seed, nullptr);
  if (timings != nullptr) timings->merge(result.timings);
  return run_record(result, g.name, g.method, group_index, run_index);
}

nlohmann::json run_campaign(const CampaignSpec& spec, const CampaignOptions& options) {
  namespace fs = std::filesystem;
  // The runs of this shard, by global index over the groups in file order.
  std::vector<std::pair<int, int>> todo;
  long global = 0;
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    for (int i = 0; i < spec.groups[g].runs; ++i, ++global) {
      if (options.shard.contains(global)) todo.emplace_back(static_cast<int>(g), i);
    }
  }
  std::vector<RunRecord> records(todo.size());
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const int total = static_cast<int>(todo.size());
  // The process's resident memory after the first kRssSampleAfter landings and at the end
  // (bench/soak checks that it does not grow with the number of landings).
  long rss_after_first_kib = -1;
  const int rss_sample_at = std::min(kRssSampleAfter, total);
  const std::function<void(int)> progress = [&](int done) {
    if (done == rss_sample_at) rss_after_first_kib = resident_kib();
    if (!options.progress) return;
    std::fputs(progress_line(done, total, elapsed()).c_str(), stderr);
    if (done == total) std::fputs("\n", stderr);
  };
  // The on-board timings per group: each run's are merged in under the lock (a few
  // thousand additions per landing; the histograms are far too big to keep per run).
  std::vector<onboard::CycleTimings> group_timings(spec.groups.size());
  std::mutex timings_mutex;
  run_parallel(
      options.jobs, total,
      [&](int k) {
        const auto [g, i] = todo[static_cast<std::size_t>(k)];
        onboard::CycleTimings t;
        const RunRecord record = run_campaign_run(spec, g, i, &t);
        for (int r = 1; r < options.timing_repeats; ++r) {
          onboard::CycleTimings again;
          if (!same_landing(run_campaign_run(spec, g, i, &again), record)) {
            throw std::runtime_error(
                fmt::format("campaign: run {} of group '{}' came out different when flown again "
                            "(--timing-repeats): a landing must be a pure function of its seed",
                            i, spec.groups[static_cast<std::size_t>(g)].name));
          }
          if (again.cycle_us.max_us() < t.cycle_us.max_us()) t = again;
        }
        records[static_cast<std::size_t>(k)] = record;
        const std::lock_guard<std::mutex> lock(timings_mutex);
        group_timings[static_cast<std::size_t>(g)].merge(t);
      },
      progress);

  CampaignMeta meta;
  meta.campaign = spec.name;
  meta.seed = spec.seed;
  meta.wall_s = elapsed();
  meta.success_criteria = spec.groups.front().success_criteria;
  nlohmann::json per_group = nlohmann::json::object();
  bool differ = false;
  for (const auto& g : spec.groups) {
    meta.groups.emplace_back(g.name, g.method);
    per_group[g.name] = g.success_criteria;
    differ = differ || g.success_criteria != meta.success_criteria;
  }
  if (differ) meta.extra["group_success_criteria"] = per_group;
  if (options.sharded) {
    meta.extra["shard"] = fmt::format("{}/{}", options.shard.k, options.shard.n);
  }
  if (!spec.description.empty()) meta.extra["description"] = spec.description;
  std::map<std::string, onboard::CycleTimings> timing_by_group;
  for (std::size_t g = 0; g < spec.groups.size(); ++g) {
    timing_by_group[spec.groups[g].name] = group_timings[g];
  }
  meta.extra["timing"] =
      campaign_timing_json(timing_by_group, options.jobs, options.timing_repeats);
  meta.extra["resources"] = {
      {"rss_kib_after_first",
       rss_after_first_kib < 0 ? nlohmann::json() : nlohmann::json(rss_after_first_kib)},
      {"first_landings", rss_sample_at},
      {"rss_kib_end", resident_kib() < 0 ? nlohmann::json() : nlohmann::json(resident_kib())},
      {"rss_kib_peak", peak_resident_kib()},
      {"measured",
       "VmRSS of /proc/self/status after the first landings and after the last; "
       "peak: getrusage ru_maxrss"}};

  fs::create_directories(options.out_dir);
  write_runs_csv((fs::path(options.out_dir) / "runs.csv").string(), records);
  nlohmann::json summary = summarize_campaign(meta, records);
  std::ofstream out(fs::path(options.out_dir) / "summary.json");
  if (!out) {
    throw std::runtime_error(fmt::format("{}/summary.json: cannot write", options.out_dir));
  }
  out << summary.dump(2) << '\n';
  return summary;
}

namespace {
/// "planner solve p99 / max [us]: navigation 310 / 1200, ...; on-board cycle ...".
std::string format_timing_line(const nlohmann::json& timing) {
  auto pair = [](const nlohmann::json& st) {
    auto v = [&](const char* k) {
      return st.contains(k) && st[k].is_number() ? fmt::format("{:.0f}", st[k].get<double>())
                                                 : std::string("-");
    };
    return v("p99") + " / " + v("max");
  };
  std::string s = "planner solve p99 / max [us]:";
  const char* sep = " ";
  for (std::string_view key : kTimedPhaseKeys) {
    const std::string phase(key);
    if (!timing["planner_solve_us"].contains(phase)) continue;
    s += fmt::format("{}{} {}", sep, phase, pair(timing["planner_solve_us"][phase]));
    sep = ", ";
  }
  s += fmt::format("; on-board cycle {}", pair(timing["onboard_cycle_us"]));
  if (timing.contains("onboard_cycle_cpu_us")) {
    s += fmt::format(" (thread CPU {})", pair(timing["onboard_cycle_cpu_us"]));
  }
  return s + "\n";
}
}  // namespace

std::string format_campaign_table(const nlohmann::json& summary) {
  auto stat = [](const nlohmann::json& metrics, const char* name, const char* field) {
    const nlohmann::json& v = metrics[name][field];
    return v.is_number() ? fmt::format("{:.3f}", v.get<double>()) : std::string("-");
  };
  std::string s =
      fmt::format("{:<22} {:<11} {:>5} {:>5} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n", "group",
                  "method", "runs", "succ", "rate", "pos_mean", "impact_max", "roll_std",
                  "pitch_std", "yaw_std", "land_med");
  for (const auto& g : summary["groups"]) {
    const auto& m = g["metrics"];
    s += fmt::format("{:<22} {:<11} {:>5} {:>5} {:>7.3f} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}\n",
                     g["name"].get<std::string>(), g["method"].get<std::string>(),
                     g["runs"].get<int>(), g["successes"].get<int>(),
                     g["success_rate"].get<double>(), stat(m, "position_error_m", "mean"),
                     stat(m, "vertical_impact_velocity_mps", "max"),
                     stat(m, "roll_error_deg", "std"), stat(m, "pitch_error_deg", "std"),
                     stat(m, "yaw_error_deg", "std"), stat(m, "landing_duration_s", "median"));
  }
  s += fmt::format("{} runs in {:.1f} s wall\n", summary["runs"].get<long>(),
                   summary["wall_s"].get<double>());
  if (summary.contains("timing")) s += format_timing_line(summary["timing"]);
  return s;
}

}  // namespace deckland::app
