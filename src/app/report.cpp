#include "deckland/app/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "deckland/app/yaml_config.hpp"

namespace deckland::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Above any run's count (mission.max_aborted_landings is at most 1000), and small enough that
/// no number of runs overflows the sum.
constexpr double kMaxAbortedLandings = 1e6;

std::size_t metric_index(std::string_view name) {
  for (std::size_t i = 0; i < kMetricNames.size(); ++i) {
    if (kMetricNames[i] == name) return i;
  }
  throw std::logic_error("unknown metric");
}

/// A number for JSON: NaN and infinities are null.
nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// {mean, <spread>, count} of one touchdown metric; spread is "std" or "max".
nlohmann::json stat_json(const SummaryStats& st, const std::string& spread) {
  return {{"mean", num(st.mean)},
          {spread, num(spread == "max" ? st.max : st.std)},
          {"count", st.count}};
}

std::string cell(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

/// The group names and methods of summary.json, in file order.
std::vector<std::pair<std::string, std::string>> read_groups(const std::string& path,
                                                             nlohmann::json& summary) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the file", path));
  try {
    // The whole file: parse() rejects text after the JSON value, which operator>> ignores.
    summary =
        nlohmann::json::parse(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(fmt::format("{}: invalid JSON: {}", path, e.what()));
  }
  if (!summary.is_object() || !summary.contains("schema") ||
      summary["schema"] != "deckland.campaign.v1") {
    throw ConfigError(fmt::format("{}: schema: expected deckland.campaign.v1", path));
  }
  if (!summary.contains("groups") || !summary["groups"].is_array()) {
    throw ConfigError(fmt::format("{}: groups: expected a list of groups", path));
  }
  std::vector<std::pair<std::string, std::string>> groups;
  for (const auto& g : summary["groups"]) {
    if (!g.is_object() || !g.contains("name") || !g["name"].is_string() || !g.contains("method") ||
        !g["method"].is_string()) {
      throw ConfigError(fmt::format("{}: groups[{}]: expected an object with a name and a method",
                                    path, groups.size()));
    }
    groups.emplace_back(g["name"].get<std::string>(), g["method"].get<std::string>());
  }
  return groups;
}

void count_outcome(std::vector<std::pair<std::string, int>>& counts, const std::string& outcome) {
  for (auto& [name, n] : counts) {
    if (name == outcome) {
      ++n;
      return;
    }
  }
  counts.emplace_back(outcome, 1);
}

std::size_t outcome_rank(const std::string& name) {
  const auto it = std::find_if(kOutcomeOrder.begin(), kOutcomeOrder.end(),
                               [&](const char* o) { return name == o; });
  return static_cast<std::size_t>(it - kOutcomeOrder.begin());
}

void sort_outcomes(std::vector<std::pair<std::string, int>>& counts) {
  std::sort(counts.begin(), counts.end(), [](const auto& a, const auto& b) {
    return outcome_rank(a.first) < outcome_rank(b.first);
  });
}

int outcome_count(const ReportGroup& g, const std::string& name) {
  for (const auto& [o, n] : g.outcomes) {
    if (o == name) return n;
  }
  return 0;
}

}  // namespace

double ReportGroup::success_rate() const {
  return runs > 0 ? static_cast<double>(successes) / runs : kNaN;
}

std::string setup_of_group(const std::string& name) {
  const std::size_t slash = name.rfind('/');
  return slash == std::string::npos ? name : name.substr(0, slash);
}

