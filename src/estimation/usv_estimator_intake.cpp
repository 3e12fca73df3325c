/// @file
/// The USV estimator's measurement intake (UsvEstimator::add, usv_estimator.hpp): every
/// measurement is checked (validity flag, finite values, a covariance that is symmetric
/// positive definite, a rotation that is one), counted by what was wrong with it if it is
/// refused, and otherwise queued by its time for the filter (UsvEstimator::advance_to), which
/// replays from a late one's step.
#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "deckland/estimation/state_access.hpp"
#include "deckland/estimation/usv_estimator.hpp"
#include "deckland/math/rotation.hpp"

namespace deckland::estimation {

namespace {

template <int N>
bool finite(const Eigen::Matrix<double, N, 1>& v) {
  return v.allFinite();
}

template <int N>
bool spd(const Eigen::Matrix<double, N, N>& A) {
  if (!A.allFinite()) return false;
  const double scale = std::max(A.cwiseAbs().maxCoeff(), 1e-300);
  if ((A - A.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  Eigen::LLT<Eigen::Matrix<double, N, N>> llt(A);
  return llt.info() == Eigen::Success;
}

bool rotation_ok(const Eigen::Matrix3d& R) {
  if (!R.allFinite()) return false;
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0.0;
}

}  // namespace

AddResult UsvEstimator::count_reject(AddResult r, Channel first, int n) {
  for (int i = 0; i < n; ++i) {
    ChannelCounters& c = counters_[static_cast<std::size_t>(static_cast<int>(first) + i)];
    switch (r) {
      case AddResult::kInvalidFlag:
        ++c.invalid_flag;
        break;
      case AddResult::kNonFinite:
        ++c.nonfinite;
        break;
      case AddResult::kBadCovariance:
        ++c.bad_covariance;
        break;
      case AddResult::kTooOld:
        ++c.too_old;
        break;
      case AddResult::kNotInitialized:
        ++c.not_initialized;
        break;
      case AddResult::kBufferFull:
        ++c.buffer_full;
        break;
      case AddResult::kRepeated:
        ++c.repeated;
        break;
      case AddResult::kQueued:
        break;
    }
  }
  return r;
}

AddResult UsvEstimator::admit(double t_meas, Stored m, Channel first, int n) {
  if (!initialized_) return count_reject(AddResult::kNotInitialized, first, n);
  const long s = step_of(t_meas);
  const long oldest = std::max(first_step_, step_ - static_cast<long>(history_.size()) + 1);
  if (s <= oldest) return count_reject(AddResult::kTooOld, first, n);
  if (queue_.size() == queue_.capacity()) {
    // Drop entries that can no longer be replayed, then retry.
    auto it =
        std::find_if(queue_.begin(), queue_.end(), [&](const Entry& e) { return e.step > oldest; });
    queue_.erase(queue_.begin(), it);
    if (queue_.size() == queue_.capacity()) return count_reject(AddResult::kBufferFull, first, n);
  }
  Entry e;
  e.t_meas = t_meas;
  e.step = s;
  e.order = next_order_++;
  e.m = std::move(m);
  // Insert sorted by (step, t_meas, order); measurements mostly arrive in order.
  // Ties (same step and t_meas) are broken by sensor type, not by arrival, so the result
  // does not depend on the order in which the measurements arrived.
  const std::size_t type = e.m.index();
  auto pos = queue_.end();
  while (pos != queue_.begin()) {
    const Entry& prev = *(pos - 1);
    if (prev.step < s || (prev.step == s && prev.t_meas < t_meas) ||
        (prev.step == s && prev.t_meas == t_meas && prev.m.index() <= type))
      break;
    --pos;
  }
  queue_.insert(pos, std::move(e));
  if (s <= step_) replay_from_ = std::min(replay_from_, s);
  return AddResult::kQueued;
}

AddResult UsvEstimator::add(const sensing::UsvGnssMeasurement& m) {
  const Channel ch = Channel::kGnssPosition;
  if (!m.valid) return count_reject(AddResult::kInvalidFlag, ch, 1);
  if (!std::isfinite(m.t_meas) || !finite<3>(m.p_w_antenna) || !finite<3>(m.r_b_antenna))
    return count_reject(AddResult::kNonFinite, ch, 1);
  if (!spd<3>(m.cov_p_w)) return count_reject(AddResult::kBadCovariance, ch, 1);
  if (!initialized_ && params_.auto_initialize) {
    // Position from the fix (the vertical from the heave-equilibrium prior: the GNSS
    // vertical error is metres), attitude from the latest IMU sample. A fix that arrives
    // before any IMU attitude waits: starting at yaw 0 puts the heading up to pi off with a
    // 0.5 rad prior, and the lever arms and the pad offset with it.
    if (!have_imu_attitude_) return count_reject(AddResult::kNotInitialized, ch, 1);
    math::EulerState s0;
    s0.euler = last_imu_euler_;
    s0.p_w = m.p_w_antenna - math::rotation_from_euler(s0.euler) * m.r_b_antenna;
    s0.p_w.z() = params_.heave_equilibrium_m;
    initialize(m.t_meas, s0);
    return AddResult::kQueued;
  }
  sensing::UsvGnssMeasurement c = m;
  if (c.has_velocity && (!finite<3>(c.v_w_antenna) || !spd<3>(c.cov_v_w))) {
    count_reject(finite<3>(c.v_w_antenna) ? AddResult::kBadCovariance : AddResult::kNonFinite,
                 Channel::kGnssVelocity, 1);
    c.has_velocity = false;
  }
  return admit(c.t_meas, c, ch, c.has_velocity ? 2 : 1);
}

AddResult UsvEstimator::add(const sensing::UsvImuMeasurement& m) {
  const Channel ch = Channel::kImuAttitude;
  if (!m.valid) return count_reject(AddResult::kInvalidFlag, ch, 2);
  if (!std::isfinite(m.t_meas)) return count_reject(AddResult::kNonFinite, ch, 2);
  Eigen::Matrix<double, 9, 1> values;
  values << m.euler_w_b, m.omega_b,
      m.has_specific_force ? m.f_b : Eigen::Vector3d::Constant(sensing::kNaN);
  // NaN never compares equal: a NaN stream is not "repeated" (it is rejected below).
  const bool repeated = (values.array() == last_imu_values_.array()).head<6>().all() &&
                        (!m.has_specific_force ||
                         (values.tail<3>().array() == last_imu_values_.tail<3>().array()).all());
  last_imu_values_ = values;
  if (repeated) return count_reject(AddResult::kRepeated, ch, 2);
  sensing::UsvImuMeasurement c = m;
  // Sub-parts that fail their checks are marked NaN and skipped in apply().
  auto check = [&](Eigen::Vector3d& v, const Eigen::Matrix3d& cov, Channel sub) {
    if (!v.allFinite()) {
      count_reject(AddResult::kNonFinite, sub, 1);
      v.setConstant(sensing::kNaN);
      return false;
    }
    if (!spd<3>(cov)) {
      count_reject(AddResult::kBadCovariance, sub, 1);
      v.setConstant(sensing::kNaN);
      return false;
    }
    return true;
  };
  const bool att = check(c.euler_w_b, c.cov_att_w, Channel::kImuAttitude);
  const bool rate = check(c.omega_b, c.cov_omega_b, Channel::kImuRate);
  bool force = false;
  if (c.has_specific_force) {
    force = check(c.f_b, c.cov_f_b, Channel::kImuSpecificForce);
    c.has_specific_force = force;
  }
  if (!att && !rate && !force) return AddResult::kNonFinite;
  if (att) {
    have_imu_attitude_ = true;
    last_imu_euler_ = c.euler_w_b;
  }
  // The IMU history for the wave identification (it does not need the filter).
  if (att || force) {
    // With the boat's position then (the directional search needs the track).
    const Eigen::Vector2d p_xy =
        initialized_ ? Eigen::Vector2d(x_(sidx::kX) + x_(sidx::kVx) * (c.t_meas - time_),
                                       x_(sidx::kY) + x_(sidx::kVy) * (c.t_meas - time_))
                     : Eigen::Vector2d::Constant(sensing::kNaN);
    // Tilt as the deck normal's horizontal components in W: the surface slope the boat
    // follows, whose phase does not depend on the heading (roll and pitch swap and change
    // sign at every turn, which would break the coherence of a window spanning one).
    const Eigen::Vector3d n_w = att ? Eigen::Vector3d(math::rotation_from_euler(c.euler_w_b).col(2))
                                    : Eigen::Vector3d::Constant(sensing::kNaN);
    identifier_.add_sample(c.t_meas, n_w.x(), n_w.y(), force ? c.f_b.z() : sensing::kNaN, p_xy);
    if (!(c.t_meas <= last_imu_t_)) last_imu_t_ = c.t_meas;
  }
  return admit(c.t_meas, c, ch, 3);
}

AddResult UsvEstimator::add(const sensing::AprilTagMeasurement& m) {
  const Channel ch = Channel::kTagPose;
  if (!m.valid) return count_reject(AddResult::kInvalidFlag, ch, 1);
  if (!std::isfinite(m.t_meas) || !finite<3>(m.p_w_pad) || !rotation_ok(m.R_w_pad))
    return count_reject(AddResult::kNonFinite, ch, 1);
  if (!spd<6>(m.cov_w)) return count_reject(AddResult::kBadCovariance, ch, 1);
  return admit(m.t_meas, m, ch, 1);
}

AddResult UsvEstimator::add(const sensing::UvdarMeasurement& m) {
  const Channel ch = Channel::kUvdarPosition;
  if (!m.valid) return count_reject(AddResult::kInvalidFlag, ch, 1);
  if (!std::isfinite(m.t_meas) || !finite<3>(m.p_w_pad))
    return count_reject(AddResult::kNonFinite, ch, 1);
  if (!spd<3>(m.cov_p_w)) return count_reject(AddResult::kBadCovariance, ch, 1);
  sensing::UvdarMeasurement c = m;
  if (c.has_yaw &&
      (!std::isfinite(c.yaw_w_pad) || !(c.var_yaw > 0.0) || !std::isfinite(c.var_yaw))) {
    count_reject(std::isfinite(c.yaw_w_pad) ? AddResult::kBadCovariance : AddResult::kNonFinite,
                 Channel::kUvdarYaw, 1);
    c.has_yaw = false;
  }
  return admit(c.t_meas, c, ch, c.has_yaw ? 2 : 1);
}

AddResult UsvEstimator::add(const sensing::DeckRangeMeasurement& m) {
  const Channel ch = Channel::kDeckRange;
  if (!m.valid) return count_reject(AddResult::kInvalidFlag, ch, 1);
  if (!std::isfinite(m.t_meas) || !finite<3>(m.p_w_hit))
    return count_reject(AddResult::kNonFinite, ch, 1);
  if (!(m.var_z_m2 > 0.0) || !std::isfinite(m.var_z_m2))
    return count_reject(AddResult::kBadCovariance, ch, 1);
  return admit(m.t_meas, m, ch, 1);
}

}  // namespace deckland::estimation
