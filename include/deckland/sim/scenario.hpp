#pragma once
/// @file
/// Everything one closed-loop landing run needs (the paper's Fig. 5 world, DESIGN.md
/// §10-11): the sea, the boat and its mission, the sensors and the link, the USV
/// estimator, the landing state machine, the trajectory generator (MPC), the UAV, its
/// flight simulator and controller, the start, the time limit and the success criteria.
///
/// Every module keeps its own parameter struct (with its units, defaults and sources);
/// the Scenario only aggregates them, plus the few world-level choices below. The
/// defaults reproduce the paper's drift-moderate case (§5.4): Moderate sea (A = 0.5 m,
/// T = 5 s), the boat drifting with a current, the UAV starting at least 40 m away.
///
/// Randomness: run_landing(scenario, seed) derives every random stream (wave phases,
/// each sensor's noise, the link, the wind) from `seed`. The seeds stored inside the
/// module structs (e.g. sea::WaveParams::phase_seed) are ignored by the world.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "deckland/baseline/mpc_ne_deck_estimator.hpp"
#include "deckland/baseline/mpc_ne_planner.hpp"
#include "deckland/control/disturbance_observer.hpp"
#include "deckland/control/flight_controller.hpp"
#include "deckland/estimation/usv_estimator.hpp"
#include "deckland/mission/feasibility.hpp"
#include "deckland/mission/landing_profile.hpp"
#include "deckland/mission/mission_params.hpp"
#include "deckland/mission/touchdown_detector.hpp"
#include "deckland/mpc/mpc_params.hpp"
#include "deckland/onboard/identification_worker.hpp"
#include "deckland/onboard/ne_pilot.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/planner/touchdown_timing.hpp"
#include "deckland/planner/trajectory_generator.hpp"
#include "deckland/sea/wave_field.hpp"
#include "deckland/sensing/apriltag.hpp"
#include "deckland/sensing/comm_link.hpp"
#include "deckland/sensing/uav_odometry.hpp"
#include "deckland/sensing/usv_sensors.hpp"
#include "deckland/sensing/uvdar.hpp"
#include "deckland/sim/faults.hpp"
#include "deckland/sim/uav_flight_sim.hpp"
#include "deckland/sim/uav_sensors.hpp"
#include "deckland/uav/uav_params.hpp"
#include "deckland/usv/autopilot.hpp"
#include "deckland/usv/usv.hpp"
#include "deckland/usv/usv_params.hpp"

