#pragma once
/// @file
/// The `landing:` block of scenarios and mpc-replay configs, and the `landing_profile`
/// record of run.json and the mpc-replay JSON: one walk over mission::kLandingProfileFields,
/// so every key has the range of the profile itself.

#include <nlohmann/json.hpp>

#include "deckland/mission/landing_profile.hpp"

namespace deckland::app {

/// Reads (or writes) each profile key with the map's number(key, value, lo, hi).
template <class Map>
void visit_landing_profile(Map& m, mission::LandingProfile& p) {
  for (const mission::LandingProfileField& f : mission::kLandingProfileFields) {
    m.number(f.key, p.*f.member, f.lo, f.hi);
  }
}

/// {"approach_altitude_m": ..., ...}, one entry per profile key.
inline nlohmann::json landing_profile_json(const mission::LandingProfile& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const mission::LandingProfileField& f : mission::kLandingProfileFields) {
    j[f.key] = p.*f.member;
  }
  return j;
}

}  // namespace deckland::app
