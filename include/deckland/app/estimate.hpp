#pragma once
/// @file
/// `deckland estimate`: the USV estimator and predictor (paper §5.2, DESIGN.md §8) in open
/// loop, against the truth of the simulated boat (README "deckland estimate").
///
/// The boat sails or drifts as the scenario says (sim::Scenario: sea, boat, autopilot,
/// current). Its GNSS and IMU go over the radio link (latency, loss) from
/// t = -history_s (default Scenario::usv_history_s, as in the closed-loop world), so the
/// wave-frequency identifier has the boat's IMU history when the UAV is overhead. From
/// t = 0 a kinematic UAV follows the pad at the tracking altitude (Scenario::mission,
/// h_t = 7 m above the pad): a critically damped second-order follower of the pad
/// position with the low-passed pad velocity as feed-forward, plus a slow random
/// wander, so that the downward camera sees the tag most but not all of the time. Its
/// attitude is that of a multirotor producing the follower's acceleration. The UAV
/// odometry, AprilTag and UVDAR models of the scenario run on it; every measurement is
/// fed to the estimator when it arrives (t_arrival), at the world's mission rate.
/// The estimator is the closed loop's, sim::Scenario::run_estimator_params(): the white
/// parts of the GNSS and AHRS heading noise come from the sensor models, since the filter
/// carries both biases as states and the sensors' reported accuracy includes them.
///
/// Metrics, over t in [0, duration]:
/// - the boat's motion (heave of the CoG, roll, pitch, speed over ground);
/// - the estimation error of the PAD (what the MPC uses: sensing and prediction are in P),
///   as RMSE of the error norm (position, attitude as the rotation vector of
///   R_est R_true^T, velocity, Euler-angle rates) and per axis, over the whole run and
///   over its "visual" part (a valid AprilTag or UVDAR measurement taken within the last
///   visual_window_s);
/// - the prediction error of pad z, roll and pitch at 0.5, 1 and 2 s for the estimator's
///   predictor (estimation::UsvPredictor) and for a constant-velocity predictor started
///   from the same pad estimate;
/// - counters per channel, the identified wave frequencies against the sea's.
/// A run is a pure function of (scenario, options); wall_time_s is the only field that is not.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "deckland/sim/scenario.hpp"

namespace deckland::app {

/// The kinematic UAV of `deckland estimate`: a stand-in for the FOLLOW phase of the mission.
struct FollowerParams {
  /// Natural frequency and damping ratio of the position follower [rad/s], [-]. 0.5 rad/s
  /// filters the wave-frequency motion of the pad (1.0-1.5 rad/s in the Moderate sea) to
  /// about 15 % while following the boat's drift and sailing [est].
  double natural_frequency_radps = 0.5;
  double damping_ratio = 1.0;
  /// Time constant of the low-pass filter on the pad velocity used as feed-forward [s]: the
  /// mean motion without the wave oscillation; its lag makes the UAV fall behind in turns.
  double velocity_filter_s = 3.0;
  /// Time constant of the heading follower (the UAV turns with the boat) [s].
  double yaw_filter_s = 2.0;
  /// Slow horizontal wander of the hover point around the pad: per axis, three sinusoids of
  /// periods 17, 41 and 97 s with random phases, each of this amplitude [m]. 0.8 m gives an
  /// offset of about 1 m rms per axis (hover wander of a multirotor plus the follower's
  /// tracking error in waves) [est], against the camera's +-2.2 m fore-aft view of the tag
  /// at 7 m.
  double wander_amplitude_m = 0.8;
  /// The same for the altitude [m].
  double wander_vertical_m = 0.2;
  double gravity_mps2 = 9.81;
};

struct EstimateOptions {
  double duration_s = 300.0;  ///< run length after t = 0 [s]
  std::uint64_t seed = 1;     ///< random streams (waves, sensors, link, wander)
  /// Boat, sensor and link history before t = 0 [s]; nullopt: Scenario::usv_history_s.
  std::optional<double> history_s;
  /// Estimator grid step [s]; nullopt: the scenario's (estimation::UsvEstimatorParams).
  std::optional<double> estimator_dt_s;
  /// Predictions are made every this many seconds from t = 0 [s].
  double prediction_period_s = 0.2;
  /// A time counts as "visual" when a valid AprilTag or UVDAR measurement was taken within
  /// this window before it [s] (a few UVDAR periods).
  double visual_window_s = 0.5;
  FollowerParams follower{};
  std::string scenario_path;  ///< for the report only
};

/// Runs the boat, the UAV, the sensors, the estimator and the predictors and returns the
/// report (README "deckland estimate" lists the keys).
/// @throws std::invalid_argument for invalid options or scenario parameters.
nlohmann::json run_estimate(const sim::Scenario& scenario, const EstimateOptions& options);

}  // namespace deckland::app