namespace deckland::sim {

/// The trajectory-generation method under test: the on-board pilot the world flies
/// (sim::make_pilot, pilot_setup.hpp, is the one place it is chosen). MPC-NE runs as
/// onboard::NePilot (onboard/ne_pilot.hpp documents how it maps onto the mission states).
enum class Method : std::uint8_t {
  kMpcFaa,    ///< the paper's MPC with flare attitude alignment (§4.1, eq. 25)
  kMpcNoFaa,  ///< the same MPC with the FAA terms removed (Fig. 8 ablation)
  kMpcNe,     ///< the MPC-NE baseline (Gupta et al. RA-L 2023, §5.6): AprilTag only
};
/// "mpc-faa", "mpc-nofaa", "mpc-ne" (scenario files also accept "mpc-no-faa").
std::string_view to_string(Method m);

/// Parameters of the MPC-NE baseline (Method::kMpcNe). The world overwrites the fields it
/// shares with our method so that the two differ in the method only: planner.tracking_altitude_m
/// (landing h_t), planner.follow_rate_hz (planner follow rate), planner.landing_gear_height_m
/// (uav) and planner.touchdown_press_m (planner flare_floor_m). Everything else keeps the
/// baseline/ defaults (the published FFT and KF values, documented there).
struct MpcNeParams {
  baseline::MpcNeDeckParams deck{};
  baseline::MpcNePlannerParams planner{};
  onboard::NeIntegrationParams integration{};
};

/// Where the mission starts.
enum class StartPhase : std::uint8_t {
  /// From Idle, through NAVIGATION (Get altitude, Approach), as in §5.4-5.5.
  kFull,
  /// Hovering above the pad at the tracking altitude h_t, in FOLLOW (the landing-only
  /// comparison of §5.6). The state machine has no "start in state" entry, so the world
  /// runs it with its approach altitude set to the start altitude: it passes Idle ->
  /// Get altitude -> Approach -> Tracking within the first planner cycles (logged).
  kFollow,
};
std::string_view to_string(StartPhase p);

/// What the boat does.
enum class BoatMode : std::uint8_t {
  kDrift,         ///< thrusters off, carried by the water current (§5.4)
  kStraightLine,  ///< waypoint autopilot along a straight line at a speed (calm-7mps)
  kSquarePath,    ///< waypoint autopilot around a closed square at a speed (§5.5)
  kHoldHeading,   ///< heading hold at a speed
};
std::string_view to_string(BoatMode m);

struct BoatMission {
  BoatMode mode = BoatMode::kDrift;
  /// Water current in W (drift and every other mode). 0.3 m/s toward +x plus 0.1 m/s
  /// toward +y [est]: a tidal/wind-driven surface current of a few tenths of a m/s, the
  /// paper's boat "passively carried by the water current" (§5.4) at walking pace.
  usv::WaterCurrent current{Eigen::Vector2d(0.3, 0.1), Eigen::Vector2d::Zero(), 600.0};
  /// Position of the boat's CoG (x, y) in W [m] and heading (ENU yaw) [rad] at the start
  /// of the boat's history, t = -Scenario::usv_history_s (the boat moves before t = 0).
  Eigen::Vector2d start_xy_w = Eigen::Vector2d::Zero();
  double start_heading_rad = 0.0;
  /// Initial surge speed over ground along the heading [m/s] (0 for a drift start).
  double start_speed_mps = 0.0;
  /// Set speed of the autopilot modes [m/s]. §5.5: about 2 m/s; calm-7mps: 7 m/s.
  double speed_mps = 2.0;
  /// kStraightLine: the line starts at the start position along start_heading_rad and is
  /// line_length_m long [m].
  double line_length_m = 2000.0;
  /// kSquarePath: side of the square [m] (the first leg along start_heading_rad, the
  /// square on its left) and whether it repeats.
  double square_side_m = 60.0;
  bool square_loop = true;
  /// kHoldHeading: heading to hold [rad].
  double hold_heading_rad = 0.0;
  /// Autopilot update period [s] (the boat's control loop; 10 Hz).
  double autopilot_period_s = 0.1;
  usv::AutopilotParams autopilot{};
};

/// Where each MPC solve starts (onboard/pilot.hpp).
using PlanInit = onboard::PlanInit;

/// Where and how the UAV starts.
struct UavStart {
  /// Horizontal distance from the boat's CoG at t = 0 [m] and the bearing of the UAV
  /// seen from the boat (ENU, from +x toward +y) [rad]. §5.4: "at least 40 m away".
  /// In StartPhase::kFollow these are ignored: the UAV starts above the pad.
  double distance_m = 45.0;
  double bearing_rad = 2.5;
  /// Altitude of the CoG above the undisturbed sea surface at the start [m] (kFull):
  /// hovering after take-off, below h_a, above the minimum-altitude guard.
  double altitude_m = 5.0;
  /// Heading at the start [rad] (kFull; kFollow starts aligned with the boat).
  double heading_rad = 0.0;
};

/// Rates of the world's loops (DESIGN.md §11). The UAV physics step is
/// FlightSimParams::dt_s (1 kHz) and the boat's usv::UsvParams::dt_s (100 Hz); every
/// period below must be a whole number of UAV physics steps.
struct WorldRates {
  double position_control_hz = 100.0;  ///< tracker + SE(3) (MRS runs its SE(3) at 100 Hz)
  double rate_control_hz = 500.0;      ///< attitude-rate loop + allocation (PX4-class inner loop)
  /// Mission state machine, estimator advance and predictor: every planner cycle at the
  /// fastest planner rate (50 Hz, §5.3); the planner itself plans at 10 or 50 Hz.
  double mission_hz = 50.0;
  double uav_imu_hz = 200.0;       ///< UAV IMU samples for the touchdown detector
  double range_finder_hz = 100.0;  ///< LIDAR-Lite v3 class, up to 500 Hz
  double trace_hz = 50.0;          ///< TraceSink rows
};

/// Thresholds of a successful landing (DESIGN.md §10). Reports state them.
struct SuccessCriteria {
  /// The UAV centre, projected on the pad plane, must be inside the pad rectangle
  /// shrunk by this margin on each side [m] (0: the rectangle itself).
  double pad_margin_m = 0.0;
  double max_vertical_impact_mps = 1.5;  ///< closing speed along the pad normal [m/s]
  double max_roll_error_deg = 15.0;      ///< |UAV roll - deck roll| [deg]
  double max_pitch_error_deg = 15.0;     ///< |UAV pitch - deck pitch| [deg]
  bool forbid_water_contact = true;      ///< the first contact must not be the water
  bool forbid_hull_contact = true;       ///< ... nor the hull outside the pad
  /// After the first deck contact (post_contact.hpp): bounce height and settle hold.
  double max_bounce_m = 0.05;  ///< issue 14: the feet leave the deck by more than 5 cm [m]
  double settle_hold_s = 2.0;  ///< issue 14: feet on the pad, motors idle, for 2 s [s]
};

struct Scenario {
  std::string name = "drift-moderate";  ///< for reports
  Method method = Method::kMpcFaa;
  StartPhase start_phase = StartPhase::kFull;