Report build_report(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) {
    throw ConfigError(
        fmt::format("{}: not a directory (expected a campaign output directory "
                    "with runs.csv and summary.json)",
                    dir));
  }
  Report rep;
  rep.dir = dir;
  nlohmann::json summary;
  const std::string summary_path = (fs::path(dir) / "summary.json").string();
  const auto groups = read_groups(summary_path, summary);
  if (summary.contains("campaign")) {
    if (!summary["campaign"].is_string()) {
      throw ConfigError(fmt::format("{}: campaign: expected a string", summary_path));
    }
    rep.campaign = summary["campaign"].get<std::string>();
  }
  if (summary.contains("success_criteria")) rep.success_criteria = summary["success_criteria"];
  const std::string runs_path = (fs::path(dir) / "runs.csv").string();
  const std::vector<RunRecord> runs = read_runs_csv(runs_path);

  // Per group: the run values, checked against summary.json.
  std::vector<ReportGroup> per(groups.size());
  std::vector<std::array<std::vector<double>, kMetricNames.size()>> values(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    per[g].group = groups[g].first;
    per[g].setup = setup_of_group(groups[g].first);
    per[g].method = groups[g].second;
  }
  const std::size_t i_aborted = metric_index("aborted_landings");
  for (const RunRecord& r : runs) {
    if (r.group_index < 0 || static_cast<std::size_t>(r.group_index) >= groups.size() ||
        groups[static_cast<std::size_t>(r.group_index)].first != r.group) {
      throw ConfigError(
          fmt::format("{}: run {} of group '{}' (group_index {}) is not a group of {}", runs_path,
                      r.run_index, r.group, r.group_index, summary_path));
    }
    ReportGroup& g = per[static_cast<std::size_t>(r.group_index)];
    ++g.runs;
    if (outcome_rank(r.outcome) == kOutcomeOrder.size()) {
      std::string names;
      for (const char* o : kOutcomeOrder) {
        names += names.empty() ? "" : "|";
        names += o;
      }
      throw ConfigError(
          fmt::format("{}: run {} of group '{}': outcome: expected one of {}, got '{}'", runs_path,
                      r.run_index, r.group, names, r.outcome));
    }
    count_outcome(g.outcomes, r.outcome);
    g.successes += r.success ? 1 : 0;
    // A count: a value that is not a non-negative integer a run can reach is a malformed
    // runs.csv (std::lround of a huge value is undefined, and the sum could overflow).
    const double aborted = r.metrics[i_aborted];
    if (std::isfinite(aborted)) {
      if (aborted < 0.0 || aborted > kMaxAbortedLandings || std::floor(aborted) != aborted) {
        throw ConfigError(
            fmt::format("{}: run {} of group '{}': aborted_landings: expected an integer in [0, "
                        "{}], got {}",
                        runs_path, r.run_index, r.group, kMaxAbortedLandings, aborted));
      }
      g.aborted_landings += static_cast<long>(aborted);
    }
    if (const double b = r.metrics[metric_index("post_bounced")]; std::isfinite(b)) {
      auto flag = [&](std::string_view name) { return r.metrics[metric_index(name)] > 0.5; };
      ReportGroup::PostContact& pc = g.post;
      ++pc.judged;
      pc.bounced += flag("post_bounced");
      pc.tipped_over += flag("post_tipped_over");
      pc.slid_off += flag("post_slid_off");
      pc.hull_contact += flag("post_hull_contact");
      pc.water_contact += flag("post_water_contact");
      pc.settled += std::isfinite(r.metrics[metric_index("post_settle_time_s")]);
      const double bounce = r.metrics[metric_index("post_bounce_m")];
      if (std::isfinite(bounce)) pc.max_bounce_m = std::max(pc.max_bounce_m, bounce);
    }
    if (!r.touchdown) continue;
    ++g.touchdowns;
    for (std::size_t m = 0; m < kMetricNames.size(); ++m) {
      values[static_cast<std::size_t>(r.group_index)][m].push_back(r.metrics[m]);
    }
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    sort_outcomes(per[g].outcomes);
    auto stats = [&](std::string_view name) {
      return summarize_values(values[g][metric_index(name)]);
    };
    per[g].position_error_m = stats("position_error_m");
    per[g].landing_duration_s = stats("landing_duration_s");
    per[g].vertical_impact_velocity_mps = stats("vertical_impact_velocity_mps");
    per[g].roll_error_deg = stats("roll_error_deg");
    per[g].pitch_error_deg = stats("pitch_error_deg");
    per[g].post.settle_time_s = stats("post_settle_time_s");
    per[g].pad_estimate_error_m = stats("pad_estimate_error_m");
  }
  // Setups in the order of their first group; groups grouped by setup.
  for (const ReportGroup& g : per) {
    if (std::find(rep.setups.begin(), rep.setups.end(), g.setup) == rep.setups.end()) {
      rep.setups.push_back(g.setup);
    }
  }
  for (const std::string& s : rep.setups) {
    for (const ReportGroup& g : per) {
      if (g.setup == s) rep.groups.push_back(g);
    }
  }
  return rep;
}

