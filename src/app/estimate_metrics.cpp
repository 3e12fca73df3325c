/// Bookkeeping and report of `deckland estimate` (estimate_metrics.hpp).
#include "estimate_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "deckland/math/rotation.hpp"
#include "deckland/sensing/truth.hpp"

namespace deckland::app {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

const char* status_name(int s) {
  switch (static_cast<sensing::MeasurementStatus>(s)) {
    case sensing::MeasurementStatus::kOk:
      return "ok";
    case sensing::MeasurementStatus::kDropout:
      return "dropout";
    case sensing::MeasurementStatus::kInvalidInput:
      return "invalid_input";
    case sensing::MeasurementStatus::kOutOfFov:
      return "out_of_fov";
    case sensing::MeasurementStatus::kOutOfRange:
      return "out_of_range";
    case sensing::MeasurementStatus::kTooSmall:
      return "too_small";
  }
  return "unknown";
}

const char* add_name(int r) {
  switch (static_cast<estimation::AddResult>(r)) {
    case estimation::AddResult::kQueued:
      return "queued";
    case estimation::AddResult::kInvalidFlag:
      return "invalid_flag";
    case estimation::AddResult::kNonFinite:
      return "nonfinite";
    case estimation::AddResult::kBadCovariance:
      return "bad_covariance";
    case estimation::AddResult::kTooOld:
      return "too_old";
    case estimation::AddResult::kNotInitialized:
      return "not_initialized";
    case estimation::AddResult::kBufferFull:
      return "buffer_full";
    case estimation::AddResult::kRepeated:
      return "repeated";
  }
  return "unknown";
}

const char* sensor_name(int s) {
  switch (static_cast<Sensor>(s)) {
    case Sensor::kGnss:
      return "usv_gnss";
    case Sensor::kImu:
      return "usv_imu";
    case Sensor::kTag:
      return "apriltag";
    case Sensor::kUvdar:
      return "uvdar";
    case Sensor::kCount:
      break;
  }
  return "unknown";
}

double nan_if_empty(double sum2, long n) {
  return n > 0 ? std::sqrt(sum2 / static_cast<double>(n))
               : std::numeric_limits<double>::quiet_NaN();
}

/// JSON numbers: NaN becomes null.
nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

std::string fmt_horizon(double h) {
  return fmt::format("{:.1f}", h);
}

/// Mean, std and the largest |x - centre| of a series (centre: 0 or the mean).
struct Series {
  std::vector<double> x;
  void add(double v) { x.push_back(v); }
  nlohmann::json stats(bool about_mean, double scale) const {
    double mean = 0.0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(std::max<std::size_t>(1, x.size()));
    double var = 0.0, mx = 0.0;
    const double c = about_mean ? mean : 0.0;
    for (double v : x) {
      var += (v - mean) * (v - mean);
      mx = std::max(mx, std::abs(v - c));
    }
    var /= static_cast<double>(std::max<std::size_t>(1, x.size()));
    return {{"mean", mean * scale}, {"std", std::sqrt(var) * scale}, {"max", mx * scale}};
  }
};

}  // namespace

// ---- SensorCounters ----------------------------------------------------------------------

void SensorCounters::count_status(Sensor s, sensing::MeasurementStatus st) {
  const int i = static_cast<int>(st);
  if (i >= 0 && i < kStatuses)
    ++s_[static_cast<std::size_t>(s)].status[static_cast<std::size_t>(i)];
}

void SensorCounters::count_gnss(const sensing::UsvGnssMeasurement& m, bool delivered) {
  count_status(Sensor::kGnss, m.status);
  if (delivered) ++s_[static_cast<std::size_t>(Sensor::kGnss)].delivered;
}

void SensorCounters::count_imu(const sensing::UsvImuMeasurement& m, bool delivered) {
  count_status(Sensor::kImu, m.status);
  if (delivered) ++s_[static_cast<std::size_t>(Sensor::kImu)].delivered;
}

void SensorCounters::count_tag(const sensing::AprilTagMeasurement& m) {
  count_status(Sensor::kTag, m.status);
  if (m.valid) ++s_[static_cast<std::size_t>(Sensor::kTag)].delivered;
}

