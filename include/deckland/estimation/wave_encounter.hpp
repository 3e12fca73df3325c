#pragma once
/// @file
/// Which wave component each of the estimator's oscillator slots stands for, and the
/// frequency it meets it at (DESIGN.md §8, paper eq. 3).
///
/// An oscillator of eq. 3 runs at the frequency the boat meets its wave component: the
/// encounter frequency omega_e = |omega - k d.v| (Fossen 2011, §8.2), which changes at every
/// turn of a sailing boat. After a directional identification (WaveFrequencyIdentifier) a
/// slot knows its component's intrinsic frequency omega and direction of travel d, and the
/// tracker gives omega_e for the boat's mean horizontal velocity: the velocity low-passed
/// with a time constant of a few wave periods, so that the wave orbits (+-0.5 m/s in a
/// Moderate sea) do not modulate the oscillators. Without a direction (a drifting boat, or
/// positions unknown) a slot holds the identified frequency as it was met.

#include <Eigen/Core>
#include <array>

#include "deckland/estimation/usv_model.hpp"
#include "deckland/estimation/wave_frequency_identifier.hpp"

namespace deckland::estimation {

/// Slot of each frequency of `next` (-1: none): greedy on the distance to the frequency
/// of each active slot of `cur`, the rest into free slots, so that oscillator states keep
/// their meaning across identifications.
std::array<int, kMaxOscillators> match_slots(const WaveFrequencies& cur,
                                             const WaveFrequencies& next);

/// `next` reordered into the slots of match_slots(cur, next).
WaveFrequencies reorder_to_slots(const WaveFrequencies& cur, const WaveFrequencies& next);

struct WaveEncounterParams {
  double velocity_tau_s = 5.0;  ///< low-pass of the boat's velocity (one period of T = 5 s waves)
  double omega_floor_radps = 0.3;  ///< encounter frequencies are kept above this [rad/s]
  double gravity_mps2 = 9.81;
};

class WaveEncounterTracker {
 public:
  WaveEncounterTracker(const WaveEncounterParams& p, const WaveFrequencies& initial);

  /// Takes a valid identification: its peaks go to the slots whose current encounter
  /// frequencies `current` are nearest to the peaks' encounter frequencies now.
  void identified(const WaveIdResult& r, const WaveFrequencies& current);
  /// Fixed frequencies (no direction), already in slot order.
  void set_fixed(const WaveFrequencies& f);

  /// Restarts the velocity filter at v [m/s].
  void reset_velocity(const Eigen::Vector2d& v_xy);
  /// One step of the velocity low-pass over dt [s] (non-finite input is ignored).
  void observe_velocity(const Eigen::Vector2d& v_xy, double dt_s);

  /// The frequencies the oscillators should run at now.
  WaveFrequencies encounter() const;
  bool directional() const { return directional_; }
  const WaveFrequencies& intrinsic() const { return intrinsic_; }
  const std::array<double, kMaxOscillators>& direction_rad() const { return direction_rad_; }
  const Eigen::Vector2d& mean_velocity() const { return v_mean_; }

 private:
  double encounter_of(double omega, double direction_rad) const;

  WaveEncounterParams params_;
  WaveFrequencies intrinsic_{};
  std::array<double, kMaxOscillators> direction_rad_{0.0, 0.0, 0.0};
  bool directional_ = false;
  Eigen::Vector2d v_mean_ = Eigen::Vector2d::Zero();
};

}  // namespace deckland::estimation
