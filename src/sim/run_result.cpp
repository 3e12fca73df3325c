#include "deckland/sim/run_result.hpp"

namespace deckland::sim {

std::string_view to_string(Outcome o) {
  switch (o) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kWaterContact:
      return "water_contact";
    case Outcome::kHullContact:
      return "hull_contact";
    case Outcome::kOutsidePad:
      return "outside_pad";
    case Outcome::kImpactTooFast:
      return "impact_too_fast";
    case Outcome::kRollError:
      return "roll_error";
    case Outcome::kPitchError:
      return "pitch_error";
    case Outcome::kTimeLimit:
      return "time_limit";
    case Outcome::kAborted:
      return "aborted";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kSafeAbort:
      return "safe_abort";
    case Outcome::kBounced:
      return "bounced";
    case Outcome::kTippedOver:
      return "tipped_over";
    case Outcome::kSlidOff:
      return "slid_off";
    case Outcome::kNotSettled:
      return "not_settled";
  }
  return "unknown";
}

}  // namespace deckland::sim