std::string format_report_markdown(const Report& rep) {
  std::string out = fmt::format("## {}: landings per setup and method\n\n",
                                rep.campaign.empty() ? rep.dir : rep.campaign);
  out +=
      "| setup | method | runs | success rate | failures | aborted landings | position error "
      "mean [m] | position error std [m] | landing duration mean [s] | vertical impact mean "
      "[m/s] | vertical impact max [m/s] | roll error std [deg] | pitch error std [deg] |\n";
  out += "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ReportGroup& g : rep.groups) {
    out += fmt::format(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", g.setup, g.method,
        g.runs,
        std::isfinite(g.success_rate()) ? fmt::format("{:.0f} %", 100.0 * g.success_rate())
                                        : std::string("-"),
        g.failures(), g.aborted_landings, cell(g.position_error_m.mean, 3),
        cell(g.position_error_m.std, 3), cell(g.landing_duration_s.mean, 1),
        cell(g.vertical_impact_velocity_mps.mean, 2), cell(g.vertical_impact_velocity_mps.max, 2),
        cell(g.roll_error_deg.std, 2), cell(g.pitch_error_deg.std, 2));
  }
  out +=
      "\nSuccess rate and failures over all runs; aborted landings summed over all runs "
      "(LANDING -> FOLLOW fallbacks); the other columns over the runs that touched down "
      "(std: sample standard deviation; '-': no touchdown).\n";
  // Runs per outcome: a column per outcome any group had, in kOutcomeOrder.
  std::vector<std::pair<std::string, int>> seen;
  for (const ReportGroup& g : rep.groups) {
    for (const auto& [name, n] : g.outcomes) {
      for (int i = 0; i < n; ++i) count_outcome(seen, name);
    }
  }
  sort_outcomes(seen);
  out += "\n| setup | method | runs |";
  std::string rule = "|---|---|---:|";
  for (const auto& [name, n] : seen) {
    out += fmt::format(" {} |", name);
    rule += "---:|";
  }
  out += "\n" + rule + "\n";
  for (const ReportGroup& g : rep.groups) {
    out += fmt::format("| {} | {} | {} |", g.setup, g.method, g.runs);
    for (const auto& [name, n] : seen) out += fmt::format(" {} |", outcome_count(g, name));
    out += "\n";
  }
  out +=
      "\nRuns per outcome (the first failed criterion; safe_abort: the mission gave up and "
      "the UAV held safely, not a success).\n";
  // After the first deck contact: what the touchdown metrics alone do not see.
  bool any_post = false;
  for (const ReportGroup& g : rep.groups) any_post = any_post || g.post.judged > 0;
  if (any_post) {
    out +=
        "\n| setup | method | deck contacts | bounced | tipped over | slid off | hull later | "
        "water later | settled | settle time median [s] | largest bounce [m] | pad estimate "
        "error mean [m] |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const ReportGroup& g : rep.groups) {
      const ReportGroup::PostContact& pc = g.post;
      out +=
          fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", g.setup,
                      g.method, pc.judged, pc.bounced, pc.tipped_over, pc.slid_off, pc.hull_contact,
                      pc.water_contact, pc.settled, cell(pc.settle_time_s.median, 2),
                      pc.judged > 0 ? cell(pc.max_bounce_m, 3) : std::string("-"),
                      cell(g.pad_estimate_error_m.mean, 3));
    }
    out +=
        "\nAfter the first deck contact (judged to the end): each event counted whatever the "
        "outcome (a first contact that already failed may also bounce); settled: four feet on "
        "the pad, motors idle, not sliding, for the hold.\n";
  }
  if (rep.success_criteria.is_object() && rep.success_criteria.contains("rule") &&
      rep.success_criteria["rule"].is_string()) {
    out += fmt::format("Success: {}.\n", rep.success_criteria["rule"].get<std::string>());
  }
  return out;
}

namespace {
nlohmann::json outcomes_json(const ReportGroup& g) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [name, n] : g.outcomes) o[name] = n;
  return o;
}
}  // namespace

nlohmann::json report_json(const Report& rep) {
  nlohmann::json setups = nlohmann::json::array();
  for (const std::string& s : rep.setups) {
    nlohmann::json methods = nlohmann::json::array();
    for (const ReportGroup& g : rep.groups) {
      if (g.setup != s) continue;
      methods.push_back(
          {{"group", g.group},
           {"method", g.method},
           {"runs", g.runs},
           {"successes", g.successes},
           {"failures", g.failures()},
           {"success_rate", num(g.success_rate())},
           {"touchdowns", g.touchdowns},
           {"aborted_landings", g.aborted_landings},
           {"position_error_m", stat_json(g.position_error_m, "std")},
           {"landing_duration_s", stat_json(g.landing_duration_s, "std")},
           {"vertical_impact_velocity_mps", stat_json(g.vertical_impact_velocity_mps, "max")},
           {"roll_error_deg", stat_json(g.roll_error_deg, "std")},
           {"pitch_error_deg", stat_json(g.pitch_error_deg, "std")},
           {"outcomes", outcomes_json(g)},
           {"post_contact",
            {{"judged", g.post.judged},
             {"bounced", g.post.bounced},
             {"tipped_over", g.post.tipped_over},
             {"slid_off", g.post.slid_off},
             {"hull_contact", g.post.hull_contact},
             {"water_contact", g.post.water_contact},
             {"settled", g.post.settled},
             {"max_bounce_m", g.post.max_bounce_m},
             {"settle_time_s", stat_json(g.post.settle_time_s, "max")}}},
           {"pad_estimate_error_m", stat_json(g.pad_estimate_error_m, "max")}});
    }
    setups.push_back({{"setup", s}, {"methods", methods}});
  }
  return {{"schema", "deckland.report.v1"},
          {"campaign", rep.campaign},
          {"dir", rep.dir},
          {"success_criteria", rep.success_criteria},
          {"setups", setups}};
}

}  // namespace deckland::app
