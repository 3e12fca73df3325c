#pragma once
/// @file
/// The closed-loop world of the paper's Fig. 5 (DESIGN.md §10-11): sea and boat, the
/// boat's sensors over the radio link, the on-board visual sensors, the USV estimator and
/// predictor, the landing state machine, the MPC trajectory generator, the flight
/// controller and the UAV flight simulator, with the touchdown detector and the
/// ground-truth landing metrics.
///
/// One World tick is one UAV physics step (1 kHz). Per tick, in this order:
///  1. the boat is kept one USV step (100 Hz, its own RK4) ahead of the UAV; the deck
///     at UAV time is interpolated between the two boat states (contact, sensors);
///  2. the boat's GNSS and IMU sample at USV time and go over the radio link into delay
///     queues; the UAV's odometry, AprilTag and UVDAR sample at UAV time and wait in
///     delay queues for their processing latency (measurements are used only once
///     t >= t_arrival);
///  3. the touchdown detector samples the UAV IMU, the range finder and the commanded
///     thrust (never the contact ground truth);
///  4. every mission cycle (50 Hz): arrived measurements go to the estimator, which
///     advances to now; the predictor gives the pad over 20 x 0.1 s; the state machine
///     updates from the UAV odometry and the prediction; the planner plans when due
///     (10 Hz NAVIGATION, 50 Hz FOLLOW/LANDING) and hands its trajectory to the tracker;
///  5. the position loop (100 Hz) and the rate loop + allocation (500 Hz) update from the
///     latest UAV odometry and gyro;
///  6. the UAV physics step with the feet against the deck (the pad rectangle) and the
///     water; the hull outside the pad is checked separately;
///  7. at the first foot contact the metrics are taken from ground truth.
/// The run ends at Landed (+ settle), at a water or hull contact, at Aborted, at a
/// numerical divergence, or at the time limit.
///
/// No I/O, no globals; everything is allocated at construction.

#include <cstdint>
#include <memory>

#include "deckland/mission/state.hpp"
#include "deckland/sea/wave_field.hpp"
#include "deckland/sim/pilot_port.hpp"
#include "deckland/sim/run_result.hpp"
#include "deckland/sim/scenario.hpp"

namespace deckland::sim {

class World;

/// One landing: a pure function of (scenario, seed).
/// @throws std::invalid_argument if the scenario (or a module's parameters) is invalid.
RunResult run_landing(const Scenario& scenario, std::uint64_t seed, TraceSink* sink = nullptr);

/// The seed of one random stream of a run (SplitMix64 of seed and stream id).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

/// The random streams of a run. Tools that rebuild part of the world (`deckland estimate`)
/// use the same ids, so one seed gives the same sea and the same boat sensors.
enum Stream : std::uint64_t {
  kWaves = 1,
  kUsvGnss,
  kUsvImu,
  kLink,
  kAprilTag,
  kUvdar,
  kOdometry,
  kUavImu,
  kRangeFinder,
  kFlight,
  kFaults,        ///< the injected faults' random parts (faults.hpp)
  kWander = 101,  ///< `deckland estimate`'s UAV wander
};

/// The run's sea: the scenario's waves with the run's phases, ramping up from the start
/// of the boat's history at t_start_s (Scenario::waves).
sea::WaveParams seeded_waves(const Scenario& s, std::uint64_t seed, double t_start_s);

/// The world, stepwise (tests and tools); run_landing() is World(s, seed).run(sink).
class World {
 public:
  /// @throws std::invalid_argument for an invalid scenario.
  World(const Scenario& scenario, std::uint64_t seed);
  /// The same world with the on-board stack behind `port` (a software-in-the-loop host's;
  /// nullptr: the scenario's method in process).
  World(const Scenario& scenario, std::uint64_t seed, std::unique_ptr<PilotPort> port);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// One UAV physics step. Returns false once the run has ended.
  bool step(TraceSink* sink = nullptr);
  /// Steps until the end and returns the result.
  RunResult run(TraceSink* sink = nullptr);

  double time_s() const;
  bool finished() const;
  mission::State mission_state() const;
  const RunResult& result() const;  ///< so far (final after the end)
  const Scenario& scenario() const;
  /// The sea the run uses (the scenario's waves with the run's seeded phases).
  const sea::WaveField& waves() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deckland::sim
