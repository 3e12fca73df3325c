#pragma once
/// @file
/// The boat of a scenario's run, shared by the closed-loop world and `deckland estimate`:
/// its start and its autopilot's mission, the truth its GNSS and IMU sample, and the pad
/// between two boat steps.

#include <Eigen/Core>

#include "deckland/sensing/truth.hpp"
#include "deckland/sim/scenario.hpp"
#include "deckland/usv/autopilot.hpp"
#include "deckland/usv/usv.hpp"

namespace deckland::sim {

/// Puts the boat at its hydrostatic rest at (Scenario::boat start_xy_w, start_heading_rad)
/// at time t0, moving with the current there plus the initial surge speed (a drifting boat
/// is in equilibrium with the current), and sets the autopilot to the scenario's mission:
/// off (drift), one waypoint line_length_m ahead, the square of square_side_m to the left
/// of the start heading, or heading hold.
void start_boat(const Scenario& sc, double t0, usv::Usv& boat, usv::Autopilot& autopilot);

/// The boat's CoG truth that its GNSS and IMU sample: pose, velocity, body rates and the
/// CoG acceleration in W (R_w_b f_b - g e_z, from the ideal IMU's specific force).
sensing::BodyTruth usv_body_truth(const usv::Usv& boat, double gravity_mps2);

/// The pad between the two newest boat states: the UAV runs at 1 kHz, the boat at 100 Hz,
/// and the deck at UAV time is interpolated (cubic Hermite position from the two positions
/// and velocities, slerp attitude, linear velocity and angular rate).
class PadInterpolator {
 public:
  struct Sample {
    Eigen::Vector3d p_w_pad = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_w_pad = Eigen::Matrix3d::Identity();
    Eigen::Vector3d v_w_pad = Eigen::Vector3d::Zero();
    Eigen::Vector3d omega_w = Eigen::Vector3d::Zero();  ///< pad angular rate in W
  };

  /// Both ends at (t, pad).
  void reset(double t, const usv::PadState& pad);
  /// The newer end becomes the older one, and (t, pad) the newer one.
  void advance(double t, const usv::PadState& pad);
  /// The pad at tq, clamped to [t_prev, t_next].
  Sample at(double tq) const;

 private:
  double t_prev_ = 0.0, t_next_ = 0.0;
  usv::PadState prev_{}, next_{};
};

}  // namespace deckland::sim
