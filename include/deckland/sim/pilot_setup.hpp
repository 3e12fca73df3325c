#pragma once
/// @file
/// The on-board stack of a scenario's run: the onboard::Pilot of the scenario's method
/// (the one place the method is chosen), with the parameters the scenario's blocks give it
/// (the UAV's mass into the touchdown detector, the pad's size and the gear height into
/// the planner, the start's altitude as h_a for a follow start, the rates).

#include <memory>

#include "deckland/onboard/faa_pilot.hpp"
#include "deckland/onboard/ne_pilot.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/sim/scenario.hpp"

namespace deckland::sim {

/// The parameters every method shares.
onboard::PilotParams pilot_params(const Scenario& s);

/// MPC-FAA (FAA on) or MPC-noFAA (FAA off).
onboard::FaaPilotParams faa_pilot_params(const Scenario& s);

/// The MPC-NE baseline.
onboard::NePilotParams ne_pilot_params(const Scenario& s);

/// The landing profile s.method flies (MPC-NE its own flare height, NePilot::adapted),
/// without making the pilot.
mission::LandingProfile flown_landing_profile(const Scenario& s);

/// The pilot of s.method. @throws std::invalid_argument for invalid parameters.
std::unique_ptr<onboard::Pilot> make_pilot(const Scenario& s);

}  // namespace deckland::sim
