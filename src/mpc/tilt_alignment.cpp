#include "deckland/mpc/tilt_alignment.hpp"

#include <algorithm>
#include <cmath>

namespace deckland::mpc {

namespace {
namespace idx = math::idx;
constexpr int kN = kHorizon;

/// Horizontal acceleration in W of a hover-linearised UAV at this roll, pitch, yaw (eq. 13-14).
Eigen::Vector2d tilt_acceleration(double roll, double pitch, double yaw, double g) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return g * Eigen::Vector2d(c * pitch + s * roll, s * pitch - c * roll);
}

/// The roll and pitch whose tilt_acceleration is a_w (the inverse of the above).
Eigen::Vector2d tilt_for_acceleration(const Eigen::Vector2d& a_w, double yaw, double g) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double ax_y = c * a_w.x() + s * a_w.y(), ay_y = -s * a_w.x() + c * a_w.y();
  return Eigen::Vector2d(-ay_y / g, ax_y / g);  // roll, pitch
}
}  // namespace

double tilt_alignment_share(double time_to_touchdown_s, double alignment_time_s) {
  if (time_to_touchdown_s <= 0.0) {
    return 1.0;
  }
  if (time_to_touchdown_s >= alignment_time_s) {
    return 0.0;
  }
  const double s = 1.0 - time_to_touchdown_s / alignment_time_s;  // 0 -> 1 at touchdown
  return s * s * (3.0 - 2.0 * s);
}

bool align_reference_with_tilt(std::array<math::Vector12, kHorizon>& reference,
                               const std::array<double, kHorizon>& feet_height,
                               double alignment_time_s, double gravity_mps2) {
  int k_td = -1;
  for (int k = 0; k < kN; ++k) {
    if (feet_height[static_cast<std::size_t>(k)] <= 0.0) {
      k_td = k;
      break;
    }
  }
  if (k_td < 0 || !(alignment_time_s > 0.0)) {
    return false;
  }
  const double g = gravity_mps2;
  const double dt = kStepS;
  auto v_at = [&](int k) -> Eigen::Vector2d {
    return reference[static_cast<std::size_t>(std::clamp(k, 0, kN - 1))].segment<2>(idx::kVx);
  };
  // The pad's horizontal acceleration, the tilt that follows it and the blended tilt.
  std::array<Eigen::Vector2d, kN> accel_diff{};  // e'' = w (g tilt_deck - a_pad)
  std::array<Eigen::Vector2d, kN> tilt{};        // blended roll, pitch
  std::array<double, kN> share{};
  for (int k = 0; k < kN; ++k) {
    const math::Vector12& r = reference[static_cast<std::size_t>(k)];
    const int lo = std::max(k - 1, 0), hi = std::min(k + 1, kN - 1);
    const Eigen::Vector2d a_pad = (v_at(hi) - v_at(lo)) / ((hi - lo) * dt);
    const double w = tilt_alignment_share((k_td - k) * dt, alignment_time_s);
    const double yaw = r(idx::kYaw);
    const Eigen::Vector2d a_deck_tilt = tilt_acceleration(r(idx::kRoll), r(idx::kPitch), yaw, g);
    accel_diff[static_cast<std::size_t>(k)] = w * (a_deck_tilt - a_pad);
    tilt[static_cast<std::size_t>(k)] =
        w * r.segment<2>(idx::kRoll) + (1.0 - w) * tilt_for_acceleration(a_pad, yaw, g);
    share[static_cast<std::size_t>(k)] = w;
  }
  // e and e' from the touchdown stage backwards (trapezoidal), zero from touchdown on.
  Eigen::Vector2d e = Eigen::Vector2d::Zero(), e_dot = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, kN> offset{}, offset_rate{};
  for (int k = kN - 1; k >= 0; --k) {
    if (k < k_td) {
      const Eigen::Vector2d e_dot_next = e_dot;
      e_dot = e_dot_next - 0.5 * dt *
                               (accel_diff[static_cast<std::size_t>(k)] +
                                accel_diff[static_cast<std::size_t>(k + 1)]);
      e -= 0.5 * dt * (e_dot + e_dot_next);
    }
    offset[static_cast<std::size_t>(k)] = e;
    offset_rate[static_cast<std::size_t>(k)] = e_dot;
  }
  for (int k = 0; k < kN; ++k) {
    math::Vector12& r = reference[static_cast<std::size_t>(k)];
    const int lo = std::max(k - 1, 0), hi = std::min(k + 1, kN - 1);
    const Eigen::Vector2d tilt_rate =
        (tilt[static_cast<std::size_t>(hi)] - tilt[static_cast<std::size_t>(lo)]) /
        ((hi - lo) * dt);
    const double w = share[static_cast<std::size_t>(k)];
    r.segment<2>(idx::kX) += offset[static_cast<std::size_t>(k)];
    r.segment<2>(idx::kVx) += offset_rate[static_cast<std::size_t>(k)];
    r.segment<2>(idx::kRollRate) = w * r.segment<2>(idx::kRollRate) + (1.0 - w) * tilt_rate;
    r.segment<2>(idx::kRoll) = tilt[static_cast<std::size_t>(k)];
  }
  return true;
}

bool shape_landing_attitude(std::array<math::Vector12, kHorizon>& reference,
                            const std::array<double, kHorizon>& feet_height, bool align,
                            bool descent, double alignment_time_s, double gravity_mps2) {
  const bool aligned =
      align && align_reference_with_tilt(reference, feet_height, alignment_time_s, gravity_mps2);
  if (descent && !aligned) {
    for (math::Vector12& r : reference) {
      r.segment<2>(idx::kRoll).setZero();
      r.segment<2>(idx::kRollRate).setZero();
    }
  }
  return aligned;
}

}  // namespace deckland::mpc
