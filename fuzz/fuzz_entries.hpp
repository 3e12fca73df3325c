#pragma once
/// @file
/// The entry points shared by the libFuzzer targets (fuzz/*_fuzz.cpp) and the fuzz-regression
/// test (fuzz/fuzz_regression_test.cpp). Each feeds one input to one of the app's readers the
/// way the CLI does, then runs the reader's consumers on what it read (README "Fuzzing and
/// sanitizers").
///
/// An input is either accepted or rejected with an expected error: app::ConfigError,
/// std::invalid_argument, or a plain std::runtime_error, each with a message. Any other
/// exception (yaml-cpp's, nlohmann::json's, std::out_of_range, ...) propagates: like a crash,
/// a sanitizer report or a hang, it is a finding.
///
/// Readers that take a path get the input in a file of a per-process directory,
/// /tmp/deckland-fuzz-<pid>/ (removed at exit).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace deckland::fuzz {

/// What a reader did with one input.
struct Outcome {
  bool accepted = false;  ///< read, and its consumers ran, without an error
  std::string error;      ///< the expected error's message when rejected
};

/// The scenario loader (app::load_scenario on an app::ScenarioSource, as `deckland simulate`):
/// the input is the scenario YAML; each line "#set key=value" (a YAML comment) is also a
/// --set override. Then the run.json echo (scenario_to_json, success_criteria_json).
Outcome scenario(std::string_view input);
/// The campaign loader (app::load_campaign): the input is the campaign file, in a directory
/// holding copies of scenarios/*.yaml and scenarios/paper/*.yaml for its groups.
Outcome campaign(std::string_view input);
/// The deck CSV reader of mpc-replay (app::load_deck_csv), then the recording's
/// interpolation (DeckRecording::at) before, inside and after it.
Outcome deck_csv(std::string_view input);
/// The runs.csv reader (app::read_runs_csv), `deckland report` and `deckland merge`, each on its
/// own, on a directory with this runs.csv and fuzz/corpus/summary_json/tiny-summary.json.
Outcome runs_csv(std::string_view input);
/// The summary.json reader (app::read_campaign_meta), `deckland report` and `deckland merge`,
/// each on its own, on a directory with this summary.json and fuzz/corpus/runs_csv/tiny-runs.csv.
Outcome summary_json(std::string_view input);

struct Target {
  const char* name;  ///< as in fuzz/corpus/<name>/ and fuzz/regressions/<name>/
  Outcome (*run)(std::string_view input);
};
/// Every target.
std::span<const Target> targets();

/// libFuzzer's LLVMFuzzerTestOneInput body: runs `run` on the input and aborts, naming the
/// exception's type and message, when an unexpected exception escapes or an input is rejected
/// without a message. With DECKLAND_FUZZ_VERBOSE set, prints whether each input was accepted,
/// or the error that rejected it (to triage an input: `<target>_fuzz FILE`).
int run_guarded(Outcome (*run)(std::string_view input), const std::uint8_t* data, std::size_t size);

}  // namespace deckland::fuzz
