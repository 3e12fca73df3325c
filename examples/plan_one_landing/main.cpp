// Plans one landing onto a recorded deck with deckland's on-board stack, as a flight
// stack of your own would: it feeds onboard::FaaPilot the measurements a UAV receives and
// cycles it at 50 Hz, and flies its trajectories with an ideal tracker.
//
// The deck is a recording of a WAM-V's pad (t, x, y, z, roll, pitch, yaw, vx, vy, vz,
// roll_rate, pitch_rate, yaw_rate at 10 Hz, ENU/FLU as in deckland; z shifted to put the
// deck 1 m above the sea on average). From it the program
// makes what the UAV would receive: the boat's GNSS (10 Hz, 0.3 m) and AHRS (50 Hz) over
// the link with 50 ms of latency, and an AprilTag fix of the pad (15 Hz, 5 cm, 60 ms
// latency) while the pad is in the camera's view. The UAV is kinematic: it is exactly
// where the last trajectory puts it, and reports touchdown (low thrust, the deck's
// support, the range finder's deck reading) once its feet reach the deck.
//
// Usage: plan_one_landing DECK.csv      exit 0 when the pilot reached Landed.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "deckland/math/rotation.hpp"
#include "deckland/onboard/faa_pilot.hpp"

namespace {

using deckland::math::EulerState;
namespace onboard = deckland::onboard;
namespace sensing = deckland::sensing;
namespace math = deckland::math;

struct Deck {
  std::vector<double> t;
  std::vector<EulerState> pad;
  /// Linear interpolation, clamped.
  EulerState at(double tq) const {
    if (tq <= t.front()) return pad.front();
    if (tq >= t.back()) return pad.back();
    const auto i = static_cast<std::size_t>((tq - t.front()) / (t[1] - t[0]));
    const std::size_t j = std::min(i, t.size() - 2);
    const double s = (tq - t[j]) / (t[j + 1] - t[j]);
    const math::Vector12 x = (1 - s) * pad[j].to_vector() + s * pad[j + 1].to_vector();
    EulerState e = EulerState::from_vector(x);
    e.euler.z() = pad[j].euler.z() + s * math::wrap_angle(pad[j + 1].euler.z() - pad[j].euler.z());
    return e;
  }
};

bool load_deck(const std::string& path, Deck& deck) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return false;  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() != 13) return false;
    math::Vector12 x;
    for (int i = 0; i < 12; ++i) x(i) = v[static_cast<std::size_t>(i + 1)];
    // The recording's z is in its own frame, not above the sea (data/README.md): its mean,
    // -1.3 m, is put at the 1 m deck height of a WAM-V above the water (z = 0, DESIGN.md §2).
    x(2) += 2.3;
    deck.t.push_back(v[0]);
    deck.pad.push_back(EulerState::from_vector(x));
  }
  return deck.t.size() > 100;
}