  /// Moderate sea of §5.4: CWR, A = 0.5 m, T = 5 s (sea::sea_state_preset(kModerate)).
  /// The boat starts at its still-water rest state at t = -usv_history_s, and the sea
  /// ramps up over the first ramp_s = 20 s of that history (the World sets ramp_start_s):
  /// dropped at full amplitude onto whatever wave was there, 2 of 100 drift-moderate
  /// starts capsized the boat (measured, campaign runs 13 and 56).
  sea::WaveParams waves = [] {
    sea::WaveParams w;
    w.ramp_s = 20.0;
    return w;
  }();
  usv::UsvParams usv{};
  BoatMission boat{};

  // Sensors (sensing/ defaults, each with its source there).
  sensing::UsvGnssParams usv_gnss{};
  sensing::UsvImuParams usv_imu{};
  sensing::RadioLinkParams link{};  ///< one radio for the boat's GNSS and IMU
  sensing::AprilTagParams apriltag{};
  sensing::UvdarParams uvdar{};
  sensing::UavOdometryParams uav_odometry{};
  ImuParams uav_imu{};
  RangeFinderParams range_finder{};

  /// The USV estimator on the UAV. Its pad lever arm and heave prior are the boat
  /// design's (the pad's place on the boat and the boat's still-water CoG height are
  /// known from the mechanical design): see paper_estimator_params().
  estimation::UsvEstimatorParams estimator = paper_estimator_params();
  /// Where MPC-FAA's wave identification runs (onboard/identification_worker.hpp): on a
  /// worker thread, adopted at a fixed simulated delay (deterministic: the simulator waits
  /// for the worker there) (`estimator.identification_on_worker`, `identification_delay_s`).
  /// Off: inline in the estimator's cycle, as before issue 15 item 5.
  bool identification_on_worker = true;
  onboard::IdentificationWorkerParams identification{0.5, true, true};
  /// MPC-FAA's touchdown timing (planner/touchdown_timing.hpp; `planner.touchdown_timing`).
  planner::TouchdownTimingParams touchdown_timing{};
  /// Boat history over the link before t = 0 [s]: the boat, its sensors, the link and
  /// the estimator run this long before the UAV's mission starts, so the wave-frequency
  /// identifier (60 s window, DESIGN.md §8) has the boat's IMU history when the UAV
  /// arrives ("the USV link is up" long before the approach). 0 disables.
  double usv_history_s = 60.0;

  /// Table 3's h_a, h_t, v_la, v_fa and the flare height, with the guide acceleration and
  /// the alignment time: one profile for the state machine and the planner (`landing:`).
  mission::LandingProfile landing{};
  mission::MissionParams mission{};      ///< the state machine's guards and fallbacks
  mission::TouchdownParams touchdown{};  ///< mass/gravity/gear taken from `uav` by the world
  mission::FeasibilityLimits feasibility{};

  planner::PlannerParams planner{};  ///< landing-gear height and pad extents taken from the
                                     ///< UAV and the boat by the world
  mpc::MpcParams mpc{};
  MpcNeParams mpc_ne{};  ///< used only by Method::kMpcNe

