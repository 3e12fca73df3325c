/// `deckland campaign CAMPAIGN.yaml [--runs N] [--jobs J] [--shard K/N] [--out DIR]
/// [--seed N] [--timing-repeats K]`: Monte Carlo landings; writes DIR/runs.csv and DIR/summary.json
/// (README "Campaigns").
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "deckland/app/campaign.hpp"
#include "deckland/app/commands.hpp"

namespace deckland::app {

void add_campaign_command(CLI::App& app) {
  struct Options {
    std::string campaign;
    std::optional<int> runs;
    int jobs = 0;
    std::string shard;
    std::string out = "out/campaign";
    std::optional<std::uint64_t> seed;
    bool quiet = false;
    int timing_repeats = 1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("campaign", "Run a Monte Carlo campaign of landings");
  cmd->add_option("campaign", opt->campaign, "Campaign YAML file")->required();
  cmd->add_option("--runs", opt->runs, "Runs of every group (overrides the file)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--jobs", opt->jobs, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--shard", opt->shard,
                  "Run only shard K of N (runs whose global index is K-1 mod N), e.g. 2/8");
  cmd->add_option("--out", opt->out, "Output directory for runs.csv and summary.json");
  cmd->add_option("--seed", opt->seed, "Campaign seed (overrides the file)");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  cmd->add_option("--timing-repeats", opt->timing_repeats,
                  "Fly each run this many times (the same landing) and keep the timings of the "
                  "flight with the lowest on-board cycle maximum")
      ->check(CLI::Range(1, 10));
  cmd->callback([opt] {
    CampaignOptions o;
    o.jobs = opt->jobs > 0 ? opt->jobs
                           : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    if (!opt->shard.empty()) {
      o.shard = parse_shard(opt->shard);
      o.sharded = true;
    }
    o.out_dir = opt->out;
    o.progress = !opt->quiet;
    o.timing_repeats = opt->timing_repeats;
    const CampaignSpec spec = load_campaign(opt->campaign, opt->runs, opt->seed);
    const nlohmann::json summary = run_campaign(spec, o);
    fmt::print("{}", format_campaign_table(summary));
    fmt::print("-> {}/runs.csv, {}/summary.json\n", o.out_dir, o.out_dir);
  });
}

}  // namespace deckland::app
