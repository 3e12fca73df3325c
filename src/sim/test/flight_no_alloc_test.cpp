// The 1 kHz loop (simulator step, sensors, flight controller, new trajectories)
// allocates nothing: global operator new is counted in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "deckland/control/flight_controller.hpp"
#include "deckland/sim/uav_flight_sim.hpp"
#include "deckland/sim/uav_sensors.hpp"
#include "deckland/sim/world.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace deckland::sim {
namespace {

TEST(FlightNoAlloc, ClosedLoopStepAllocatesNothing) {
  FlightSimParams sp;
  sp.wind.enabled = true;
  UavFlightSim sim(sp, 4);
  PlaneSurfaces world;
  world.deck_plane.p_w_center = Eigen::Vector3d(0, 0, 1.0);
  sim.reset(sim.hover_state(Eigen::Vector3d(0, 0, 3.0)));
  control::FlightController ctl(control::FlightControllerParams::from_uav(uav::UavParams{}));
  UavImu imu;
  UavRangeFinder rf;
  mpc::Trajectory tr;
  tr.size = mpc::kHorizon;
  control::MotorCommand cmd;
  double sink = 0.0;
  const long before = g_allocations.load();
  for (int k = 0; k < 5000; ++k) {
    const double t = sim.time_s();
    if (k % 100 == 0) {
      for (int i = 0; i < tr.size; ++i) {
        auto& s = tr.samples[static_cast<std::size_t>(i)];
        s.t = t + 0.1 * i;
        s.p_w = Eigen::Vector3d(0.1 * s.t, 0.0, 3.0 - 0.5 * s.t);  // descend onto the deck
        s.v_w = Eigen::Vector3d(0.1, 0.0, -0.5);
      }
      ctl.set_trajectory(tr);
    }
    if (k % 10 == 0) {
      control::UavState x;
      x.p_w = sim.state().p_w;
      x.v_w = sim.state().v_w;
      x.R_w_b = sim.state().R_w_b();
      x.omega_b = sim.state().omega_b;
      cmd = ctl.update(t, x, 0.01);
      sink += rf.sample(sim, world).distance_m;
    }
    sink += imu.sample(sim).specific_force_b.x();
    RotorCommand rc;
    rc.omega_radps = cmd.omega_radps;
    sim.step(rc, world);
  }
  const long during = g_allocations.load() - before;
  EXPECT_EQ(during, 0);
  EXPECT_GE(sim.contact().first_contact_time_s, 0.0);  // the loop included contact
  EXPECT_TRUE(std::isfinite(sink));
}

// The whole world with the MPC-NE pilot (onboard/ne_pilot.hpp): from t = 0 through the wave
// identification, the descent and the touchdown, every World::step after construction.
TEST(FlightNoAlloc, MpcNeWorldStepAllocatesNothing) {
  Scenario s;
  s.method = Method::kMpcNe;
  s.start_phase = StartPhase::kFollow;
  s.waves.amplitude_m = 0.01;  // the calm preset (sea::SeaState::kCalm)
  s.waves.period_s = 1.0;
  s.time_limit_s = 100.0;  // the first descent waits for 60 s of tag data
  World w(s, 11);
  const long before = g_allocations.load();
  while (w.step()) {
  }
  const long during = g_allocations.load() - before;
  EXPECT_EQ(during, 0);
  EXPECT_GE(w.result().counters.wave_identifications, 1);  // the FFTs ran in the loop
  EXPECT_TRUE(w.result().touchdown);                       // and so did the landing
}

}  // namespace
}  // namespace deckland::sim
