#pragma once
/// @file
/// The entry points shared by the libFuzzer targets (fuzz/*_fuzz.cpp) and the fuzz-regression
/// test (fuzz/fuzz_regression_test.cpp). Each feeds one input to one of the app's readers the
/// way the CLI does, then runs the reader's consumers on what it read; ros_messages feeds
/// decoded messages to the ROS nodes' facade instead (README "Fuzzing and sanitizers").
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

/// ROS-shaped messages through the facade's on-board stack (ros_facade::Stack, as
/// deckland_node feeds it) and through its conversions (src/ros_facade/convert.hpp) in both
/// directions; the input's encoding is described in ros_messages_entry.cpp. Rejected when a
/// message is refused at arrival (the error names the first and its verdict); a verdict
/// outside the defined ones, a Stack whose verdict differs from its conversion's, verdict
/// counts that do not add up to the messages, a cycle without a status or a new plan with
/// non-finite samples throw std::logic_error (a finding, as is any exception).
Outcome ros_messages(std::string_view input);

struct Target {
  const char* name;  ///< as in fuzz/corpus/<name>/ and fuzz/regressions/<name>/
  Outcome (*run)(std::string_view input);
  /// Whether each input of fuzz/regressions/<name>/ must be rejected (the readers: a
  /// finding's input is a malformed file) or only run through without an exception
  /// (ros_messages: a message sequence is not rejected as a whole, its messages are).
  bool regressions_rejected = true;
};
/// Every target.
std::span<const Target> targets();

/// libFuzzer's LLVMFuzzerTestOneInput body: runs `run` on the input and aborts, naming the
/// exception's type and message, when an unexpected exception escapes or an input is rejected
/// without a message. With DECKLAND_FUZZ_VERBOSE set, prints whether each input was accepted,
/// or the error that rejected it (to triage an input: `<target>_fuzz FILE`).
int run_guarded(Outcome (*run)(std::string_view input), const std::uint8_t* data, std::size_t size);

}  // namespace deckland::fuzz