void SensorCounters::count_uvdar(const sensing::UvdarMeasurement& m) {
  count_status(Sensor::kUvdar, m.status);
  if (m.valid) ++s_[static_cast<std::size_t>(Sensor::kUvdar)].delivered;
}

void SensorCounters::count_tag_geometry(sensing::MeasurementStatus st) {
  const int i = static_cast<int>(st);
  if (i >= 0 && i < kStatuses) ++tag_geometry_[static_cast<std::size_t>(i)];
}

void SensorCounters::count_add(Sensor s, estimation::AddResult r) {
  const int i = static_cast<int>(r);
  if (i >= 0 && i < kAddResults) ++s_[static_cast<std::size_t>(s)].add[static_cast<std::size_t>(i)];
}

nlohmann::json SensorCounters::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (int s = 0; s < static_cast<int>(Sensor::kCount); ++s) {
    const PerSensor& p = s_[static_cast<std::size_t>(s)];
    nlohmann::json status = nlohmann::json::object();
    std::uint64_t samples = 0;
    for (int i = 0; i < kStatuses; ++i) {
      status[status_name(i)] = p.status[static_cast<std::size_t>(i)];
      samples += p.status[static_cast<std::size_t>(i)];
    }
    nlohmann::json add = nlohmann::json::object();
    for (int i = 0; i < kAddResults; ++i) add[add_name(i)] = p.add[static_cast<std::size_t>(i)];
    const bool boat = s == static_cast<int>(Sensor::kGnss) || s == static_cast<int>(Sensor::kImu);
    out[sensor_name(s)] = {{"samples", samples},
                           {"by_status", status},
                           {boat ? "delivered_over_link" : "valid", p.delivered},
                           {"estimator_add", add}};
  }
  std::uint64_t n = 0;
  for (auto c : tag_geometry_) n += c;
  nlohmann::json geo = nlohmann::json::object();
  for (int i = 0; i < kStatuses; ++i)
    geo[status_name(i)] = tag_geometry_[static_cast<std::size_t>(i)];
  out["apriltag_geometry"] = {
      {"uav_steps", n},
      {"by_status", geo},
      {"in_view_fraction",
       n > 0 ? static_cast<double>(tag_geometry_[0]) / static_cast<double>(n) : 0.0}};
  return out;
}

// ---- ErrorSum -------------------------------------------------------------------------------

double ErrorSum::rmse() const {
  return nan_if_empty(norm2, n);
}

Eigen::Vector3d ErrorSum::axis_rmse() const {
  return Eigen::Vector3d(nan_if_empty(axis2.x(), n), nan_if_empty(axis2.y(), n),
                         nan_if_empty(axis2.z(), n));
}

// ---- EstimateMetrics ------------------------------------------------------------------------

EstimateMetrics::EstimateMetrics(double dt, double t0, long n_history, long n_run,
                                 double identifier_window_s)
    : dt_(dt), t0_(t0), n_history_(n_history), identifier_window_s_(identifier_window_s) {
  truth_.resize(static_cast<std::size_t>(n_history + n_run + 1));
  predictions_.reserve(static_cast<std::size_t>(n_run / 10 + 1));
}

void EstimateMetrics::record_truth(long k, const usv::Usv& boat) {
  if (k < 0 || k >= static_cast<long>(truth_.size())) return;
  Truth& tr = truth_[static_cast<std::size_t>(k)];
  tr.pad = boat.pad_state().euler_state;
  const usv::UsvState& s = boat.state();
  tr.z_cog = s.p_w.z();
  const Eigen::Vector3d e = math::euler_from_rotation(s.R_w_b());
  tr.roll = e.x();
  tr.pitch = e.y();
  tr.v_xy = s.v_w().head<2>();
  // Low-passed over ground velocity (tau 5 s: the mean motion without the wave orbits), for
  // the encounter frequencies.
  constexpr double kTau = 5.0;
  tr.v_xy_lp =
      k > 0 ? truth_[static_cast<std::size_t>(k - 1)].v_xy_lp +
                  (tr.v_xy - truth_[static_cast<std::size_t>(k - 1)].v_xy_lp) * (dt_ / (kTau + dt_))
            : tr.v_xy;
}

