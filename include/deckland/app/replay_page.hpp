#pragma once
/// @file
/// The self-contained HTML replay of one run (`deckland replay DIR --html FILE`, README
/// "Replay"): run.json, trace.csv and plan.csv of a run directory (the Gerstner components
/// of the run's sea are run.json's "waves"), and Debian's three.js (libjs-three, r111) inlined into
/// one page that needs no network. The viewer itself is tools/replay/viewer.{html,js}.

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "deckland/sea/wave_field.hpp"

namespace deckland::app {

/// Debian's three.js (package libjs-three) and its OrbitControls (examples/js, UMD).
inline constexpr std::string_view kDebianThreeJs = "/usr/share/javascript/three/three.min.js";
inline constexpr std::string_view kDebianOrbitControlsJs =
    "/usr/share/javascript/three/examples/js/controls/OrbitControls.js";

/// The sea of a run as run.json's "waves" holds it: the components the world used
/// (simulate's waves_json of World::waves()) and the ramp.
struct RunSea {
  std::vector<sea::WaveComponent> components;
  double ramp_s = 0.0;
  double ramp_start_s = 0.0;  ///< the ramp begins here (the boat's history start) [s]
};
/// @throws ConfigError naming `source` for a missing "waves" (a run.json of an older
///         deckland: the message says to run deckland simulate again) or a malformed key.
RunSea run_sea(const nlohmann::json& run, const std::string& source);

/// The page's data: run metadata and metrics, the wave components (run.json "waves"),
/// the boat and UAV geometry, the trace columns the viewer needs (at most `max_rate_hz`
/// rows per second; rows are kept whole, the touchdown row always) and the planned
/// horizons of plan.csv (at most `max_rate_hz` plans per second). `trace_csv` and
/// `plan_csv` are the files' text.
/// @throws ConfigError naming the source for a malformed trace (missing columns, short
///         rows, non-increasing time), a malformed plan.csv (header, blocks of
///         mpc::kHorizon rows k = 0.., time order) or run.json without waves.
nlohmann::json replay_data(const nlohmann::json& run, const std::string& run_source,
                           const std::string& trace_csv, const std::string& trace_source,
                           const std::string& plan_csv, const std::string& plan_source,
                           double max_rate_hz);

/// JavaScript source safe inside an HTML <script> element: "</script" (any case) becomes
/// "<\/script" and "<!--" becomes "<\!--" (the same program inside strings and regular
/// expressions; three.js and OrbitControls r111 contain neither).
std::string script_safe(std::string_view text);

/// JSON text safe inside <script type="application/json">: every '<' becomes \u003c.
std::string json_script_safe(const nlohmann::json& data);

/// Fills the viewer template's placeholders (@TITLE@, @THREE_JS@, @ORBIT_JS@, @DATA@,
/// @VIEWER_JS@; each must appear exactly once).
/// @throws std::runtime_error if a placeholder is missing or repeated.
std::string build_replay_html(std::string_view page_template, std::string_view viewer_js,
                              std::string_view three_js, std::string_view orbit_js,
                              const nlohmann::json& data);

}  // namespace deckland::app
