#pragma once
/// @file
/// The whole flight-control chain of the paper's Fig. 5 ("MRS" box, DESIGN.md §9):
/// trajectory tracker -> SE(3) controller -> attitude-rate loop -> X allocation.
/// The outer loop (tracker and SE(3)) and the inner loop (rates and allocation)
/// can run at different rates; update() runs both.

#include <Eigen/Core>

#include "deckland/control/control_types.hpp"
#include "deckland/control/motor_allocation.hpp"
#include "deckland/control/rate_controller.hpp"
#include "deckland/control/se3_controller.hpp"
#include "deckland/control/trajectory_tracker.hpp"
#include "deckland/mpc/trajectory.hpp"
#include "deckland/uav/uav_params.hpp"

namespace deckland::control {

struct FlightControllerParams {
  Se3ControllerParams se3{};
  RateControllerParams rate{};
  MotorAllocationParams allocation{};

  /// Mass, gravity, inertia and rotor constants taken from the vehicle; the SE(3)
  /// thrust range is 4 k_T w^2 over the rotor limits, with the top
  /// thrust_headroom fraction kept for attitude control. Gains stay at their defaults.
  static FlightControllerParams from_uav(const uav::UavParams& uav, double thrust_headroom = 0.1);
};

/// What the chain commands, with the status of each stage.
struct MotorCommand {
  Eigen::Vector4d omega_radps = Eigen::Vector4d::Zero();  ///< rotor speeds [rad/s]
  Wrench requested{};  ///< thrust from SE(3), torque from the rate loop
  AllocationResult allocation{};
  TrackerStatus tracker = TrackerStatus::kHoldNoTrajectory;
  Se3Status se3{};
};

class FlightController {
 public:
  /// @throws std::invalid_argument if a stage's parameters are invalid.
  explicit FlightController(const FlightControllerParams& params = {});

  TrajectoryAccept set_trajectory(const mpc::Trajectory& trajectory) {
    return tracker_.set_trajectory(trajectory);
  }
  /// The disturbance the planner's trajectories assume (Se3Controller::set_disturbance).
  void set_disturbance(const Eigen::Vector3d& accel_w) { se3_.set_disturbance(accel_w); }

  /// Outer loop at time t [s]: tracker and SE(3); dt_s is its own period [s].
  const Se3Output& update_position(double t, const UavState& state, double dt_s);
  /// Inner loop: rate PI and allocation, using the last outer-loop output.
  const MotorCommand& update_rates(const UavState& state, double dt_s);
  /// Both loops at one rate.
  const MotorCommand& update(double t, const UavState& state, double dt_s) {
    update_position(t, state, dt_s);
    return update_rates(state, dt_s);
  }

  const Reference& reference() const { return reference_; }
  const Se3Output& se3_output() const { return se3_out_; }
  const MotorCommand& command() const { return command_; }
  TrajectoryTracker& tracker() { return tracker_; }
  /// Clears the tracker, the integrators and the outputs.
  void reset();
  /// Clears only the position and rate integrators (e.g. on the deck, or when disarmed).
  void reset_integrators() {
    se3_.reset_integral();
    rate_.reset();
  }

 private:
  TrajectoryTracker tracker_;
  Se3Controller se3_;
  RateController rate_;
  MotorAllocator allocator_;
  Reference reference_{};
  Se3Output se3_out_{};
  MotorCommand command_{};
  bool have_outer_ = false;
};

}  // namespace deckland::control