/// The ideal tracker: the trajectory's state at t (linear between its 0.1 s samples).
EulerState fly(const deckland::mpc::Trajectory& tr, double t) {
  const auto& s = tr.samples;
  std::size_t i = 0;
  while (i + 2 < static_cast<std::size_t>(tr.size) && s[i + 1].t <= t) ++i;
  const double a = std::clamp((t - s[i].t) / (s[i + 1].t - s[i].t), 0.0, 1.0);
  EulerState x;
  x.p_w = (1 - a) * s[i].p_w + a * s[i + 1].p_w;
  x.v_w = (1 - a) * s[i].v_w + a * s[i + 1].v_w;
  x.euler = (1 - a) * s[i].euler + a * s[i + 1].euler;
  x.euler_rate = (1 - a) * s[i].euler_rate + a * s[i + 1].euler_rate;
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DECK.csv\n", argv[0]);
    return 2;
  }
  Deck deck;
  if (!load_deck(argv[1], deck)) {
    std::fprintf(stderr, "%s: expected a deck CSV of 13 columns and > 100 rows\n", argv[1]);
    return 2;
  }

  // The paper's profile and weights (the defaults); the UAV starts hovering at h_t above
  // the deck, so the approach altitude is its start altitude.
  onboard::FaaPilotParams params;
  const double t_start = deck.t.front() + 30.0;  // 30 s of the boat's history first
  EulerState uav;
  uav.p_w = deck.at(t_start).p_w + Eigen::Vector3d(1.5, -1.0, 7.0);
  uav.euler.z() = deck.at(t_start).euler.z();
  params.pilot.landing.approach_altitude_m = uav.p_w.z();
  const Eigen::Vector3d r_b_pad = params.estimator.r_b_pad;
  onboard::FaaPilot pilot(params);

  const double dt = 0.002;  // 500 Hz host loop
  const double latency_link = 0.05, latency_tag = 0.06;
  deckland::mpc::Trajectory plan{};
  double t_touchdown = std::nan("");
  EulerState pad_at_touchdown;
  int n_plans = 0;
  for (long k = 0;; ++k) {
    const double t = deck.t.front() + static_cast<double>(k) * dt;
    if (t > deck.t.back() - 3.0) break;
    const EulerState pad = deck.at(t - latency_link);
    if (k % 50 == 0) {  // GNSS, 10 Hz, antenna above the pad (r_b_antenna = r_b_pad)
      sensing::UsvGnssMeasurement g;
      g.t_meas = t - latency_link;
      g.t_arrival = t;
      g.valid = true;
      g.status = sensing::MeasurementStatus::kOk;
      g.p_w_antenna = pad.p_w;
      g.r_b_antenna = r_b_pad;
      g.cov_p_w = Eigen::Matrix3d::Identity() * 0.3 * 0.3;
      pilot.add(g);
    }
    if (k % 10 == 0) {  // AHRS, 50 Hz
      sensing::UsvImuMeasurement m;
      m.t_meas = t - latency_link;
      m.t_arrival = t;
      m.valid = true;
      m.status = sensing::MeasurementStatus::kOk;
      m.euler_w_b = pad.euler;
      m.q_w_b = math::quaternion_from_euler(pad.euler);
      m.cov_att_w = Eigen::Vector3d(1e-4, 1e-4, 1e-3).asDiagonal();
      m.omega_b = math::body_rate_from_euler_rate(pad.euler, pad.euler_rate);
      m.cov_omega_b = Eigen::Matrix3d::Identity() * 1e-5;
      pilot.add(m);
    }
    if (t < t_start) {  // the companion computer estimates before the mission starts
      if (k % 10 == 0) pilot.advance_estimation(t);
      continue;
    }
    const double t_air = t - t_start;
    if (plan.valid()) uav = fly(plan, t);
    const EulerState pad_now = deck.at(t);
    const double feet = uav.p_w.z() - 0.15 - pad_now.p_w.z();
    const bool on_deck = feet <= 0.0;
    if (on_deck && std::isnan(t_touchdown)) {
      t_touchdown = t;
      pad_at_touchdown = pad_now;
    }
    if (!std::isnan(t_touchdown)) uav.p_w.z() = pad_now.p_w.z() + 0.15;  // standing on it

    if (k % 5 == 0) {  // odometry, 100 Hz
      sensing::UavOdometry o;
      o.t_meas = o.t_arrival = t;
      o.valid = true;
      o.status = sensing::MeasurementStatus::kOk;
      o.p_w_c = uav.p_w;
      o.euler_w_c = uav.euler;
      o.R_w_c = math::rotation_from_euler(uav.euler);
      o.v_w_c = uav.v_w;
      o.omega_c = math::body_rate_from_euler_rate(uav.euler, uav.euler_rate);
      pilot.add(o);
    }
    const Eigen::Vector3d rel = uav.p_w - deck.at(t - latency_tag).p_w;
    if (k % 33 == 0 && rel.z() > 1.3 && rel.head<2>().norm() < 0.8 * rel.z()) {
      sensing::AprilTagMeasurement a;  // in view: above 1.3 m, inside the camera's cone
      const EulerState p = deck.at(t - latency_tag);
      a.t_meas = t - latency_tag;
      a.t_arrival = t;
      a.valid = true;
      a.status = sensing::MeasurementStatus::kOk;
      a.p_w_pad = p.p_w;
      a.R_w_pad = math::rotation_from_euler(p.euler);
      a.euler_w_pad = p.euler;
      a.cov_w =
          (Eigen::Matrix<double, 6, 1>() << 0.05 * 0.05, 0.05 * 0.05, 0.05 * 0.05, 1e-4, 1e-4, 1e-4)
              .finished()
              .asDiagonal();
      pilot.add(a);
    }
    if (k % 10 == 0) {  // range finder and the touchdown detector's IMU, 50 Hz
      pilot.add(onboard::RangeReturn{t, true, std::max(feet, 0.0) + 0.10});
      const double hover = params.pilot.uav.mass_kg * params.pilot.uav.gravity_mps2;
      pilot.add(onboard::TouchdownSample{t, on_deck ? 0.2 * hover : hover, 9.81});
    }
    if (k % 10 != 0) continue;
    const onboard::CycleOutput& out = pilot.cycle({t, true, true});
    if (out.transitioned) {
      std::printf("%7.2f s  %s -> %s\n", t_air, deckland::mission::to_string(out.event.from).data(),
                  deckland::mission::to_string(out.event.to).data());
    }
    if (out.trajectory != nullptr) {
      plan = *out.trajectory;
      ++n_plans;
    }
    if (out.state == deckland::mission::State::kLanded) {
      const Eigen::Vector3d e = math::rotation_from_euler(pad_at_touchdown.euler).transpose() *
                                (uav.p_w - pad_at_touchdown.p_w);
      std::printf(
          "landed: %d plans, touchdown %.2f s after the start, %.3f m from the pad centre\n",
          n_plans, t_touchdown - t_start, std::hypot(e.x(), e.y()));
      return 0;
    }
    if (out.state == deckland::mission::State::kAborted) break;
  }
  std::printf("no landing: the pilot ended in %s\n",
              deckland::mission::to_string(pilot.mission().state()).data());
  return 1;
}
