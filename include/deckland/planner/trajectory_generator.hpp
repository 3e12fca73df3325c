#pragma once
/// @file
/// The MPC-based trajectory generator of §4.3 of the paper (Fig. 4b): the mission
/// state selects a reference s_r over the horizon and a weight set, the landing MPC
/// optimises du, and the roll-out through the linear model is the trajectory that the
/// tracker follows. Its interface is what a flight stack would call,
/// `update(time, uav_state, deck_prediction) -> trajectory` (DESIGN.md §1), with no
/// simulator types.
///
/// References per state (§4.3, DESIGN.md §6), for the UAV's centre of gravity:
///  - Get altitude: a point at h_a above the current position, heading toward the USV.
///  - Approach: the predicted USV x, y at h_a, heading toward the USV. The point moves
///    toward the USV at most at approach_speed_mps along the horizon, so that a far
///    target does not ask for an infinite acceleration (the MPC would otherwise spend
///    the whole horizon on its soft speed bound).
///  - Tracking, Tracking stable (FOLLOW): the predicted pad position at h_t above the
///    deck plus the predicted USV velocity, heading aligned with the USV.
///  - Descent: the pad's x, y and velocity; z sampled so that the vertical velocity
///    relative to the deck stays v_la, with the matching vz reference:
///      z_ref(t_k) = z_pad(t_k) + g + h_k,  vz_ref(t_k) = vz_pad(t_k) - v,
///      h_k = h_{k-1} - v dt, h_0 the current height of the feet above the deck,
///    with g the landing-gear height and v = v_la above the flare height, v_fa below it
///    (so a horizon that reaches below the flare height already slows down).
///  - Flare: the full predicted pad state (position, velocity, attitude, Euler rates)
///    approached at v_fa with the FAA weights (eq. 25, Table 4). The height term is
///    floored at -flare_floor_m so that the reference keeps pressing the feet onto the
///    deck until touchdown is detected.
///  The touchdown reference is the pad plus the landing-gear height along the pad normal.
///  - Climb (minimum-altitude guard): straight up to the safe height.
/// Idle, Landed and Aborted do not plan.
///
/// Rates (§5.3): 10 Hz in NAVIGATION, 50 Hz in FOLLOW and LANDING.

#include <array>
#include <limits>
#include <string_view>

#include "deckland/mission/landing_profile.hpp"
#include "deckland/mission/state.hpp"
#include "deckland/mpc/landing_mpc.hpp"
#include "deckland/mpc/weights.hpp"
#include "deckland/planner/deck_prediction.hpp"

namespace deckland::planner {

/// Weight sets per phase. Only the Flare set is given by the paper (Table 4); the others
/// follow §4.3's description of what each phase tracks (design choices, documented in
/// trajectory_generator.cpp).
struct PhaseWeights {
  mpc::WeightSet navigation = navigation_default();
  mpc::WeightSet follow = follow_default();
  mpc::WeightSet descent = descent_default();
  mpc::WeightSet flare = mpc::WeightSet::flare_table4();