void EstimateMetrics::record_uav(long k, const Eigen::Vector3d& uav_true_w,
                                 const Eigen::Vector3d& uav_odom_w) {
  if (k < 0 || k >= static_cast<long>(truth_.size())) return;
  truth_[static_cast<std::size_t>(k)].uav_true = uav_true_w;
  truth_[static_cast<std::size_t>(k)].uav_odom = uav_odom_w;
}

void EstimateMetrics::record_estimate(const estimation::UsvEstimator& est, bool visual, bool tag) {
  const long k = std::lround((est.time() - t0_) / dt_);
  if (k < n_history_ || k >= static_cast<long>(truth_.size())) return;
  const math::EulerState& tr = truth_[static_cast<std::size_t>(k)].pad;
  const math::EulerState e = estimation::pad_state(est.x(), est.params().r_b_pad);
  const Eigen::Vector3d dp = e.p_w - tr.p_w;
  const Eigen::Vector3d dtheta = sensing::so3_log(math::rotation_from_euler(e.euler) *
                                                  math::rotation_from_euler(tr.euler).transpose());
  Eigen::Vector3d deuler = e.euler - tr.euler;
  for (int i = 0; i < 3; ++i) deuler(i) = math::wrap_angle(deuler(i));
  const Eigen::Vector3d dv = e.v_w - tr.v_w;
  const Eigen::Vector3d drate = e.euler_rate - tr.euler_rate;
  const Truth& tk = truth_[static_cast<std::size_t>(k)];
  const Eigen::Vector3d drel = (e.p_w - tk.uav_odom) - (tr.p_w - tk.uav_true);
  for (const Part part : {kAll, visual ? kVisual : kNoVisual, tag ? kTag : kNoTag}) {
    if (drel.allFinite()) relative_position_[part].add(drel, drel);
    err_[kPosition][part].add(dp, dp);
    err_[kAttitude][part].add(dtheta, deuler);
    err_[kVelocity][part].add(dv, dv);
    err_[kEulerRate][part].add(drate, drate);
  }
}

void EstimateMetrics::record_prediction(long k_run, const estimation::PadPrediction& ours,
                                        const estimation::PadPrediction& cv) {
  PredictionRecord r;
  r.k_run = k_run;
  for (std::size_t h = 0; h < kHorizonIndex.size(); ++h) {
    const auto i = static_cast<std::size_t>(kHorizonIndex[h]);
    r.ours[h] = Eigen::Vector3d(ours.samples[i].p_w.z(), ours.samples[i].euler.x(),
                                ours.samples[i].euler.y());
    r.cv[h] =
        Eigen::Vector3d(cv.samples[i].p_w.z(), cv.samples[i].euler.x(), cv.samples[i].euler.y());
  }
  predictions_.push_back(r);
}

nlohmann::json EstimateMetrics::motion_json() const {
  Series heave, roll, pitch, speed, pad_z;
  for (long k = n_history_; k < static_cast<long>(truth_.size()); ++k) {
    const Truth& tr = truth_[static_cast<std::size_t>(k)];
    heave.add(tr.z_cog);
    roll.add(tr.roll);
    pitch.add(tr.pitch);
    speed.add(tr.v_xy.norm());
    pad_z.add(tr.pad.p_w.z());
  }
  const nlohmann::json h = heave.stats(true, 1.0);
  const nlohmann::json r = roll.stats(false, kRadToDeg);
  const nlohmann::json p = pitch.stats(false, kRadToDeg);
  const nlohmann::json sp = speed.stats(false, 1.0);
  return {
      {"heave_m",
       {{"std", h["std"]}, {"max", h["max"]}, {"note", "CoG z about its mean; max |z - mean|"}}},
      {"pad_z_std_m", pad_z.stats(true, 1.0)["std"]},
      {"roll_deg", {{"mean", r["mean"]}, {"std", r["std"]}, {"max", r["max"]}}},
      {"pitch_deg", {{"mean", p["mean"]}, {"std", p["std"]}, {"max", p["max"]}}},
      {"speed_mps", {{"mean", sp["mean"]}, {"max", sp["max"]}}}};
}

