#include "deckland/app/campaign_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "deckland/app/timing_json.hpp"
#include "deckland/app/yaml_config.hpp"

namespace deckland::app {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

std::string format_value(double v) {
  if (!std::isfinite(v)) {
    return "nan";
  }
  return fmt::format("{}", v);
}

nlohmann::json stats_json(const SummaryStats& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"median", s.median}, {"max", s.max}};
}

}  // namespace

SummaryStats summarize_values(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  SummaryStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mean = s.std = s.median = s.max = nan;
    return s;
  }
  // Sorted first so that the sums, and hence the summary, do not depend on the
  // order in which runs finished or shards were merged.
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) {
    sum += v;
  }
  s.mean = sum / static_cast<double>(values.size());
  double ss = 0.0;
  for (double v : values) {
    ss += (v - s.mean) * (v - s.mean);
  }
  s.std = values.size() > 1 ? std::sqrt(ss / static_cast<double>(values.size() - 1)) : 0.0;
  const std::size_t n = values.size();
  s.median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  s.max = values.back();
  return s;
}

std::uint64_t derive_seed(std::uint64_t campaign_seed, int group_index, int run_index) {
  std::uint64_t h = splitmix64(campaign_seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(group_index));
  return splitmix64(h ^ (static_cast<std::uint64_t>(run_index) << 1));
}

Shard parse_shard(const std::string& text) {
  Shard s;
  const auto slash = text.find('/');
  bool ok = slash != std::string::npos;
  if (ok) {
    try {
      std::size_t p1 = 0, p2 = 0;
      const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
      s.k = std::stoi(a, &p1);
      s.n = std::stoi(b, &p2);
      ok = p1 == a.size() && p2 == b.size() && s.n >= 1 && s.k >= 1 && s.k <= s.n;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok) {
    throw ConfigError(fmt::format("--shard: expected K/N with 1 <= K <= N, got '{}'", text));
  }
  return s;
}

void run_parallel(int jobs, int count, const std::function<void(int)>& work,
                  const std::function<void(int)>& progress) {
  jobs = std::max(1, std::min(jobs, count));
  std::atomic<int> next{0};
  std::mutex progress_mutex;
  int done = 0;
  std::exception_ptr first_error;
  auto worker = [&] {
    while (true) {
      const int i = next.fetch_add(1);
      if (i >= count) {
        return;
      }
      try {
        work(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        if (!first_error) {
          first_error = std::current_exception();
        }
      }
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (progress) {
        progress(done);
      }
    }
  };
  if (jobs == 1) {
    worker();
  } else {
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(jobs));
    for (int j = 0; j < jobs; ++j) {
      threads.emplace_back(worker);
    }
    for (auto& t : threads) {
      t.join();
    }
  }
  if (first_error) {
    std::rethrow_exception(first_error);
  }
}

std::string progress_line(int done, int total, double elapsed_s) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  return fmt::format("\r[{}{}] {}/{}  {:.1f} s", std::string(static_cast<std::size_t>(filled), '#'),
                     std::string(static_cast<std::size_t>(kWidth - filled), '.'), done, total,
                     elapsed_s);
}

void write_runs_csv(const std::string& path, const std::vector<RunRecord>& runs_in) {
  std::vector<RunRecord> runs = runs_in;
  std::sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::tie(a.group_index, a.run_index) < std::tie(b.group_index, b.run_index);
  });
  std::ofstream out(path);
  if (!out) {
    throw std::runtime_error(fmt::format("{}: cannot write", path));
  }
  out << "group,method,group_index,run_index,seed,touchdown,success,outcome";
  for (auto name : kMetricNames) {
    out << ',' << name;
  }
  out << '\n';
  for (const auto& r : runs) {
    out << r.group << ',' << r.method << ',' << r.group_index << ',' << r.run_index << ',' << r.seed
        << ',' << (r.touchdown ? 1 : 0) << ',' << (r.success ? 1 : 0) << ',' << r.outcome;
    for (double v : r.metrics) {
      out << ',' << format_value(v);
    }
    out << '\n';
  }
}

