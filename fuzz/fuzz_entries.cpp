#include "fuzz_entries.hpp"

#include <cxxabi.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <typeinfo>
#include <vector>

#include "deckland/app/campaign.hpp"
#include "deckland/app/campaign_io.hpp"
#include "deckland/app/report.hpp"
#include "deckland/app/scenario_loader.hpp"
#include "deckland/app/yaml_config.hpp"
#include "replay_landing.hpp"  // src/app/, the deck CSV reader of mpc-replay

namespace deckland::fuzz {
namespace {

namespace fs = std::filesystem;

/// The per-process scratch directory, removed when the process exits normally.
class ScratchDir {
 public:
  ScratchDir()
      : path_(fs::temp_directory_path() / ("deckland-fuzz-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const fs::path& scratch() {
  static const ScratchDir dir;
  return dir.path();
}

/// A subdirectory of the scratch directory, made on first use.
fs::path subdir(const char* name) {
  const fs::path d = scratch() / name;
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) {
    std::fprintf(stderr, "deckland fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

fs::path source_path(const char* rel) {
  return fs::path(DECKLAND_SOURCE_DIR) / rel;
}

/// Runs `read`, and turns the expected errors into a rejection.
template <class F>
Outcome classify(F&& read) {
  try {
    read();
    return {true, ""};
  } catch (const app::ConfigError& e) {
    return {false, e.what()};
  } catch (const std::invalid_argument& e) {
    return {false, e.what()};
  } catch (const std::runtime_error& e) {
    // A plain runtime_error is a clear error of ours; its subclasses from other libraries
    // (YAML::Exception, std::filesystem::filesystem_error, ...) are not.
    if (typeid(e) != typeid(std::runtime_error)) throw;
    return {false, e.what()};
  }
}

std::string demangle(const char* name) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> d(abi::__cxa_demangle(name, nullptr, nullptr, &status),
                                           std::free);
  return status == 0 && d ? std::string(d.get()) : std::string(name);
}

/// Keeps a value alive against the optimiser.
template <class T>
void consume(const T& v) {
  static volatile std::size_t sink = 0;
  sink = sink + sizeof(v);
}

/// Runs every step, each on its own so that one step's expected error does not hide what the
/// next step does with the same input; rejected with the first step's error.
template <class... F>
Outcome each_of(F&&... steps) {
  Outcome out{true, ""};
  const auto step = [&out](auto&& f) {
    Outcome o = classify(f);
    if (out.accepted && !o.accepted) out = std::move(o);
  };
  (step(steps), ...);
  return out;
}

/// `deckland report` (both formats) on a campaign output directory.
void report(const fs::path& dir) {
  const app::Report rep = app::build_report(dir.string());
  consume(app::format_report_markdown(rep).size());
  consume(app::report_json(rep).dump().size());
}

/// `deckland merge` of that one directory.
void merge(const fs::path& dir) {
  consume(app::merge_campaign_dirs({dir.string()}, (dir / "merged").string()).dump().size());
}

}  // namespace

Outcome scenario(std::string_view input) {
  app::ScenarioSource src;
  src.path = "fuzz.yaml";
  src.text = std::string(input);
  std::size_t start = 0;
  while (start < input.size()) {
    std::size_t end = input.find('\n', start);
    if (end == std::string_view::npos) end = input.size();
    const std::string_view line = input.substr(start, end - start);
    constexpr std::string_view kSet = "#set ";
    if (line.substr(0, kSet.size()) == kSet) {
      src.overrides.push_back({std::string(line.substr(kSet.size())), ""});
    }
    start = end + 1;
  }
  return classify([&] {
    const app::LoadedScenario loaded = app::load_scenario(src);
    consume(app::scenario_to_json(loaded.scenario).dump().size());
    consume(app::success_criteria_json(loaded.scenario).dump().size());
  });
}

Outcome campaign(std::string_view input) {
  static const fs::path dir = [] {
    const fs::path d = subdir("campaign");
    for (const char* rel : {"scenarios", "scenarios/paper"}) {
      for (const auto& e : fs::directory_iterator(source_path(rel))) {
        if (e.is_regular_file() && e.path().extension() == ".yaml") {
          fs::copy_file(e.path(), d / e.path().filename(), fs::copy_options::overwrite_existing);
        }
      }
    }
    return d;
  }();
  const fs::path path = dir / "fuzz-campaign.yaml";
  write_file(path, input);
  return classify([&] {
    const app::CampaignSpec spec = app::load_campaign(path.string());
    consume(spec.total_runs());
  });
}

Outcome deck_csv(std::string_view input) {
  const fs::path path = subdir("deck") / "deck.csv";
  write_file(path, input);
  return classify([&] {
    const app::DeckRecording deck = app::load_deck_csv(path.string());
    const double t0 = deck.t.front(), t1 = deck.t.back();
    double sum = 0.0;
    for (const double t :
         {t0 - 1.0, t0, t0 + 0.37 * deck.dt, 0.5 * (t0 + t1), t1 - 0.05, t1, t1 + 1.0}) {
      sum += deck.at(t).sum();
    }
    consume(sum);
  });
}

Outcome runs_csv(std::string_view input) {
  static const fs::path dir = [] {
    const fs::path d = subdir("runs");
    fs::copy_file(source_path("fuzz/corpus/summary_json/tiny-summary.json"), d / "summary.json",
                  fs::copy_options::overwrite_existing);
    return d;
  }();
  write_file(dir / "runs.csv", input);
  return each_of([&] { consume(app::read_runs_csv((dir / "runs.csv").string()).size()); },
                 [&] { report(dir); }, [&] { merge(dir); });
}

Outcome summary_json(std::string_view input) {
  static const fs::path dir = [] {
    const fs::path d = subdir("summary");
    fs::copy_file(source_path("fuzz/corpus/runs_csv/tiny-runs.csv"), d / "runs.csv",
                  fs::copy_options::overwrite_existing);
    return d;
  }();
  write_file(dir / "summary.json", input);
  return each_of(
      [&] { consume(app::read_campaign_meta((dir / "summary.json").string()).groups.size()); },
      [&] { report(dir); }, [&] { merge(dir); });
}

std::span<const Target> targets() {
  static constexpr std::array<Target, 6> kTargets = {{{"scenario", &scenario, true},
                                                      {"campaign", &campaign, true},
                                                      {"deck_csv", &deck_csv, true},
                                                      {"runs_csv", &runs_csv, true},
                                                      {"summary_json", &summary_json, true},
                                                      {"ros_messages", &ros_messages, false}}};
  return kTargets;
}

int run_guarded(Outcome (*run)(std::string_view input), const std::uint8_t* data,
                std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  try {
    const Outcome o = run(input);
    static const bool verbose = std::getenv("DECKLAND_FUZZ_VERBOSE") != nullptr;
    if (verbose) {
      std::fprintf(stderr, "deckland fuzz: %s%s\n",
                   o.accepted ? "accepted" : "rejected: ", o.error.c_str());
    }
    if (!o.accepted && o.error.empty()) {
      std::fprintf(stderr, "deckland fuzz: input rejected without an error message\n");
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deckland fuzz: unexpected exception %s: %s\n",
                 demangle(typeid(e).name()).c_str(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "deckland fuzz: unexpected exception of a type not from std::exception\n");
    std::abort();
  }
  return 0;
}

}  // namespace deckland::fuzz
