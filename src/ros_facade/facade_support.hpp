#pragma once
/// @file
/// What Stack and SimHost share: loading the configuration, the conversion context, and
/// the cycle's result in plain types.

#include "convert.hpp"
#include "deckland/app/scenario_loader.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/ros_facade/facade.hpp"

namespace deckland::ros_facade::detail {

/// The scenario of config (its file and overrides), seeded with `seed` (nullopt: the file's).
/// @throws std::runtime_error with the loader's `file:line: key: expected ..., got ...`.
app::LoadedScenario load(const Config& config,
                         const std::optional<std::uint64_t>& seed = std::nullopt);

/// The conversion context of config with the scenario's sensor facts.
Context context(const Config& config, const sim::Scenario& s);

/// A pilot's cycle output (and its state) as a CycleResult; reuses r's buffers.
void fill(const onboard::Pilot& pilot, const onboard::CycleOutput& out, CycleResult& r);

}  // namespace deckland::ros_facade::detail