  static mpc::WeightSet navigation_default();
  static mpc::WeightSet follow_default();
  /// Table 4's bases without FAA, with the horizontal position at 3 + 27 e^(-2 d)
  /// (trajectory_generator.cpp).
  static mpc::WeightSet descent_default();
};

/// The planner's own parameters; h_a, h_t, v_la, v_fa, the flare height, the guide
/// acceleration and the alignment time are the landing profile's (mission/landing_profile.hpp).
struct PlannerParams {
  double navigation_rate_hz = 10.0;  ///< §5.3 [Hz]
  double follow_rate_hz = 50.0;      ///< FOLLOW and LANDING, §5.3 [Hz]
  /// Speed at which the Approach reference point moves toward the USV; 6 m/s keeps
  /// the plan inside the 8 m/s bound of Table 4 with margin for the boat's own speed.
  double approach_speed_mps = 6.0;
  /// Vertical speed of the Get-altitude and Climb references [m/s] (half of Table 4's 4 m/s).
  double climb_speed_mps = 2.0;
  /// The NAVIGATION references' acceleration [m/s^2]: the climb and the approach start at
  /// the UAV's own speed and reach climb_speed_mps / approach_speed_mps at this rate (issue
  /// 15 item 4: a step to either speed saturated the rotors over the first stages, and each
  /// flight's first plan, a cold start, took ~500 QP iterations, ~4 ms). 2 m/s^2 as the
  /// approach guide's (mission::LandingProfile::guide_accel_mps2).
  double reference_accel_mps2 = 2.0;
  /// The NAVIGATION and FOLLOW headings turn from the UAV's toward their targets at no
  /// more than this [rad/s]: a step of up to half a turn (a random start heading, the
  /// Approach's heading against the deck's in FOLLOW) saturated the yaw moment over the
  /// horizon. 1 rad/s is half Table 4's 2 rad/s Euler-rate bound.
  double reference_yaw_rate_radps = 1.0;
  /// ... and change their rate at no more than this, from the UAV's own yaw rate, braking to
  /// arrive (planner/heading_profile.hpp) [rad/s^2]. The yaw moment is the rotors' drag
  /// torque, c_m = 0.016 m per newton (control/motor_allocation.hpp): 0.5 rad/s^2 on
  /// I_zz = 0.185 kg m^2 (DESIGN.md §3) takes a thrust difference of 0.5 * 0.185 /
  /// (4 * 0.016) = 1.45 N per rotor, 17 % of the 8.6 N hover thrust of the 3.5 kg UAV, which
  /// leaves the rotors room to climb and translate meanwhile. Reaching 1 rad/s takes 2 s.
  double reference_yaw_accel_radps2 = 0.5;
  /// How far below the deck surface the flare height reference may go [m]: the feet
  /// must be pressed onto a deck that may be rising or falling until touchdown is
  /// detected. Design choice: 0.3 m keeps the press short of a slam.
  double flare_floor_m = 0.3;
  /// Landing-gear height (CoG above the feet plane), from uav::UavParams [m].
  double landing_gear_height_m = 0.15;
  /// Pad half-extents and a margin for the over-pad test of the minimum-altitude
  /// bound (paper §5.1: 2.5 m x 1.7 m pad) [m].
  double pad_half_length_m = 1.25;
  double pad_half_width_m = 0.85;
  double over_pad_margin_m = 1.0;
  PhaseWeights weights{};
  bool faa = true;  ///< false: the Flare weights lose their alpha terms (Fig. 8 ablation)
  /// With FAA, the Descent/Flare reference the alignment can fly once the guide's touchdown
  /// is inside the horizon (mpc/tilt_alignment.hpp); false: the paper's reference (pad
  /// position with the deck's attitude).
  bool tilt_consistent_reference = true;
  /// @throws std::invalid_argument naming the first invalid field.
  void validate() const;
};

/// The UAV state the flight stack provides (its odometry), in W.
struct UavPlanState {
  double t_s = 0.0;
  math::EulerState x{};  ///< position, ZYX Euler, velocity, Euler-angle rates
};

enum class PlanStatus {
  kPlanned,       ///< the MPC solved; trajectory holds the plan
  kFallback,      ///< the MPC fell back (see mpc.qp_status); trajectory is usable
  kNotDue,        ///< not time for a new plan at this rate
  kNotPlanning,   ///< Idle, Landed or Aborted
  kNoPrediction,  ///< the state needs a deck prediction and none is valid
  kInvalidInput,  ///< NaN in the UAV state
};
/// "planned", "fallback", "not_due", "not_planning", "no_prediction", "invalid_input".
std::string_view to_string(PlanStatus s);

struct PlanOutput {
  PlanStatus status = PlanStatus::kNotPlanning;
  mpc::MpcResult mpc{};                                   ///< valid for kPlanned and kFallback
  std::array<math::Vector12, mpc::kHorizon> reference{};  ///< s_r, at t + (i+1) dt
  double d_to_deck_m = 0.0;                               ///< feet above the deck used for Q_t [m]
  bool over_pad = false;
};

/// Vertical height of point p above the plane through the pad with the pad's normal [m]
/// (for a deck tilted beyond ~78 deg, simply the height above the pad centre).
double height_above_plane(const Eigen::Vector3d& p, const math::EulerState& pad);

/// Height of the feet (landing_gear_height_m below the CoG) above the deck plane below the
/// UAV (vertical distance) [m].
inline double feet_height_above_deck(const math::EulerState& uav, const math::EulerState& pad,
                                     double landing_gear_height_m) {
  return height_above_plane(uav.p_w, pad) - landing_gear_height_m;
}

class TrajectoryGenerator {
 public:
  /// @throws std::invalid_argument for invalid parameters.
  TrajectoryGenerator(const PlannerParams& params, const mission::LandingProfile& profile,
                      const mpc::MpcParams& mpc_params, const uav::UavParams& uav);

  /// Plans if a plan is due for this state's rate; never throws.
  const PlanOutput& update(const UavPlanState& uav, mission::State state,
                           const DeckPrediction& deck);

  /// True when a new plan is due at time t for this state.
  bool due(double t_s, mission::State state) const;

  /// Builds the reference of a state without solving (also used by mpc-replay).
  /// Returns false if the state needs a deck prediction and `deck` is invalid.
  bool build_reference(const UavPlanState& uav, mission::State state, const DeckPrediction& deck,
                       std::array<math::Vector12, mpc::kHorizon>& ref) const;

  /// The weight set a state uses (FAA removed when params.faa is false).
  const mpc::WeightSet& weights_for(mission::State state) const;

  /// Height of the feet above the deck plane below the UAV (vertical distance) [m].
  double feet_height_above_deck(const math::EulerState& uav, const math::EulerState& pad) const;
  /// True if the UAV is horizontally over the pad rectangle (plus margin).
  bool over_pad(const math::EulerState& uav, const math::EulerState& pad) const;

  void reset();
  const PlannerParams& params() const { return params_; }
  const mission::LandingProfile& profile() const { return profile_; }
  const mpc::LandingMpc& mpc() const { return mpc_; }
  /// The external acceleration on the UAV for the next plans [m/s^2] (offset-free MPC,
  /// mpc::LandingMpc::set_disturbance).
  void set_disturbance(const Eigen::Vector3d& accel_w) { mpc_.set_disturbance(accel_w); }
  /// Touchdown timing (touchdown_timing.hpp): hold the Descent's guide at this feet height
  /// above the deck [m] until it is cleared (-infinity, the default: no hold).
  void set_descent_hold(double feet_height_m) { descent_hold_m_ = feet_height_m; }
  const PlanOutput& last() const { return out_; }

 private:
  PlannerParams params_;
  mission::LandingProfile profile_;
  mpc::LandingMpc mpc_;
  mpc::WeightSet flare_weights_;  ///< flare weights after the faa switch
  double gravity_mps2_;           ///< the linearisation's g (tilt alignment)
  PlanOutput out_{};
  double t_last_plan_s_;
  mission::State last_state_ = mission::State::kIdle;
  Eigen::Vector4d u_prev_;
  bool have_u_prev_ = false;
  double descent_hold_m_ = -std::numeric_limits<double>::infinity();
};

}  // namespace deckland::planner
