#include "deckland/estimation/wave_encounter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace deckland::estimation {
namespace {

WaveIdResult directional_result() {
  WaveIdResult r;
  r.valid = true;
  r.directional = true;
  r.peaks = 2;
  r.frequencies.omega_radps = {1.5, 1.0, 0.0};
  r.direction_rad = {-0.4, 0.4, 0.0};
  return r;
}

TEST(WaveEncounterTracker, FollowsTheBoatsMeanVelocity) {
  WaveEncounterTracker t({5.0, 0.3, 9.81}, WaveFrequencies{{1.5, 1.0, 0.0}});
  t.reset_velocity({2.0, 0.0});
  t.identified(directional_result(), WaveFrequencies{{1.5, 1.0, 0.0}});
  ASSERT_TRUE(t.directional());
  // Slots go by the frequency met now: 1.5 rad/s is met at 1.08 (nearest the slot at 1.0)
  // and 1.0 rad/s at 0.81, so they swap.
  EXPECT_EQ(t.intrinsic().omega_radps[1], 1.5);
  EXPECT_EQ(t.intrinsic().omega_radps[0], 1.0);
  WaveFrequencies e = t.encounter();
  EXPECT_NEAR(e.omega_radps[1], encounter_frequency(1.5, -0.4, {2.0, 0.0}, 9.81), 1e-12);
  EXPECT_NEAR(e.omega_radps[0], encounter_frequency(1.0, 0.4, {2.0, 0.0}, 9.81), 1e-12);
  EXPECT_EQ(e.omega_radps[2], 0.0);
  // A turn to +y: the low-pass reaches the new velocity after a few time constants.
  for (int k = 0; k < 5000; ++k) t.observe_velocity({0.0, 2.0}, 0.01);  // 10 tau
  e = t.encounter();
  EXPECT_NEAR(e.omega_radps[1], encounter_frequency(1.5, -0.4, {0.0, 2.0}, 9.81), 1e-3);
  EXPECT_NEAR(t.mean_velocity().y(), 2.0, 1e-2);
  // Non-finite velocities are ignored.
  t.observe_velocity({std::nan(""), 0.0}, 0.01);
  EXPECT_TRUE(t.mean_velocity().allFinite());
}

TEST(WaveEncounterTracker, PeaksKeepTheirSlots) {
  // The slots run 1.0 and 1.5 in the other order: each peak goes to the slot whose
  // current frequency is nearest to the peak's encounter frequency.
  WaveEncounterTracker t({5.0, 0.3, 9.81}, WaveFrequencies{{0.0, 1.0, 1.5}});
  t.identified(directional_result(), WaveFrequencies{{0.0, 1.0, 1.5}});
  EXPECT_EQ(t.intrinsic().omega_radps[2], 1.5);
  EXPECT_EQ(t.intrinsic().omega_radps[1], 1.0);
  EXPECT_EQ(t.direction_rad()[2], -0.4);
  EXPECT_EQ(t.encounter().omega_radps[0], 0.0);
  t.set_fixed(WaveFrequencies{{0.9, 0.0, 0.0}});
  EXPECT_FALSE(t.directional());
  EXPECT_EQ(t.encounter().omega_radps[0], 0.9);
}

TEST(WaveEncounterTracker, KeepsEncounterFrequenciesAboveTheFloor) {
  // A following sea at the waves' speed: the component is met at ~0 rad/s.
  WaveEncounterTracker t({5.0, 0.3, 9.81}, WaveFrequencies{{1.0, 0.0, 0.0}});
  t.reset_velocity({9.81, 0.0});
  WaveIdResult r = directional_result();
  r.frequencies.omega_radps = {1.0, 0.0, 0.0};
  r.direction_rad = {0.0, 0.0, 0.0};
  r.peaks = 1;
  t.identified(r, WaveFrequencies{{1.0, 0.0, 0.0}});
  EXPECT_NEAR(t.encounter().omega_radps[0], 0.3, 1e-12);
  EXPECT_THROW(WaveEncounterTracker({0.0, 0.3, 9.81}, WaveFrequencies{}), std::invalid_argument);
}

}  // namespace
}  // namespace deckland::estimation
