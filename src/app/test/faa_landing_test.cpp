// The paper's main claim in the closed loop (issue 14): with Forcing Attitude Alignment the UAV
// touches down with a smaller roll and pitch error against the deck than without it, on a few
// seeds of a Moderate sea (the comparison's a0.5-T5 setup, landing phase only). Seeds 31-36,
// which no campaign uses and no parameter was chosen on.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "deckland/app/scenario_loader.hpp"
#include "deckland/sim/world.hpp"

namespace deckland::app {
namespace {

namespace fs = std::filesystem;

struct TouchdownRms {
  double roll_deg = 0.0, pitch_deg = 0.0;
  int touchdowns = 0;
};

TouchdownRms touchdown_rms(const std::string& method) {
  TouchdownRms out;
  double sr = 0.0, sp = 0.0;
  for (std::uint64_t seed = 31; seed <= 36; ++seed) {
    const LoadedScenario loaded = load_scenario_file(
        (fs::path(DECKLAND_SOURCE_DIR) / "scenarios/paper/comparison-landing.yaml").string(),
        {"method=" + method, "sea.amplitude_m=0.5", "sea.period_s=5"}, seed);
    const sim::RunResult r = sim::run_landing(loaded.scenario, loaded.seed);
    if (!r.touchdown) continue;
    sr += r.metrics.roll_error_deg * r.metrics.roll_error_deg;
    sp += r.metrics.pitch_error_deg * r.metrics.pitch_error_deg;
    ++out.touchdowns;
  }
  out.roll_deg = std::sqrt(sr / out.touchdowns);
  out.pitch_deg = std::sqrt(sp / out.touchdowns);
  return out;
}

TEST(FaaLanding, AlignsRollAndPitchBetterThanNoFaaInAModerateSea) {
  const TouchdownRms faa = touchdown_rms("mpc-faa");
  const TouchdownRms nofaa = touchdown_rms("mpc-nofaa");
  ASSERT_GE(faa.touchdowns, 5);
  ASSERT_GE(nofaa.touchdowns, 5);
  // Measured: FAA roll / pitch RMS 1.68 / 1.11 deg against no-FAA 4.44 / 2.97 deg.
  EXPECT_LT(faa.roll_deg, nofaa.roll_deg) << faa.roll_deg << " vs " << nofaa.roll_deg;
  EXPECT_LT(faa.pitch_deg, nofaa.pitch_deg) << faa.pitch_deg << " vs " << nofaa.pitch_deg;
  EXPECT_LT(std::hypot(faa.roll_deg, faa.pitch_deg),
            0.75 * std::hypot(nofaa.roll_deg, nofaa.pitch_deg));
}

}  // namespace
}  // namespace deckland::app