nlohmann::json EstimateMetrics::estimation_json() const {
  struct Q {
    const char* key;
    double paper;
    std::array<const char*, 3> axes;
  };
  const std::array<Q, kQuantities> qs{
      {{"position_m", kPaperPositionRmseM, {"x", "y", "z"}},
       {"attitude_rad", kPaperAttitudeRmseRad, {"roll", "pitch", "yaw"}},
       {"velocity_mps", kPaperVelocityRmseMps, {"x", "y", "z"}},
       {"euler_rate_radps", kPaperEulerRateRmseRadps, {"roll", "pitch", "yaw"}}}};
  nlohmann::json out = {
      {"frame",
       "pad: the landing-pad frame P (centre of the deck), as the MPC uses it; the error is "
       "the norm of the 3-vector (attitude: rotation vector of R_est R_true^T), per axis: "
       "components (attitude: wrapped Euler-angle differences). visual: a valid AprilTag or "
       "UVDAR measurement taken within the visual window; tag: an AprilTag one"}};
  for (std::size_t q = 0; q < qs.size(); ++q) {
    nlohmann::json j;
    const char* parts[kParts] = {"all", "visual", "no_visual", "tag", "no_tag"};
    for (int part = 0; part < kParts; ++part) {
      const ErrorSum& s = err_[q][static_cast<std::size_t>(part)];
      j[parts[part]] = num(s.rmse());
      const Eigen::Vector3d a = s.axis_rmse();
      nlohmann::json ax;
      for (int i = 0; i < 3; ++i) ax[qs[q].axes[static_cast<std::size_t>(i)]] = num(a(i));
      j[std::string(parts[part]) + "_axes"] = ax;
    }
    j["paper"] = qs[q].paper;
    j["visual_over_paper"] = num(err_[q][kVisual].rmse() / qs[q].paper);
    out[qs[q].key] = j;
  }
  {
    nlohmann::json j;
    const char* parts[kParts] = {"all", "visual", "no_visual", "tag", "no_tag"};
    for (int part = 0; part < kParts; ++part) {
      const ErrorSum& s = relative_position_[static_cast<std::size_t>(part)];
      j[parts[part]] = num(s.rmse());
      const Eigen::Vector3d a = s.axis_rmse();
      j[std::string(parts[part]) + "_axes"] = {
          {"x", num(a.x())}, {"y", num(a.y())}, {"z", num(a.z())}};
    }
    j["note"] =
        "error of the pad position relative to the UAV: (estimated pad - UAV odometry) - (true "
        "pad - true UAV); the UAV's odometry drift, common to the UAV and to the pad it sees, "
        "cancels";
    out["relative_position_m"] = j;
  }
  const long n_all = err_[kPosition][kAll].n, n_vis = err_[kPosition][kVisual].n;
  out["samples"] = {{"all", n_all},
                    {"visual", n_vis},
                    {"no_visual", err_[kPosition][kNoVisual].n},
                    {"tag", err_[kPosition][kTag].n},
                    {"no_tag", err_[kPosition][kNoTag].n}};
  out["tag_fraction"] =
      n_all > 0 ? static_cast<double>(err_[kPosition][kTag].n) / static_cast<double>(n_all) : 0.0;
  out["visual_fraction"] =
      n_all > 0 ? static_cast<double>(n_vis) / static_cast<double>(n_all) : 0.0;
  return out;
}

