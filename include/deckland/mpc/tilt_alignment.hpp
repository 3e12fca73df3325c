#pragma once
/// @file
/// The touchdown reference that the attitude alignment can actually fly (our addition to
/// the paper's §4.2; README "Tilt-consistent touchdown reference").
///
/// FAA (eq. 25, Table 4) forces the UAV's roll and pitch to the deck's in the last half
/// metre. In the hover linearisation (eq. 13-14) a tilt is a horizontal acceleration,
///   a_w = g [c_psi theta + s_psi phi,  s_psi theta - c_psi phi],
/// so a UAV holding the deck's 5 deg roll for the last second drifts ~0.4 m sideways from a
/// pad that does not accelerate that way (the pad sits ~1 m above the roll centre, and
/// g >> h w^2). The paper's reference gives the pad's position *and* the deck's attitude,
/// two things the dynamics cannot both deliver; with Table 4's weights (tilt
/// 1 + 50000 e^(-10 d) against horizontal position 30) the position loses, measured
/// 0.19 m mean touchdown error on the recorded deck against 0.006 m without FAA.
///
/// This makes the reference consistent with the dynamics instead:
/// - the attitude reference blends from the tilt that follows the pad's acceleration
///   (w = 0) to the deck's tilt (w = 1) over the last alignment_time before the guide's
///   touchdown (a smoothstep in time): the drift grows with the square of that time, so
///   the alignment is made late and short, as fast as the attitude loop allows;
/// - the position and velocity references are offset by e(t), the drift that tilt causes
///   relative to the pad, anchored at the touchdown instant t_td (e = 0, e' = 0 there):
///     e'' = w (g tilt_deck - a_pad),   e(t) = int_t^{t_td} (s - t) e''(s) ds.
/// The UAV then starts the alignment offset by exactly the drift it is about to make and
/// arrives on the pad centre with the deck's attitude. The weights stay Table 4's.

#include <array>

#include "deckland/math/euler_state.hpp"
#include "deckland/mpc/trajectory.hpp"

namespace deckland::mpc {

/// The share w of the deck's tilt in the attitude reference (file comment): 0 before
/// alignment_time ahead of the touchdown, a smoothstep to 1 at it.
double tilt_alignment_share(double time_to_touchdown_s, double alignment_time_s);

/// Rewrites the horizontal position, horizontal velocity, roll, pitch and their rates of
/// a world-frame Descent/Flare reference (stage k at t0 + (k+1) kStepS, the pad state
/// with the approach guide) so that they are consistent with the alignment (file
/// comment). feet_height[k] is the guide's feet height above the deck at stage k; the
/// touchdown stage is the first with feet_height <= 0. The reference's yaw, z and vz are
/// kept. gravity_mps2 is the linearisation's g.
/// @return false, with the reference unchanged, if the touchdown is beyond the horizon
///         or alignment_time_s is not positive.
bool align_reference_with_tilt(std::array<math::Vector12, kHorizon>& reference,
                               const std::array<double, kHorizon>& feet_height,
                               double alignment_time_s, double gravity_mps2);

/// The attitude of a Descent/Flare reference that holds the deck's attitude, as the
/// planner and mpc-replay use it: with `align`, align_reference_with_tilt; where that
/// does not apply (no FAA, or the touchdown beyond the horizon) Descent asks for a level
/// attitude (roll, pitch and their rates 0) and Flare keeps the deck's.
/// @return true if the reference was aligned.
bool shape_landing_attitude(std::array<math::Vector12, kHorizon>& reference,
                            const std::array<double, kHorizon>& feet_height, bool align,
                            bool descent, double alignment_time_s, double gravity_mps2);

}  // namespace deckland::mpc
