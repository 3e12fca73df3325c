#include "deckland/mission/state.hpp"

namespace deckland::mission {

std::string_view to_string(State s) {
  switch (s) {
    case State::kIdle:
      return "idle";
    case State::kGetAltitude:
      return "get_altitude";
    case State::kApproach:
      return "approach";
    case State::kTracking:
      return "tracking";
    case State::kTrackingStable:
      return "tracking_stable";
    case State::kDescent:
      return "descent";
    case State::kFlare:
      return "flare";
    case State::kLanded:
      return "landed";
    case State::kClimb:
      return "climb";
    case State::kAborted:
      return "aborted";
  }
  return "unknown";
}

std::string_view to_string(Phase p) {
  switch (p) {
    case Phase::kNone:
      return "none";
    case Phase::kNavigation:
      return "NAVIGATION";
    case Phase::kFollow:
      return "FOLLOW";
    case Phase::kLanding:
      return "LANDING";
  }
  return "unknown";
}

std::string_view to_string(Reason r) {
  switch (r) {
    case Reason::kUavReady:
      return "uav_ready";
    case Reason::kUavNotReady:
      return "uav_not_ready";
    case Reason::kLandingCancelled:
      return "landing_cancelled";
    case Reason::kAltitudeReached:
      return "altitude_reached";
    case Reason::kAltitudeLost:
      return "altitude_lost";
    case Reason::kUsvVisible:
      return "usv_visible";
    case Reason::kUsvLost:
      return "usv_lost";
    case Reason::kStableAbove:
      return "stable_above";
    case Reason::kNotStableAbove:
      return "not_stable_above";
    case Reason::kLandingConditions:
      return "landing_conditions";
    case Reason::kPadTooFar:
      return "pad_too_far";
    case Reason::kPredictionInfeasible:
      return "prediction_infeasible";
    case Reason::kCovarianceTooLarge:
      return "covariance_too_large";
    case Reason::kMeasurementTimeout:
      return "measurement_timeout";
    case Reason::kFlareHeightReached:
      return "flare_height_reached";
    case Reason::kAboveFlareHeight:
      return "above_flare_height";
    case Reason::kPadMissed:
      return "pad_missed";
    case Reason::kPadLost:
      return "pad_lost";
    case Reason::kTouchdown:
      return "touchdown";
    case Reason::kBelowMinAltitude:
      return "below_min_altitude";
    case Reason::kSafeAltitudeRegained:
      return "safe_altitude_regained";
    case Reason::kMissionTimeout:
      return "mission_timeout";
    case Reason::kUsvNotFound:
      return "usv_not_found";
    case Reason::kTooManyAbortedLandings:
      return "too_many_aborted_landings";
  }
  return "unknown";
}

}  // namespace deckland::mission
