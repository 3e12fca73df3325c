#pragma once
/// @file
/// Touchdown timing (issue 15 item 3; our addition: neither the paper nor MPC-NE has it).
///
/// MPC-FAA aligns the UAV with whatever the deck is doing at touchdown; MPC-NE waits for a
/// quiet deck. This does both: during Descent the pilot may hold the approach guide at a
/// hold height (above the cameras' blind zone, so the pad stays measured while it waits)
/// and release it so that the guide's touchdown falls where the predicted deck is
/// quietest. The alignment is untouched: the FAA weights and the tilt-consistent reference
/// act as before once the guide goes on.
///
/// The decision, every cycle in Descent until released (TouchdownTimer::update):
///  - T_go: the guide's time to touchdown from the feet's present height and rate without
///    a hold (approach_guide_time_to_touchdown). Released now, the touchdown is at t + T_go;
///  - the candidates: touchdown at t + T_go + delay, delay in [0, the wait left] on the
///    prediction's 0.1 s grid; the wait left is max_wait_s less the wait so far, how much
///    later t + T_go now falls than at the Descent's first decision (the guide alone keeps it
///    in place; only the hold moves it);
///  - the cost of a touchdown at time tau: c(tau) = (w_tilt(tau) / rms w_tilt)^2 +
///    (v_heave(tau) / rms v_heave)^2 + tilt_weight (theta(tau) / rms theta)^2 +
///    wait_cost_per_s * delay, with w_tilt the norm of the deck's roll and pitch rates,
///    v_heave the pad's vertical velocity and theta its tilt about the window's mean, each
///    normalised by its RMS over the predicted window (the terms weigh alike in any sea);
///  - go when the best candidate is the first one (delay < one grid step), or when no wait
///    is left. A go is final once the UAV is at the hold (at_hold: within the guide's
///    braking distance of it); above that a hold changes nothing yet, and the choice is
///    made again every cycle with a nearer prediction. Once released it stays released
///    until the next Descent.

#include <limits>
#include <span>

#include "deckland/math/euler_state.hpp"
#include "deckland/mission/landing_profile.hpp"
#include "deckland/planner/approach_guide.hpp"  // approach_guide_time_to_touchdown

namespace deckland::planner {

struct TouchdownTimingParams {
  bool enabled = false;
  /// The longest hold [s]: half the longest wave period of Table 2's seas that matter here
  /// (T = 5 s): within half a period the deck's tilt rate and heave velocity pass a minimum.
  double max_wait_s = 2.5;
  /// The hold's height: the feet above the deck [m]. The 1 m tag leaves the camera's view
  /// below ~1.3 m of the CoG (mission::LandingProfile::flare_height_m's comment), so the
  /// hold keeps the CoG at 1.5 m: 1.35 m of the feet with the 0.15 m gear.
  double hold_feet_height_m = 1.35;
  /// The price of waiting, in units of the normalised cost per second of delay: 0.5 trades
  /// a touchdown at an average deck (cost ~3) for one at a still deck against 6 s of wait,
  /// so the timing waits only for a clearly quieter moment. Chosen at campaign seed 77
  /// among 0.1, 0.2 and 0.5 (touchdown-timing-tuning.yaml): 0.5 had the smaller roll std on
  /// both setups and the shorter landings.
  double wait_cost_per_s = 0.5;
  /// The weight of the deck's tilt itself (about the window's mean) beside its tilt rate
  /// and heave velocity. Not in the statement, which names the two rates: where a
  /// sinusoidal roll's rate is zero its angle is at its extreme, and the UAV has the most
  /// to align with. Measured at campaign seed 77 (touchdown-timing-tuning.yaml): with the
  /// rates alone, roll error std 1.07 -> 1.14 deg on drift-moderate and 3.12 -> 7.30 deg on
  /// (0.8, 5). With it the cost marks a quiet deck (small angle and small rates: the lull
  /// between two wave groups), what MPC-NE waits for; (0.8, 5) still gave 7.0 deg, one landing
  /// that tipped over dominating (README "Touchdown timing": the timing stays off).
  double tilt_weight = 1.0;

  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

/// The predicted deck motion the timing reads: the pad at t0 + (k + 1) step_s.
struct DeckMotionWindow {
  double t0_s = std::numeric_limits<double>::quiet_NaN();
  double step_s = 0.1;
  std::span<const math::EulerState> pad{};
};

/// What update() decided.
struct TimingDecision {
  bool hold = false;  ///< hold the guide at the hold height this cycle
  double t_touchdown_s = std::numeric_limits<double>::quiet_NaN();  ///< the chosen one
  double delay_s = 0.0;  ///< the chosen touchdown's delay against T_go
  double cost_now = std::numeric_limits<double>::quiet_NaN();  ///< c at t + T_go
  double cost_best = std::numeric_limits<double>::quiet_NaN();
};

class TouchdownTimer {
 public:
  /// @throws std::invalid_argument for invalid parameters.
  explicit TouchdownTimer(const TouchdownTimingParams& params);

  /// Forgets the Descent (a new one starts unreleased).
  void reset();
  /// One Descent cycle at time t_s: T_go is approach_guide_time_to_touchdown of the feet's
  /// present state; `deck` must reach at least t_s + T_go + the wait left (the candidates
  /// beyond it are not considered). Without a usable window (non-finite T_go, no samples)
  /// the guide is released: the timing never holds a landing on a guess. at_hold: the UAV
  /// is where a hold acts (within the guide's braking distance of it): a go is then final.
  TimingDecision update(double t_s, double t_go_s, const DeckMotionWindow& deck,
                        bool at_hold = true);

  bool released() const { return released_; }
  /// How much the hold has delayed this Descent's touchdown so far [s].
  double waited_s() const { return waited_s_; }
  /// The prediction needed beyond T_go [s] (the wait left).
  double wait_left_s() const;
  const TouchdownTimingParams& params() const { return params_; }

 private:
  TouchdownTimingParams params_;
  bool released_ = false;
  double waited_s_ = 0.0;
  double t_first_touchdown_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace deckland::planner