std::vector<RunRecord> read_runs_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(fmt::format("{}: cannot open the file", path));
  }
  std::string line;
  std::getline(in, line);
  const auto header = split_csv_line(line);
  constexpr std::array<std::string_view, 8> kFixed = {
      "group", "method", "group_index", "run_index", "seed", "touchdown", "success", "outcome"};
  // Column of every fixed field and metric by name (npos: an optional metric not there).
  std::array<std::size_t, kMetricNames.size()> metric_col{};
  std::string missing;
  for (std::size_t i = 0; i < kFixed.size(); ++i) {
    if (i >= header.size() || header[i] != kFixed[i]) missing += fmt::format(" {}", kFixed[i]);
  }
  for (std::size_t m = 0; m < kMetricNames.size(); ++m) {
    const auto it = std::find(header.begin(), header.end(), kMetricNames[m]);
    metric_col[m] =
        it == header.end() ? std::string::npos : static_cast<std::size_t>(it - header.begin());
    if (it == header.end() && m < kFirstOptionalMetric) {
      missing += fmt::format(" {}", kMetricNames[m]);
    }
  }
  if (!missing.empty()) {
    throw ConfigError(fmt::format(
        "{}:1: expected the runs.csv header (group,method,...), missing or misplaced:{}", path,
        missing));
  }
  const std::size_t ncols = header.size();
  std::vector<RunRecord> runs;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) {
      continue;
    }
    const auto f = split_csv_line(line);
    if (f.size() != ncols) {
      throw ConfigError(
          fmt::format("{}:{}: expected {} columns, got {}", path, lineno, ncols, f.size()));
    }
    // Every cell whole, as write_runs_csv writes it (std::stoi and friends alone would take
    // "12abc" as 12 and "-1" as a seed of 2^64 - 1).
    auto bad = [&](std::string_view column, const char* expected, const std::string& cell) {
      return ConfigError(
          fmt::format("{}:{}: {}: expected {}, got '{}'", path, lineno, column, expected, cell));
    };
    auto parse_index = [&](std::size_t col) {
      const std::string& c = f[col];
      const bool digits =
          !c.empty() && c.size() <= 9 && c.find_first_not_of("0123456789") == c.npos;
      if (!digits) throw bad(kFixed[col], "an integer in [0, 999999999]", c);
      return std::stoi(c);
    };
    auto parse_flag = [&](std::size_t col) {
      if (f[col] != "0" && f[col] != "1") throw bad(kFixed[col], "0 or 1", f[col]);
      return f[col] == "1";
    };
    RunRecord r;
    r.group = f[0];
    r.method = f[1];
    r.group_index = parse_index(2);
    r.run_index = parse_index(3);
    {
      const std::string& c = f[4];
      std::size_t used = 0;
      bool ok = !c.empty() && c.find_first_not_of("0123456789") == c.npos;
      try {
        if (ok) r.seed = std::stoull(c, &used);
      } catch (const std::exception&) {
        ok = false;
      }
      if (!ok || used != c.size()) throw bad(kFixed[4], "a non-negative 64-bit integer", c);
    }
    r.touchdown = parse_flag(5);
    r.success = parse_flag(6);
    r.outcome = f[7];
    for (std::size_t m = 0; m < kMetricNames.size(); ++m) {
      const std::string s =
          metric_col[m] == std::string::npos ? std::string("nan") : f[metric_col[m]];
      if (s == "nan" || s.empty()) {
        r.metrics[m] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      std::size_t used = 0;
      bool ok = true;
      try {
        r.metrics[m] = std::stod(s, &used);
      } catch (const std::exception&) {
        ok = false;
      }
      if (!ok || used != s.size()) throw bad(kMetricNames[m], "a number or nan", s);
    }
    runs.push_back(std::move(r));
  }
  return runs;
}

