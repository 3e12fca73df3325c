#pragma once
/// @file
/// (internal to deckland_sim) The state of the closed-loop world (world.hpp) and its
/// per-tick steps, implemented by concern: world.cpp (construction, the boat and the
/// tick's order), world_estimation.cpp (the arrived measurements into the on-board
/// pilot), world_uav.cpp (the UAV's sensors, the pilot's cycle, the control loops) and
/// world_metrics.cpp (contacts, the touchdown metrics, the end of the run and the trace).
/// The on-board stack is one onboard::Pilot (sim/pilot_setup.hpp makes it): the world
/// feeds it what the UAV receives and flies its trajectories, and never looks inside it.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>

#include "deckland/control/flight_controller.hpp"
#include "deckland/onboard/pilot.hpp"
#include "deckland/sea/wave_field.hpp"
#include "deckland/sensing/apriltag.hpp"
#include "deckland/sensing/comm_link.hpp"
#include "deckland/sensing/uav_odometry.hpp"
#include "deckland/sensing/usv_sensors.hpp"
#include "deckland/sensing/uvdar.hpp"
#include "deckland/sim/boat_run.hpp"
#include "deckland/sim/faults.hpp"
#include "deckland/sim/pilot_port.hpp"
#include "deckland/sim/post_contact.hpp"
#include "deckland/sim/uav_flight_sim.hpp"
#include "deckland/sim/uav_sensors.hpp"
#include "deckland/sim/world.hpp"
#include "deckland/sim/world_surfaces.hpp"
#include "deckland/usv/autopilot.hpp"
#include "deckland/usv/usv.hpp"

namespace deckland::sim {

struct World::Impl {
  // --- configuration -----------------------------------------------------------------
  Scenario sc;
  std::uint64_t seed;
  double dt;
  int n_usv, n_pos, n_rate, n_mission, n_imu, n_rf, n_trace, n_autopilot;

  // --- sea and boat ----------------------------------------------------------------------
  sea::WaveField waves;
  usv::Usv boat;
  usv::Autopilot autopilot;
  long boat_steps = 0;
  usv::ThrustCommand boat_cmd{};
  PadInterpolator pad_track;  ///< the pad between the two newest boat states
  HullBox hull_box{};

  // --- boat sensors and link -------------------------------------------------------------
  sensing::UsvGnss usv_gnss;
  sensing::UsvImu usv_imu;
  sensing::RadioLink link;
  sensing::DelayQueue<sensing::UsvGnssMeasurement, 64> gnss_q;
  sensing::DelayQueue<sensing::UsvImuMeasurement, 256> imu_q;

  /// The scenario's injected faults (none: every hook is a no-op).
  FaultInjector faults;

  // --- UAV sensors --------------------------------------------------------------------------
  sensing::UavOdometryModel odom_model;
  sensing::AprilTagDetector tag;
  sensing::UvdarModel uvdar;
  sensing::DelayQueue<sensing::UavOdometry, 64> odom_q;
  sensing::DelayQueue<sensing::AprilTagMeasurement, 32> tag_q;
  sensing::DelayQueue<sensing::UvdarMeasurement, 32> uvdar_q;
  sensing::UavOdometry odom_sampled{};  ///< newest sample taken (by t_meas), for the cameras
  sensing::UavOdometry odom{};          ///< newest arrived on the UAV's computer
  bool have_odom = false;
  UavImu uav_imu;
  UavRangeFinder range_finder;
  ImuSample imu_sample{};
  RangeSample range_sample{};

  // --- the on-board stack and the flight controller -------------------------------------
  /// The scenario's method in process (make_pilot_port), or a host's port to a stack in
  /// another process.
  std::unique_ptr<PilotPort> pilot;
  control::FlightController controller;

  // --- UAV physics ---------------------------------------------------------------------------
  UavFlightSim uav;
  WorldSurfaces surfaces;
  RotorCommand rotor_cmd{};

  // --- run bookkeeping --------------------------------------------------------------------------
  long k = 0;  ///< UAV ticks since t = 0
  double t = 0.0;
  bool finished = false;
  double t_last_descent = kNaN;
  double t_end_limit = 0.0;  ///< run ends at this time (time limit, settle, after contact)
  bool deck_contact_done = false;
  /// After the first deck contact: the landing judged to its end (post_contact.hpp).
  PostContactJudge post_judge;
  bool aborted = false;  ///< the state machine is in Aborted: the safe hold is being checked
  long fault_dropped = 0;
  RunResult result;
  TraceRow row{};
  double solve_us_pending = kNaN;  ///< solve time of a plan not yet in a trace row [us]

  // --- methods (world.cpp, world_estimation.cpp, world_uav.cpp, world_metrics.cpp) ---
  Impl(const Scenario& s, std::uint64_t sd, std::unique_ptr<PilotPort> port);
  static const Scenario& validated(const Scenario& s) {
    s.validate();
    return s;
  }
  void start_boat();
  /// One boat step (its own RK4), its autopilot and its sensors over the link.
  void step_boat();
  /// Keeps the boat strictly ahead of the UAV time t (for the interpolation).
  void boat_ahead_of(double t_now) {
    while (!finished && boat.time() <= t_now + 1e-9) step_boat();
  }
  math::EulerState pad_truth_at(double tq) const;
  void update_surfaces(double tq);
  /// The boat's history before t = 0: boat, sensors, link, estimator.
  void run_history();
  void start_uav();
  /// A boat measurement over the radio into its queue, through the injected link faults
  /// (an outage loses it, a latency spike delays it; delivery stays in order).
  template <class M, std::size_t N>
  void send_boat(sensing::DelayQueue<M, N>& queue, M m) {
    if (!m.valid) return;
    if (faults.link_down(m.t_arrival)) {
      ++fault_dropped;
      return;
    }
    const double extra_s = faults.extra_latency_s(m.t_arrival);
    if (extra_s == 0.0) {
      sensing::send(link, queue, m);
      return;
    }
    const std::optional<double> arrival = link.transmit(m.t_arrival);
    if (!arrival) return;
    m.t_arrival = *arrival + extra_s;
    queue.push(m);
  }
  /// The end of the run at its time limit or hold end: the outcome without a deck contact.
  Outcome outcome_without_contact() const;
  /// Delivers every boat and visual measurement that has arrived by t_now to the pilot.
  void feed_pilot(double t_now);
  /// True if a point r_p in the pad frame lies over the pad rectangle shrunk by margin_m.
  bool inside_pad(const Eigen::Vector3d& r_p, double margin_m) const {
    return std::abs(r_p.x()) <= 0.5 * sc.usv.pad.length_m - margin_m &&
           std::abs(r_p.y()) <= 0.5 * sc.usv.pad.width_m - margin_m;
  }
  sensing::BodyTruth uav_truth() const;
  math::EulerState uav_truth_state() const;
  void sample_uav_sensors();
  void mission_cycle(TraceSink* sink);
  void on_transition(const mission::MissionEvent& e);
  control::UavState controller_state() const;
  void control_step();
  void check_contact();
  /// The ground-truth sample of the post-contact judge now.
  PostContactSample post_contact_sample(bool hull_now, bool water_now) const;
  /// The run's outcome from the touchdown outcome and the post-contact record.
  Outcome judged_outcome() const;
  void end_on_contact(std::string_view surface, Outcome o);
  void compute_metrics(const UavBodyState& s, double tc);
  void diverged();
  void finish();
  /// Everything at the current time t after the physics step (and at t = 0).
  void after_physics(TraceSink* sink = nullptr);
  bool step(TraceSink* sink);
  void trace(TraceSink& sink);
};

}  // namespace deckland::sim
