#include "deckland/estimation/wave_encounter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace deckland::estimation {

std::array<int, kMaxOscillators> match_slots(const WaveFrequencies& cur,
                                             const WaveFrequencies& next) {
  std::array<int, kMaxOscillators> slot_of{-1, -1, -1};
  std::array<bool, kMaxOscillators> used_slot{};
  auto w = [](const WaveFrequencies& f, int i) {
    return f.omega_radps[static_cast<std::size_t>(i)];
  };
  for (int round = 0; round < kMaxOscillators; ++round) {
    double best = std::numeric_limits<double>::infinity();
    int bs = -1, bn = -1;
    for (int s = 0; s < kMaxOscillators; ++s) {
      if (used_slot[static_cast<std::size_t>(s)] || !(w(cur, s) > 0)) continue;
      for (int n = 0; n < kMaxOscillators; ++n) {
        if (slot_of[static_cast<std::size_t>(n)] >= 0 || !(w(next, n) > 0)) continue;
        const double d = std::abs(w(cur, s) - w(next, n));
        if (d < best) {
          best = d;
          bs = s;
          bn = n;
        }
      }
    }
    if (bs < 0) break;
    slot_of[static_cast<std::size_t>(bn)] = bs;
    used_slot[static_cast<std::size_t>(bs)] = true;
  }
  // Remaining new frequencies go to free slots.
  for (int n = 0; n < kMaxOscillators; ++n) {
    if (slot_of[static_cast<std::size_t>(n)] >= 0 || !(w(next, n) > 0)) continue;
    for (int s = 0; s < kMaxOscillators; ++s) {
      if (!used_slot[static_cast<std::size_t>(s)]) {
        slot_of[static_cast<std::size_t>(n)] = s;
        used_slot[static_cast<std::size_t>(s)] = true;
        break;
      }
    }
  }
  return slot_of;
}

WaveFrequencies reorder_to_slots(const WaveFrequencies& cur, const WaveFrequencies& next) {
  const std::array<int, kMaxOscillators> slot_of = match_slots(cur, next);
  WaveFrequencies out;
  for (int n = 0; n < kMaxOscillators; ++n) {
    const int s = slot_of[static_cast<std::size_t>(n)];
    if (s >= 0)
      out.omega_radps[static_cast<std::size_t>(s)] = next.omega_radps[static_cast<std::size_t>(n)];
  }
  return out;
}

WaveEncounterTracker::WaveEncounterTracker(const WaveEncounterParams& p,
                                           const WaveFrequencies& initial)
    : params_(p), intrinsic_(initial) {
  if (!(p.velocity_tau_s > 0.0) || !std::isfinite(p.velocity_tau_s))
    throw std::invalid_argument("WaveEncounterParams.velocity_tau_s must be > 0");
  if (!(p.omega_floor_radps > 0.0) || !std::isfinite(p.omega_floor_radps))
    throw std::invalid_argument("WaveEncounterParams.omega_floor_radps must be > 0");
  if (!(p.gravity_mps2 > 0.0) || !std::isfinite(p.gravity_mps2))
    throw std::invalid_argument("WaveEncounterParams.gravity_mps2 must be > 0");
}

double WaveEncounterTracker::encounter_of(double omega, double direction_rad) const {
  return std::max(encounter_frequency(omega, direction_rad, v_mean_, params_.gravity_mps2),
                  params_.omega_floor_radps);
}

void WaveEncounterTracker::identified(const WaveIdResult& r, const WaveFrequencies& current) {
  if (!r.valid) return;
  WaveFrequencies met;  // the peaks' frequencies as the boat meets them now
  for (int n = 0; n < kMaxOscillators; ++n) {
    const auto un = static_cast<std::size_t>(n);
    const double w = r.frequencies.omega_radps[un];
    met.omega_radps[un] = (w > 0.0 && r.directional) ? encounter_of(w, r.direction_rad[un]) : w;
  }
  const std::array<int, kMaxOscillators> slot_of = match_slots(current, met);
  intrinsic_ = WaveFrequencies{};
  direction_rad_.fill(0.0);
  for (int n = 0; n < kMaxOscillators; ++n) {
    const int s = slot_of[static_cast<std::size_t>(n)];
    if (s < 0) continue;
    intrinsic_.omega_radps[static_cast<std::size_t>(s)] =
        r.frequencies.omega_radps[static_cast<std::size_t>(n)];
    direction_rad_[static_cast<std::size_t>(s)] = r.direction_rad[static_cast<std::size_t>(n)];
  }
  directional_ = r.directional;
}

void WaveEncounterTracker::set_fixed(const WaveFrequencies& f) {
  intrinsic_ = f;
  direction_rad_.fill(0.0);
  directional_ = false;
}

void WaveEncounterTracker::reset_velocity(const Eigen::Vector2d& v_xy) {
  if (v_xy.allFinite()) v_mean_ = v_xy;
}

void WaveEncounterTracker::observe_velocity(const Eigen::Vector2d& v_xy, double dt_s) {
  if (!v_xy.allFinite() || !(dt_s > 0.0)) return;
  v_mean_ += (v_xy - v_mean_) * (dt_s / (params_.velocity_tau_s + dt_s));
}

WaveFrequencies WaveEncounterTracker::encounter() const {
  if (!directional_) return intrinsic_;
  WaveFrequencies f;
  for (int k = 0; k < kMaxOscillators; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const double w = intrinsic_.omega_radps[uk];
    f.omega_radps[uk] = w > 0.0 ? encounter_of(w, direction_rad_[uk]) : 0.0;
  }
  return f;
}

}  // namespace deckland::estimation
