/// The landing judged to its end (post_contact.hpp): scripted samples for each criterion, and
/// the flight simulator's own contact physics for a slide and a bounce.
#include "deckland/sim/post_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "deckland/sim/uav_flight_sim.hpp"

namespace deckland::sim {
namespace {

constexpr double kDt = 0.001;

/// A UAV resting on the pad centre, motors idle.
PostContactSample resting(double t) {
  PostContactSample s;
  s.t_s = t;
  s.lowest_foot_clearance_m = -0.003;  // the static deflection
  s.feet_on_pad = 4;
  s.motors_idle = true;
  s.tilt_deg = 1.0;
  return s;
}

TEST(PostContact, TipOverAngleIsTheFootGeometry) {
  EXPECT_NEAR(tip_over_angle_deg(0.18, 0.15), 50.19, 0.01);
  EXPECT_NEAR(tip_over_angle_deg(1.0, 1.0), 45.0, 1e-12);
}

TEST(PostContact, SettlesAfterTheHoldWithMotorsIdle) {
  PostContactJudge judge;
  PostContactSample s = resting(10.0);
  s.motors_idle = false;  // still armed for 0.3 s after the contact
  judge.start(s);
  double t = 10.0;
  bool done = false;
  while (!done && t < 20.0) {
    t += kDt;
    s = resting(t);
    s.motors_idle = t >= 10.3;
    done = judge.add(s);
  }
  ASSERT_TRUE(done);
  const PostContactRecord& r = judge.record();
  EXPECT_TRUE(r.settled);
  EXPECT_EQ(r.events, 0);
  EXPECT_NEAR(r.settle_time_s, 0.3, 2 * kDt);
  EXPECT_NEAR(t, 12.3, 2 * kDt);  // the 2 s hold
}

TEST(PostContact, BounceAboveFiveCentimetresIsABounceBelowIsNot) {
  for (const double peak : {0.04, 0.08}) {
    PostContactJudge judge;
    judge.start(resting(0.0));
    double t = 0.0;
    bool done = false;
    while (!done && t < 10.0) {
      t += kDt;
      PostContactSample s = resting(t);
      if (t < 0.4) {  // a hop: up and back down in 0.4 s
        s.lowest_foot_clearance_m = peak * std::sin(std::numbers::pi * t / 0.4);
        s.feet_on_pad = 0;
        s.motors_idle = false;
      }
      done = judge.add(s);
    }
    const PostContactRecord& r = judge.record();
    EXPECT_NEAR(r.max_bounce_m, peak, 1e-4) << peak;
    EXPECT_EQ((r.events & kPostBounced) != 0, peak > 0.05) << peak;
    EXPECT_TRUE(r.settled) << peak;  // it settles after the hop either way
    EXPECT_NEAR(r.settle_time_s, 0.4, 2 * kDt) << peak;
  }
}

TEST(PostContact, SlideOffThePadIsDetectedAndMeasured) {
  PostContactJudge judge;
  PostContactSample s = resting(0.0);
  s.centre_p = Eigen::Vector2d(0.2, 0.1);
  judge.start(s);
  for (double t = kDt; t < 3.0; t += kDt) {
    s = resting(t);
    s.centre_p = Eigen::Vector2d(0.2 + 0.5 * t, 0.1);  // 0.5 m/s toward the edge
    s.centre_over_pad = s.centre_p.x() <= 1.25;
    ASSERT_FALSE(judge.add(s));  // a slide does not end the judgement
  }
  const PostContactRecord& r = judge.record();
  EXPECT_EQ(r.first_event, kPostSlidOff);
  EXPECT_NEAR(r.first_event_time_s, 2.1, 2 * kDt);
  EXPECT_NEAR(r.slide_m, 1.5, 1e-3);
  EXPECT_FALSE(r.settled);  // off the pad it never rests on it
}

TEST(PostContact, TipOverHullAndWaterEndTheJudgement) {
  {
    PostContactJudge judge;
    judge.start(resting(0.0));
    PostContactSample s = resting(0.5);
    s.tilt_deg = 49.0;
    EXPECT_FALSE(judge.add(s));
    s.tilt_deg = 51.0;
    s.t_s = 0.6;
    EXPECT_TRUE(judge.add(s));
    EXPECT_EQ(judge.record().first_event, kPostTippedOver);
    EXPECT_DOUBLE_EQ(judge.record().max_tilt_deg, 51.0);
  }
  for (const bool hull : {true, false}) {
    PostContactJudge judge;
    judge.start(resting(0.0));
    PostContactSample s = resting(1.0);
    s.hull_contact = hull;
    s.water_contact = !hull;
    EXPECT_TRUE(judge.add(s));
    EXPECT_EQ(judge.record().first_event, hull ? kPostHullContact : kPostWaterContact);
  }
  // The first event in time wins: a bounce, then the water.
  PostContactJudge judge;
  judge.start(resting(0.0));
  PostContactSample s = resting(0.1);
  s.lowest_foot_clearance_m = 0.2;
  judge.add(s);
  s.t_s = 0.2;
  s.water_contact = true;
  EXPECT_TRUE(judge.add(s));
  EXPECT_EQ(judge.record().first_event, kPostBounced);
  EXPECT_EQ(judge.record().events, kPostBounced | kPostWaterContact);
}

TEST(PostContact, RejectsInvalidThresholds) {
  EXPECT_THROW(PostContactJudge(PostContactParams{0.0, 2.0, 50.0}), std::invalid_argument);
  EXPECT_THROW(PostContactJudge(PostContactParams{0.05, -1.0, 50.0}), std::invalid_argument);
  EXPECT_THROW(PostContactJudge(PostContactParams{0.05, 2.0, 95.0}), std::invalid_argument);
}

/// The flight simulator, disarmed or at full thrust, on a deck plane: the judge on its samples.
struct PhysicsRun {
  PostContactRecord record;
  bool complete = false;
};

PhysicsRun drop_on_deck(const DeckPlane& deck, bool full_thrust, double seconds) {
  FlightSimParams fp;
  UavFlightSim sim(fp);
  PlaneSurfaces world;
  world.deck_plane = deck;
  world.water_level_m = -10.0;
  // Level with the deck, feet 1 cm above it at its centre.
  UavBodyState s0 = sim.hover_state(Eigen::Vector3d::Zero());
  s0.q_w_b = Eigen::Quaterniond(deck.R_w_deck);
  s0.p_w = deck.p_w_center + deck.R_w_deck.col(2) * (fp.uav.landing_gear_height_m + 0.01);
  s0.rotor_omega_radps.setZero();
  sim.reset(s0);
  RotorCommand cmd;
  cmd.armed = false;  // dropped with the motors off
  cmd.omega_radps.setConstant(fp.uav.omega_max_radps);
  PostContactJudge judge;
  PhysicsRun run;
  const double omega_min = fp.uav.omega_min_radps;
  auto sample = [&] {
    return make_post_contact_sample(sim.time_s(), sim.state(), sim.foot_positions_w(),
                                    sim.contact(), deck, cmd.armed, omega_min, false, false);
  };
  while (sim.contact().feet_in_contact == 0 && sim.time_s() < 1.0) sim.step(cmd, world);
  judge.start(sample());
  const double t_contact = sim.time_s();
  const double t_end = t_contact + seconds;
  while (!run.complete && sim.time_s() < t_end) {
    EXPECT_EQ(sim.step(cmd, world), FlightStepStatus::kOk);
    // Full thrust: lift-off half a second after the contact.
    if (full_thrust && sim.time_s() > t_contact + 0.5) cmd.armed = true;
    run.complete = judge.add(sample());
  }
  run.record = judge.record();
  return run;
}

TEST(PostContact, ContactPhysicsFlatDeckSettlesTiltedDeckSlidesOff) {
  DeckPlane flat;
  flat.half_length_m = 1.25;
  flat.half_width_m = 0.85;
  const PhysicsRun rest = drop_on_deck(flat, false, 5.0);
  EXPECT_TRUE(rest.complete);
  EXPECT_TRUE(rest.record.settled);
  EXPECT_EQ(rest.record.events, 0);
  EXPECT_LT(rest.record.slide_m, 0.01);
  EXPECT_LT(rest.record.max_bounce_m, 0.01);

  // 40 deg > atan(mu = 0.6) = 31 deg: the skids cannot hold it.
  DeckPlane steep = flat;
  steep.R_w_deck = Eigen::AngleAxisd(40.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX())
                       .toRotationMatrix();
  const PhysicsRun slide = drop_on_deck(steep, false, 5.0);
  EXPECT_NE(slide.record.events & kPostSlidOff, 0);
  EXPECT_EQ(slide.record.first_event, kPostSlidOff);
  EXPECT_GT(slide.record.slide_m, 0.85);  // at least from the centre to the long edge
  EXPECT_FALSE(slide.record.settled);
}

TEST(PostContact, ContactPhysicsFullThrustLiftsOffAsABounce) {
  DeckPlane flat;
  flat.half_length_m = 1.25;
  flat.half_width_m = 0.85;
  const PhysicsRun hop = drop_on_deck(flat, true, 2.0);
  EXPECT_EQ(hop.record.first_event, kPostBounced);
  EXPECT_GT(hop.record.max_bounce_m, 0.05);
  EXPECT_FALSE(hop.record.settled);
}

}  // namespace
}  // namespace deckland::sim