nlohmann::json summarize_campaign(const CampaignMeta& meta, const std::vector<RunRecord>& runs) {
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t g = 0; g < meta.groups.size(); ++g) {
    int n = 0, touchdowns = 0, successes = 0;
    std::array<std::vector<double>, kMetricNames.size()> values;
    for (const auto& r : runs) {
      if (r.group_index != static_cast<int>(g)) {
        continue;
      }
      ++n;
      successes += r.success ? 1 : 0;
      if (r.touchdown) {
        ++touchdowns;
        for (std::size_t m = 0; m < kMetricNames.size(); ++m) {
          values[m].push_back(r.metrics[m]);
        }
      }
    }
    nlohmann::json metrics = nlohmann::json::object();
    for (std::size_t m = 0; m < kMetricNames.size(); ++m) {
      metrics[std::string(kMetricNames[m])] = stats_json(summarize_values(values[m]));
    }
    groups.push_back({{"name", meta.groups[g].first},
                      {"method", meta.groups[g].second},
                      {"runs", n},
                      {"touchdowns", touchdowns},
                      {"successes", successes},
                      {"success_rate", n > 0 ? static_cast<double>(successes) / n : 0.0},
                      {"metrics", metrics}});
  }
  nlohmann::json j = {{"schema", "deckland.campaign.v1"},
                      {"campaign", meta.campaign},
                      {"seed", meta.seed},
                      {"runs", runs.size()},
                      {"wall_s", meta.wall_s},
                      {"success_criteria", meta.success_criteria},
                      {"groups", groups}};
  for (const auto& [k, v] : meta.extra.items()) {
    j[k] = v;
  }
  return j;
}

CampaignMeta read_campaign_meta(const std::string& summary_path) {
  std::ifstream in(summary_path);
  if (!in) {
    throw ConfigError(fmt::format("{}: cannot open the file", summary_path));
  }
  nlohmann::json j;
  try {
    // The whole file: parse() rejects text after the JSON value, which operator>> ignores.
    j = nlohmann::json::parse(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(fmt::format("{}: invalid JSON: {}", summary_path, e.what()));
  }
  // Every key is checked for its type before it is read: nlohmann's accessors would throw
  // their own exceptions (type_error, out_of_range) for a summary.json that is valid JSON
  // but not of the schema.
  auto fail = [&](const std::string& key, const char* expected, const nlohmann::json& got) {
    std::string shown = got.is_discarded() ? "nothing" : got.dump();
    if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
    throw ConfigError(
        fmt::format("{}: {}: expected {}, got {}", summary_path, key, expected, shown));
  };
  if (!j.is_object()) {
    fail("schema", "deckland.campaign.v1 (a JSON object)", j);
  }
  if (!j.contains("schema") || j["schema"] != "deckland.campaign.v1") {
    throw ConfigError(fmt::format("{}: schema: expected deckland.campaign.v1, got {}", summary_path,
                                  j.contains("schema") ? j["schema"].dump() : "nothing"));
  }
  CampaignMeta meta;
  if (j.contains("campaign")) {
    if (!j["campaign"].is_string()) fail("campaign", "a string", j["campaign"]);
    meta.campaign = j["campaign"].get<std::string>();
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) fail("seed", "a non-negative integer", j["seed"]);
    meta.seed = j["seed"].get<std::uint64_t>();
  }
  if (j.contains("wall_s")) {
    if (!j["wall_s"].is_number()) fail("wall_s", "a number", j["wall_s"]);
    meta.wall_s = j["wall_s"].get<double>();
  }
  if (j.contains("success_criteria")) {
    if (!j["success_criteria"].is_object()) {
      fail("success_criteria", "an object", j["success_criteria"]);
    }
    meta.success_criteria = j["success_criteria"];
  }
  if (!j.contains("groups") || !j["groups"].is_array()) {
    fail("groups", "a list of groups",
         j.contains("groups") ? j["groups"] : nlohmann::json(nlohmann::json::value_t::discarded));
  }
  for (const auto& g : j["groups"]) {
    const std::string key = fmt::format("groups[{}]", meta.groups.size());
    if (!g.is_object() || !g.contains("name") || !g["name"].is_string() ||
        (g.contains("method") && !g["method"].is_string())) {
      fail(key, "an object with a name and a method", g);
    }
    meta.groups.emplace_back(g["name"].get<std::string>(),
                             g.contains("method") ? g["method"].get<std::string>() : "");
  }
  for (const auto& [k, v] : j.items()) {
    if (k != "schema" && k != "campaign" && k != "seed" && k != "runs" && k != "wall_s" &&
        k != "success_criteria" && k != "groups") {
      meta.extra[k] = v;
    }
  }
  return meta;
}