nlohmann::json EstimateMetrics::prediction_json() const {
  // sums[quantity][horizon][ours/cv]
  std::array<std::array<std::array<double, 2>, 3>, 3> sum2{};
  std::array<long, 3> n{};
  for (const PredictionRecord& r : predictions_) {
    for (std::size_t h = 0; h < kHorizonsS.size(); ++h) {
      const long k = n_history_ + r.k_run + std::lround(kHorizonsS[h] / dt_);
      if (k >= static_cast<long>(truth_.size())) continue;
      const math::EulerState& tr = truth_[static_cast<std::size_t>(k)].pad;
      const Eigen::Vector3d truth(tr.p_w.z(), tr.euler.x(), tr.euler.y());
      for (int q = 0; q < 3; ++q) {
        double eo = r.ours[h](q) - truth(q), ec = r.cv[h](q) - truth(q);
        if (q > 0) {
          eo = math::wrap_angle(eo);
          ec = math::wrap_angle(ec);
        }
        sum2[static_cast<std::size_t>(q)][h][0] += eo * eo;
        sum2[static_cast<std::size_t>(q)][h][1] += ec * ec;
      }
      ++n[h];
    }
  }
  const std::array<const char*, 3> keys{"pad_z_m", "roll_rad", "pitch_rad"};
  nlohmann::json out = {
      {"note",
       "RMSE of the predicted pad z, roll and pitch at each horizon against the truth; "
       "ours: estimation::UsvPredictor from the filter's posterior; constant_velocity: "
       "positions and Euler angles advanced with the estimated velocity and Euler rates of "
       "the same pad estimate"},
      {"predictions", predictions_.size()}};
  for (std::size_t q = 0; q < keys.size(); ++q) {
    nlohmann::json j;
    for (std::size_t h = 0; h < kHorizonsS.size(); ++h) {
      const double o = nan_if_empty(sum2[q][h][0], n[h]), c = nan_if_empty(sum2[q][h][1], n[h]);
      j[fmt_horizon(kHorizonsS[h])] = {
          {"ours", num(o)}, {"constant_velocity", num(c)}, {"ratio", num(o / c)}, {"n", n[h]}};
    }
    out[keys[q]] = j;
  }
  return out;
}

nlohmann::json EstimateMetrics::frequencies_json(const estimation::UsvEstimator& est,
                                                 const sea::WaveField& waves) const {
  // Encounter frequencies over the identifier's last window: omega_e = |omega - k d . v|,
  // with v the boat's low-passed velocity over ground (the boat sees the waves Doppler-
  // shifted); min and max show how much it changed over the window (turns), `now` is the
  // value at the end of the run, where the estimator's oscillators should be.
  const long k_end = static_cast<long>(truth_.size()) - 1;
  const long k_begin = std::max(n_history_, k_end - std::lround(identifier_window_s_ / dt_));
  nlohmann::json comps = nlohmann::json::array();
  std::vector<double> enc_now;
  for (int i = 0; i < waves.num_components(); ++i) {
    const sea::WaveComponent& c = waves.component(i);
    auto met = [&](long k) {
      const Eigen::Vector2d& v = truth_[static_cast<std::size_t>(k)].v_xy_lp;
      return std::abs(c.omega_radps - c.wavenumber_radpm * c.direction.dot(v));
    };
    double sum = 0.0, mn = std::numeric_limits<double>::infinity(), mx = 0.0;
    long n = 0;
    for (long k = k_begin; k <= k_end; ++k) {
      const double we = met(k);
      sum += we;
      mn = std::min(mn, we);
      mx = std::max(mx, we);
      ++n;
    }
    const double mean = n > 0 ? sum / static_cast<double>(n) : c.omega_radps;
    enc_now.push_back(met(k_end));
    comps.push_back({{"omega_radps", c.omega_radps},
                     {"amplitude_m", c.amplitude_m},
                     {"direction_deg", std::atan2(c.direction.y(), c.direction.x()) * kRadToDeg},
                     {"encounter_radps",
                      {{"mean", mean}, {"min", num(mn)}, {"max", num(mx)}, {"now", met(k_end)}}}});
  }
  const estimation::WaveEncounterTracker& tracker = est.wave_encounter();
  nlohmann::json ident = nlohmann::json::array();
  for (int k = 0; k < estimation::kMaxOscillators; ++k) {
    const double w = est.frequencies().omega_radps[static_cast<std::size_t>(k)];
    if (!(w > 0.0)) continue;
    double best = std::numeric_limits<double>::infinity(), err = 0.0;
    for (double e : enc_now) {
      if (std::abs(w - e) < best) {
        best = std::abs(w - e);
        err = w - e;
      }
    }
    nlohmann::json slot = {{"omega_radps", w}, {"error_to_nearest_encounter_now_radps", num(err)}};
    if (tracker.directional()) {
      slot["intrinsic_radps"] = tracker.intrinsic().omega_radps[static_cast<std::size_t>(k)];
      slot["direction_deg"] = tracker.direction_rad()[static_cast<std::size_t>(k)] * kRadToDeg;
    }
    ident.push_back(slot);
  }
  const estimation::WaveIdResult& last = est.last_identification();
  nlohmann::json dirs = nlohmann::json::array();
  for (double d : last.direction_rad) dirs.push_back(d * kRadToDeg);
  return {{"true_components", comps},
          {"encounter_window_s", static_cast<double>(k_end - k_begin) * dt_},
          {"estimator_radps", ident},
          {"identifications", est.identifications()},
          {"last_identification",
           {{"valid", last.valid},
            {"directional", last.directional},
            {"peaks", last.peaks},
            {"samples_used", last.samples_used},
            {"frequencies_radps", last.frequencies.omega_radps},
            {"direction_deg", dirs},
            {"power", last.power}}}};
}

