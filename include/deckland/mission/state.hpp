#pragma once
/// @file
/// States, phases and transition reasons of the landing state machine (paper §4.2, Fig. 3;
/// DESIGN.md §5).

#include <cstdint>
#include <string_view>

namespace deckland::mission {

/// The states of Fig. 3, plus the two states the fallbacks need (Climb and Aborted).
enum class State : std::uint8_t {
  kIdle,            ///< landing algorithm not engaged; the flight stack holds the UAV
  kGetAltitude,     ///< NAVIGATION: climb or descend to the approach altitude h_a
  kApproach,        ///< NAVIGATION: fly to the USV (GNSS over the link) at h_a
  kTracking,        ///< FOLLOW: final approach over the deck to the tracking altitude h_t
  kTrackingStable,  ///< FOLLOW: stable above the pad, waiting for the landing conditions
  kDescent,         ///< LANDING: descend toward the deck at v_la
  kFlare,           ///< LANDING: FAA flare at v_fa, matching the deck attitude
  kLanded,          ///< LANDING, terminal: touchdown detected, motors off
  kClimb,           ///< minimum-altitude guard: climb straight up to a safe height
  kAborted,         ///< terminal: mission timeout or too many aborted landings
};

/// The phases of Fig. 3. Idle and Aborted belong to none (the planner is not engaged).
enum class Phase : std::uint8_t {
  kNone,
  kNavigation,  ///< Get altitude, Approach, and the min-altitude Climb (point references)
  kFollow,      ///< Tracking, Tracking stable
  kLanding,     ///< Descent, Flare, Landed
};

/// Why a transition happened. Each Fig. 3 guard has a "met" reason and, where the figure
/// or DESIGN.md §5 has a fallback, a "failed" reason.
enum class Reason : std::uint8_t {
  kUavReady,                ///< Idle -> Get altitude: requested, flying, USV link data fresh
  kUavNotReady,             ///< -> Idle: not flying or no fresh USV link data
  kLandingCancelled,        ///< -> Idle: the caller withdrew the landing request
  kAltitudeReached,         ///< Get altitude -> Approach
  kAltitudeLost,            ///< Approach/FOLLOW -> Get altitude (cascade of Fig. 3)
  kUsvVisible,              ///< Approach -> Tracking: visual estimate acquired
  kUsvLost,                 ///< FOLLOW -> NAVIGATION: visual estimate lost for too long
  kStableAbove,             ///< Tracking -> Tracking stable
  kNotStableAbove,          ///< Tracking stable -> Tracking (debounced, with hysteresis)
  kLandingConditions,       ///< Tracking stable -> Descent: all landing conditions held
  kPadTooFar,               ///< Descent -> Tracking: horizontal distance to the pad
  kPredictionInfeasible,    ///< Descent -> Tracking: predicted USV motion not feasible
  kCovarianceTooLarge,      ///< Descent/Flare -> Tracking: pad position covariance
  kMeasurementTimeout,      ///< Descent -> Tracking: no new visual measurement
  kFlareHeightReached,      ///< Descent -> Flare
  kAboveFlareHeight,        ///< Flare -> Descent: the deck fell away (hysteresis)
  kPadMissed,               ///< Flare -> Tracking: horizontal error beyond the pad
  kPadLost,                 ///< Flare -> Tracking: no new visual measurement
  kTouchdown,               ///< Flare -> Landed
  kBelowMinAltitude,        ///< -> Climb: below the safe height above the water
  kSafeAltitudeRegained,    ///< Climb -> Tracking / Get altitude / Idle
  kMissionTimeout,          ///< -> Aborted
  kTooManyAbortedLandings,  ///< -> Aborted
  kUsvNotFound,             ///< Approach -> Aborted: over the boat, and no visual for too long
};

/// The phase a state belongs to (Fig. 3).
constexpr Phase phase_of(State s) {
  switch (s) {
    case State::kGetAltitude:
    case State::kApproach:
    case State::kClimb:
      return Phase::kNavigation;
    case State::kTracking:
    case State::kTrackingStable:
      return Phase::kFollow;
    case State::kDescent:
    case State::kFlare:
    case State::kLanded:
      return Phase::kLanding;
    case State::kIdle:
    case State::kAborted:
      break;
  }
  return Phase::kNone;
}

/// Landed and Aborted are final: update() never leaves them (reset() does).
constexpr bool is_terminal(State s) {
  return s == State::kLanded || s == State::kAborted;
}

/// Stable snake_case names for logs, traces and JSON ("get_altitude", "tracking_stable", ...).
std::string_view to_string(State s);
/// "none", "NAVIGATION", "FOLLOW", "LANDING" (the paper's spelling).
std::string_view to_string(Phase p);
/// snake_case names ("landing_conditions", "pad_missed", ...).
std::string_view to_string(Reason r);

}  // namespace deckland::mission