nlohmann::json merge_campaign_dirs(const std::vector<std::string>& dirs,
                                   const std::string& out_dir) {
  if (dirs.empty()) {
    throw ConfigError("merge: expected at least one shard directory, got none");
  }
  namespace fs = std::filesystem;
  CampaignMeta merged;
  std::vector<RunRecord> runs;
  std::set<std::pair<int, int>> seen;
  double wall_max = 0.0, wall_sum = 0.0;
  nlohmann::json shard_resources = nlohmann::json::array();
  // The on-board timings, merged exactly from the shards' histograms (kept only if every
  // shard has them: a summary.json from before them has none).
  std::map<std::string, onboard::CycleTimings> timing;
  bool timing_complete = true;
  int timing_jobs = 0;
  int timing_repeats = std::numeric_limits<int>::max();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::string summary = (fs::path(dirs[i]) / "summary.json").string();
    CampaignMeta meta = read_campaign_meta(summary);
    if (i == 0) {
      merged = meta;
    } else if (meta.campaign != merged.campaign || meta.seed != merged.seed ||
               meta.groups != merged.groups) {
      throw ConfigError(
          fmt::format("{}: campaign: expected '{}' with seed {} (from {}), got '{}' with seed {}",
                      summary, merged.campaign, merged.seed, dirs[0], meta.campaign, meta.seed));
    }
    wall_max = std::max(wall_max, meta.wall_s);
    wall_sum += meta.wall_s;
    // Each shard's process memory (campaign.cpp "resources"), kept per shard.
    shard_resources.push_back(meta.extra.contains("resources") ? meta.extra["resources"]
                                                               : nlohmann::json());
    if (meta.extra.contains("timing")) {
      const nlohmann::json& tj = meta.extra["timing"];
      for (const auto& [name, t] : campaign_timing_from_json(tj, summary)) timing[name].merge(t);
      if (tj.contains("jobs") && tj["jobs"].is_number_integer()) {
        timing_jobs = std::max(timing_jobs, tj["jobs"].get<int>());
      }
      // The weakest noise rejection among the shards (a shard without the key flew once).
      const int repeats = tj.contains("repeats") && tj["repeats"].is_number_integer()
                              ? tj["repeats"].get<int>()
                              : 1;
      timing_repeats = std::min(timing_repeats, repeats);
    } else {
      timing_complete = false;
    }
    for (auto& r : read_runs_csv((fs::path(dirs[i]) / "runs.csv").string())) {
      if (!seen.insert({r.group_index, r.run_index}).second) {
        throw ConfigError(fmt::format("{}: run {} of group '{}' appears in more than one shard",
                                      dirs[i], r.run_index, r.group));
      }
      runs.push_back(std::move(r));
    }
  }
  merged.wall_s = wall_max;
  merged.extra.erase("shard");
  merged.extra.erase("resources");
  merged.extra.erase("timing");
  if (timing_complete) {
    merged.extra["timing"] = campaign_timing_json(timing, timing_jobs, timing_repeats);
  }
  merged.extra["shard_resources"] = shard_resources;
  merged.extra["merged_from"] = dirs;
  merged.extra["shards_wall_s_sum"] = wall_sum;
  fs::create_directories(out_dir);
  write_runs_csv((fs::path(out_dir) / "runs.csv").string(), runs);
  nlohmann::json summary = summarize_campaign(merged, runs);
  std::ofstream out(fs::path(out_dir) / "summary.json");
  out << summary.dump(2) << '\n';
  return summary;
}

}  // namespace deckland::app
