/// @file
/// The USV estimator's measurement updates (UsvEstimator::apply, usv_estimator.hpp): one
/// EKF update per channel, with the numerical Jacobian over the states each model depends
/// on, the chi-square innovation gate decided on the first pass, and the lock-out
/// recovery of a forced update.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "deckland/estimation/state_access.hpp"
#include "deckland/estimation/usv_estimator.hpp"
#include "deckland/math/rotation.hpp"

namespace deckland::estimation {

namespace {

// State indices that each measurement model depends on (its Jacobian columns).
// GNSS position: position and bias first, so that without a lever arm only those 6 count.
constexpr std::array<int, 9> kGnssPosIdx{
    sidx::kX,    sidx::kY,     sidx::kZ,  sidx::kGnssBias, sidx::kGnssBias + 1, sidx::kGnssBias + 2,
    sidx::kRoll, sidx::kPitch, sidx::kYaw};
constexpr std::array<int, 9> kGnssVelIdx{sidx::kVx,       sidx::kVy,        sidx::kVz,
                                         sidx::kRoll,     sidx::kPitch,     sidx::kYaw,
                                         sidx::kRollRate, sidx::kPitchRate, sidx::kYawRate};
constexpr std::array<int, 4> kImuAttIdx{sidx::kRoll, sidx::kPitch, sidx::kYaw, sidx::kHeadingBias};
constexpr std::array<int, 9> kImuRateIdx{sidx::kRoll,     sidx::kPitch,        sidx::kYaw,
                                         sidx::kRollRate, sidx::kPitchRate,    sidx::kYawRate,
                                         sidx::kGyroBias, sidx::kGyroBias + 1, sidx::kGyroBias + 2};
constexpr std::array<int, 26> kImuForceIdx{
    sidx::kVx,       sidx::kOscX,     sidx::kOscX + 1, sidx::kOscX + 2, sidx::kOscX + 3,
    sidx::kOscX + 4, sidx::kOscX + 5, sidx::kVy,       sidx::kOscY,     sidx::kOscY + 1,
    sidx::kOscY + 2, sidx::kOscY + 3, sidx::kOscY + 4, sidx::kOscY + 5, sidx::kZ,
    sidx::kVz,       sidx::kZ0,       sidx::kOscZ,     sidx::kOscZ + 1, sidx::kOscZ + 2,
    sidx::kOscZ + 3, sidx::kOscZ + 4, sidx::kOscZ + 5, sidx::kRoll,     sidx::kPitch,
    sidx::kYaw};
constexpr std::array<int, 6> kTagPoseIdx{sidx::kX,    sidx::kY,     sidx::kZ,
                                         sidx::kRoll, sidx::kPitch, sidx::kYaw};
constexpr std::array<int, 6> kUvdarPosIdx{sidx::kX,    sidx::kY,     sidx::kZ,
                                          sidx::kRoll, sidx::kPitch, sidx::kYaw};
constexpr std::array<int, 1> kUvdarYawIdx{sidx::kYaw};
constexpr std::array<int, 6> kDeckRangeIdx{sidx::kX,    sidx::kY,     sidx::kZ,
                                           sidx::kRoll, sidx::kPitch, sidx::kYaw};

/// Log map of SO(3) as a rotation vector.
Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

template <int M, class Fn>
void UsvEstimator::update(Channel ch, Entry& e, int sub, Fn&& innovation, const int* idx, int n_idx,
                          const Eigen::Matrix<double, M, M>& R) {
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatM = Eigen::Matrix<double, M, M>;
  const std::size_t c = static_cast<std::size_t>(ch);
  const VecM nu = innovation(x_);
  Eigen::Matrix<double, M, kNs> H = Eigen::Matrix<double, M, kNs>::Zero();
  StateVector xp = x_;
  for (int i = 0; i < n_idx; ++i) {
    const int j = idx[i];
    const double h = 1e-6 * std::max(1.0, std::abs(x_(j)));
    xp(j) = x_(j) + h;
    const VecM a = innovation(xp);
    xp(j) = x_(j) - h;
    const VecM b = innovation(xp);
    xp(j) = x_(j);
    H.col(j) = -(a - b) / (2.0 * h);
  }
  const Eigen::Matrix<double, kNs, M> PHt = P_ * H.transpose();
  // The filter's noise model: the sensor's reported covariance, scaled by
  // measurement_noise_scale^2 (1: as the sensor reports it).
  const double ns = params_.measurement_noise_scale;
  MatM S = H * PHt + (ns * ns) * R;
  S = (0.5 * (S + S.transpose())).eval();
  const Eigen::LLT<MatM> llt(S);
  // The gate decides on the first pass; re-propagation repeats that decision, so a
  // late measurement cannot flip the fate of the ones after it.
  const bool first = !e.done;
  const double nis = (llt.info() == Eigen::Success && nu.allFinite())
                         ? nu.dot(llt.solve(nu))
                         : std::numeric_limits<double>::infinity();
  if (!std::isfinite(nis)) return;
  const std::size_t si = static_cast<std::size_t>(sub);
  if (first) {
    last_nis_[c] = nis;
    if (nis <= gate_[static_cast<std::size_t>(M)]) {
      e.decision[si] = Decision::kAccept;
      ++counters_[c].accepted;
      consecutive_rejections_[c] = 0;
    } else if (consecutive_rejections_[c] >= params_.max_consecutive_rejections) {
      e.decision[si] = Decision::kForce;
      ++counters_[c].forced;
      consecutive_rejections_[c] = 0;
    } else {
      e.decision[si] = Decision::kReject;
      ++counters_[c].gated;
      ++consecutive_rejections_[c];
    }
  }
  if (e.decision[si] == Decision::kReject) return;
  if (e.decision[si] == Decision::kForce && nis > gate_[static_cast<std::size_t>(M)]) {
    // Lock-out recovery: inflate the covariance of the states this measurement observes
    // (D P D, D = diag(s) on them) so that its innovation sits on the gate, then update.
    const double s = std::sqrt(nis / gate_[static_cast<std::size_t>(M)]);
    for (int i = 0; i < n_idx; ++i) {
      P_.row(idx[i]) *= s;
      P_.col(idx[i]) *= s;
    }
    const Eigen::Matrix<double, kNs, M> PHt2 = P_ * H.transpose();
    MatM S2 = H * PHt2 + R;
    S2 = (0.5 * (S2 + S2.transpose())).eval();
    const Eigen::LLT<MatM> llt2(S2);
    if (llt2.info() != Eigen::Success) return;
    const Eigen::Matrix<double, kNs, M> K2 = llt2.solve(PHt2.transpose()).transpose();
    x_ += K2 * nu;
    P_ -= K2 * PHt2.transpose();
    P_ = (0.5 * (P_ + P_.transpose())).eval();
    x_(sidx::kYaw) = math::wrap_angle(x_(sidx::kYaw));
    return;
  }
  const Eigen::Matrix<double, kNs, M> K = llt.solve(PHt.transpose()).transpose();
  x_ += K * nu;
  P_ -= K * PHt.transpose();
  P_ = (0.5 * (P_ + P_.transpose())).eval();
  x_(sidx::kYaw) = math::wrap_angle(x_(sidx::kYaw));
}

void UsvEstimator::apply(Entry& e) {
  const Eigen::Vector3d r_pad = params_.r_b_pad;
  if (const auto* g = std::get_if<sensing::UsvGnssMeasurement>(&e.m)) {
    const Eigen::Vector3d r = g->r_b_antenna;
    const double sh = params_.gnss_white_std_h_m, sv = params_.gnss_white_std_v_m;
    const Eigen::Matrix3d R_gnss =
        (sh > 0.0 && sv > 0.0)
            ? Eigen::Matrix3d(Eigen::Vector3d(sh * sh, sh * sh, sv * sv).asDiagonal())
            : g->cov_p_w;
    update<3>(
        Channel::kGnssPosition, e, 0,
        [&](const StateVector& x) -> Eigen::Vector3d {
          return g->p_w_antenna - (position(x) + math::rotation_from_euler(euler(x)) * r +
                                   x.segment<3>(sidx::kGnssBias));
        },
        kGnssPosIdx.data(), r.isZero() ? 6 : 9, R_gnss);
    if (g->has_velocity) {
      update<3>(
          Channel::kGnssVelocity, e, 1,
          [&](const StateVector& x) -> Eigen::Vector3d {
            const Eigen::Vector3d e3 = euler(x);
            const Eigen::Vector3d w_b = math::body_rate_from_euler_rate(e3, euler_rate(x));
            return g->v_w_antenna - (velocity(x) + math::rotation_from_euler(e3) * w_b.cross(r));
          },
          kGnssVelIdx.data(), r.isZero() ? 3 : 9, g->cov_v_w);
    }
  } else if (const auto* imu = std::get_if<sensing::UsvImuMeasurement>(&e.m)) {
    if (imu->euler_w_b.allFinite()) {
      const Eigen::Matrix3d R_meas = math::rotation_from_euler(imu->euler_w_b);
      // The reported heading accuracy includes the bias, which is a state here.
      Eigen::Matrix3d R_att = imu->cov_att_w;
      if (params_.imu_heading_white_std_rad > 0.0) {
        R_att.row(2).setZero();
        R_att.col(2).setZero();
        R_att(2, 2) = params_.imu_heading_white_std_rad * params_.imu_heading_white_std_rad;
      }
      update<3>(
          Channel::kImuAttitude, e, 0,
          [&](const StateVector& x) -> Eigen::Vector3d {
            // The AHRS attitude is the true one turned by its heading bias about W's z.
            return log_so3(R_meas * math::rotation_from_euler(euler(x)).transpose()) -
                   Eigen::Vector3d(0.0, 0.0, x(sidx::kHeadingBias));
          },
          kImuAttIdx.data(), 4, R_att);
    }
    if (imu->omega_b.allFinite()) {
      update<3>(
          Channel::kImuRate, e, 1,
          [&](const StateVector& x) -> Eigen::Vector3d {
            return imu->omega_b - (math::body_rate_from_euler_rate(euler(x), euler_rate(x)) +
                                   x.segment<3>(sidx::kGyroBias));
          },
          kImuRateIdx.data(), 9, imu->cov_omega_b);
    }
    if (imu->has_specific_force) {
      const double g0 = params_.gravity_mps2;
      const double s = params_.specific_force_model_std_mps2;
      const Eigen::Matrix3d R = imu->cov_f_b + s * s * Eigen::Matrix3d::Identity();
      update<3>(
          Channel::kImuSpecificForce, e, 2,
          [&](const StateVector& x) -> Eigen::Vector3d {
            const Eigen::Vector3d a_w = accel_rows_ * x + Eigen::Vector3d(0.0, 0.0, g0);
            return imu->f_b - math::rotation_from_euler(euler(x)).transpose() * a_w;
          },
          kImuForceIdx.data(), 26, R);
    }
  } else if (const auto* tag = std::get_if<sensing::AprilTagMeasurement>(&e.m)) {
    using Vec6 = Eigen::Matrix<double, 6, 1>;
    update<6>(
        Channel::kTagPose, e, 0,
        [&](const StateVector& x) -> Vec6 {
          const Eigen::Matrix3d R_w_b = math::rotation_from_euler(euler(x));
          Vec6 nu;
          nu.head<3>() = tag->p_w_pad - (position(x) + R_w_b * r_pad);
          nu.tail<3>() = log_so3(tag->R_w_pad * R_w_b.transpose());
          return nu;
        },
        kTagPoseIdx.data(), 6, tag->cov_w);
  } else if (const auto* uv = std::get_if<sensing::UvdarMeasurement>(&e.m)) {
    update<3>(
        Channel::kUvdarPosition, e, 0,
        [&](const StateVector& x) -> Eigen::Vector3d {
          return uv->p_w_pad - (position(x) + math::rotation_from_euler(euler(x)) * r_pad);
        },
        kUvdarPosIdx.data(), 6, uv->cov_p_w);
    if (uv->has_yaw) {
      Eigen::Matrix<double, 1, 1> R;
      R(0, 0) = uv->var_yaw;
      update<1>(
          Channel::kUvdarYaw, e, 1,
          [&](const StateVector& x) -> Eigen::Matrix<double, 1, 1> {
            Eigen::Matrix<double, 1, 1> nu;
            nu(0) = math::wrap_angle(uv->yaw_w_pad - x(sidx::kYaw));
            return nu;
          },
          kUvdarYawIdx.data(), 1, R);
    }
  } else if (const auto* rf = std::get_if<sensing::DeckRangeMeasurement>(&e.m)) {
    Eigen::Matrix<double, 1, 1> R;
    R(0, 0) = rf->var_z_m2;
    update<1>(
        Channel::kDeckRange, e, 0,
        [&](const StateVector& x) -> Eigen::Matrix<double, 1, 1> {
          // Height of the deck plane (through the pad centre, normal n) at the hit point.
          const Eigen::Matrix3d R_w_b = math::rotation_from_euler(euler(x));
          const Eigen::Vector3d p_pad = position(x) + R_w_b * r_pad;
          const Eigen::Vector3d n = R_w_b.col(2);
          const Eigen::Vector2d d = rf->p_w_hit.head<2>() - p_pad.head<2>();
          const double z_plane = p_pad.z() - (n.x() * d.x() + n.y() * d.y()) / n.z();
          Eigen::Matrix<double, 1, 1> nu;
          nu(0) = rf->p_w_hit.z() - z_plane;
          return nu;
        },
        kDeckRangeIdx.data(), 6, R);
  }
  e.done = true;
}

}  // namespace deckland::estimation