nlohmann::json EstimateMetrics::report(const estimation::UsvEstimator& est,
                                       const sea::WaveField& waves) const {
  nlohmann::json out;
  out["usv_motion"] = motion_json();
  out["estimation_rmse"] = estimation_json();
  out["prediction_rmse"] = prediction_json();
  nlohmann::json channels = nlohmann::json::object();
  for (int c = 0; c < estimation::kNumChannels; ++c) {
    const estimation::ChannelCounters& k = est.counters(static_cast<estimation::Channel>(c));
    channels[estimation::channel_name(static_cast<estimation::Channel>(c))] = {
        {"used", k.accepted + k.forced},
        {"rejected", k.gated + k.invalid_flag + k.nonfinite + k.bad_covariance + k.too_old +
                         k.not_initialized + k.buffer_full + k.repeated},
        {"accepted", k.accepted},
        {"forced", k.forced},
        {"gated", k.gated},
        {"invalid_flag", k.invalid_flag},
        {"nonfinite", k.nonfinite},
        {"bad_covariance", k.bad_covariance},
        {"too_old", k.too_old},
        {"not_initialized", k.not_initialized},
        {"buffer_full", k.buffer_full},
        {"repeated", k.repeated}};
  }
  out["counters"] = {{"estimator_channels", channels},
                     {"sensors", sensors_.to_json()},
                     {"visual_fraction", out["estimation_rmse"]["visual_fraction"]}};
  out["wave_frequencies"] = frequencies_json(est, waves);

  // The acceptance figures, with the rule beside each.
  const nlohmann::json& m = out["usv_motion"];
  const double roll_max = m["roll_deg"]["max"], pitch_max = m["pitch_deg"]["max"];
  nlohmann::json vis;
  bool too_kind = false;
  for (const char* key : {"position_m", "attitude_rad", "velocity_mps", "euler_rate_radps"}) {
    const nlohmann::json& q = out["estimation_rmse"][key];
    const double r = q["visual_over_paper"].is_number() ? q["visual_over_paper"].get<double>()
                                                        : std::numeric_limits<double>::quiet_NaN();
    vis[key] = num(r);
    if (r < 1.0 / 3.0) too_kind = true;
  }
  const nlohmann::json& z1 = out["prediction_rmse"]["pad_z_m"]["1.0"];
  const double z_ratio = z1["ratio"].is_number() ? z1["ratio"].get<double>()
                                                 : std::numeric_limits<double>::quiet_NaN();
  out["acceptance"] = {{"roll_pitch_max_deg", {roll_max, pitch_max}},
                       {"roll_pitch_several_deg", roll_max >= 3.0 && pitch_max >= 3.0},
                       {"roll_pitch_rule", "max |roll| and max |pitch| >= 3 deg"},
                       {"visual_rmse_over_paper", vis},
                       {"visual_more_than_3x_better_than_paper", too_kind},
                       {"pad_z_1s_ratio_to_constant_velocity", num(z_ratio)},
                       {"pad_z_1s_at_most_half_of_constant_velocity", z_ratio <= 0.5}};
  return out;
}

}  // namespace deckland::app