  /// The UAV (the MRS T650 of §5.1). The world copies it into flight.uav and derives the
  /// controller's physical constants (mass, inertia, rotor constants, thrust range) from
  /// it when controller_from_uav is set.
  uav::UavParams uav{};
  FlightSimParams flight{};  ///< physics step, contact materials, wind (off, as the paper)
  /// The T650 chain with a stiffer attitude loop than MRS "soft" (see
  /// paper_controller_params()).
  control::FlightControllerParams controller = paper_controller_params();
  bool controller_from_uav = true;  ///< re-derive the physical constants, keep the gains

  /// Where each MPC solve starts (the x0 of eq. 19-21).
  PlanInit plan_init{};
  /// The on-board estimate of the external acceleration on the UAV, fed to the MPC's
  /// prediction (offset-free MPC; on by default, `planner.disturbance_observer.enabled`).
  control::DisturbanceObserverParams disturbance_observer{};

  UavStart uav_start{};
  WorldRates rates{};

  /// Time limit of the run from t = 0 (mission start) [s]. §5.4's touchdown is at 35.5 s;
  /// 120 s leaves room for a few aborted landings.
  double time_limit_s = 120.0;
  /// A landing is judged to its end (post_contact.hpp): after the first deck contact the run
  /// goes on until the UAV has settled (success.settle_hold_s), tipped over or touched the
  /// hull or the water, and at most this long [s]; unsettled then is kNotSettled. 10 s: a
  /// touchdown confirmation (about 0.3 s), the 2 s hold, and room for a bounce and a second
  /// touchdown.
  double max_after_contact_s = 10.0;
  SuccessCriteria success{};

  /// Injected faults (faults.hpp; none by default: the paper's runs have none).
  std::vector<FaultSpec> faults;
  /// After the state machine gives up (Aborted), the pilot holds at a safe height
  /// (onboard::Pilot) and the run goes on this long to check that the hold is safe: no
  /// contact, above the minimum altitude at the end (Outcome::kSafeAbort) [s]. 10 s: the
  /// climb from a deck-level abort to min_altitude_m + climb_margin_m (5 m at 1 m/s) and 5 s
  /// of hover.
  double abort_hold_s = 10.0;

  /// @throws std::invalid_argument naming the first invalid field (world-level fields;
  /// the module structs are checked by their constructors when the world is built), and
  /// for the physically impossible inputs of validate_physics().
  void validate() const;
  /// Physically impossible inputs that each look valid: a sea component steeper than the
  /// breaking limit (H/L > 1/7), a UAV that starts below the highest crest.
  /// @throws std::invalid_argument naming the keys and the limit.
  void validate_physics() const;

  /// The estimator defaults with the boat's pad lever arm (usv::PadParams) and still-water
  /// CoG height (hydrostatic rest state of usv::UsvParams{}).
  static estimation::UsvEstimatorParams paper_estimator_params();
  /// The estimator the run uses: `estimator`, with the white parts of the GNSS position
  /// and AHRS heading noise taken from this scenario's sensor models where it leaves them
  /// 0. The sensors report their total accuracy, bias included, while the filter carries
  /// both biases as states; counting a bias again as white noise at 5-50 Hz would make the
  /// filter trust a slowly wandering error as if it averaged out.
  estimation::UsvEstimatorParams run_estimator_params() const;
  /// Feed the range finder's deck returns to the USV estimator (sensing::DeckRangeMeasurement).
  bool estimator_uses_range_finder = true;
  /// FlightControllerParams::from_uav(T650) with the attitude gain kq = 10 1/s (MRS "soft"
  /// 5, DESIGN.md §9). The MPC plans the attitude itself (the FAA flare matches the deck's
  /// roll and pitch, §4.1) and re-plans at 50 Hz; kq = 5 is a 0.2 s attitude time constant,
  /// two MPC steps, and the UAV lagged the planned attitude enough to oscillate in the
  /// descent (measured: +-20 deg roll, aborted landings, 1 of 4 Moderate-sea seeds in the
  /// water). kq = 10 is 0.1 s, one MPC step, still 2x slower than the 22 rad/s rate loop
  /// with the 0.03 s motors.
  static control::FlightControllerParams paper_controller_params();
};

}  // namespace deckland::sim
