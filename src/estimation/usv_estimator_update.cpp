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

/// R_w_b of a state's Euler angles, computed again only when they change: most of a
/// numerical Jacobian's perturbations leave the attitude alone.
class RotationOf {
 public:
  const Eigen::Matrix3d& operator()(const StateVector& x) {
    const Eigen::Vector3d e = euler(x);
    if (!(e.array() == last_.array()).all()) {
      last_ = e;
      R_ = math::rotation_from_euler(e);
    }
    return R_;
  }

 private:
  Eigen::Vector3d last_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
};

/// Log map of SO(3) as a rotation vector.
Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// P H^T and H P H^T over the Jacobian's nonzero columns idx (H is zero elsewhere).
template <int M>
void project(const StateMatrix& P, const Eigen::Matrix<double, M, kNs>& H, const int* idx,
             int n_idx, Eigen::Matrix<double, kNs, M>& PHt, Eigen::Matrix<double, M, M>& HPHt) {
  PHt.setZero();
  for (int i = 0; i < n_idx; ++i) PHt.noalias() += P.col(idx[i]) * H.col(idx[i]).transpose();
  HPHt.setZero();
  for (int i = 0; i < n_idx; ++i) HPHt.noalias() += H.col(idx[i]) * PHt.row(idx[i]);
}

/// The Kalman step with S = L L^T: x += P H^T S^-1 nu and P -= W^T W, W = L^-1 H P (M x kNs),
/// which is K S K^T with K = P H^T S^-1 (the standard form P - K H P), computed on the lower
/// triangle and mirrored, so P stays exactly symmetric.
template <int M>
void kalman_step(const Eigen::LLT<Eigen::Matrix<double, M, M>>& llt,
                 const Eigen::Matrix<double, kNs, M>& PHt,
                 const Eigen::Matrix<double, M, 1>& S_inv_nu, StateVector& x, StateMatrix& P) {
  x.noalias() += PHt * S_inv_nu;
  const Eigen::Matrix<double, M, kNs> W = llt.matrixL().solve(PHt.transpose());
  for (int c = 0; c < kNs; ++c) {
    for (int r = c; r < kNs; ++r) {
      const double v = P(r, c) - W.col(r).dot(W.col(c));
      P(r, c) = v;
      P(c, r) = v;
    }
  }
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
  Eigen::Matrix<double, kNs, M> PHt;
  MatM HPHt;
  project<M>(P_, H, idx, n_idx, PHt, HPHt);
  // The filter's noise model: the sensor's reported covariance, scaled by
  // measurement_noise_scale^2 (1: as the sensor reports it).
  const double ns = params_.measurement_noise_scale;
  MatM S = HPHt + (ns * ns) * R;
  S = (0.5 * (S + S.transpose())).eval();
  const Eigen::LLT<MatM> llt(S);
  // The gate decides on the first pass; re-propagation repeats that decision, so a
  // late measurement cannot flip the fate of the ones after it.
  const bool first = !e.done;
  const bool solvable = llt.info() == Eigen::Success && nu.allFinite();
  const VecM S_inv_nu = solvable ? VecM(llt.solve(nu)) : VecM::Zero();
  const double nis = solvable ? nu.dot(S_inv_nu) : std::numeric_limits<double>::infinity();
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
    Eigen::Matrix<double, kNs, M> PHt2;
    MatM HPHt2;
    project<M>(P_, H, idx, n_idx, PHt2, HPHt2);
    MatM S2 = HPHt2 + R;
    S2 = (0.5 * (S2 + S2.transpose())).eval();
    const Eigen::LLT<MatM> llt2(S2);
    if (llt2.info() != Eigen::Success) return;
    kalman_step<M>(llt2, PHt2, VecM(llt2.solve(nu)), x_, P_);
    x_(sidx::kYaw) = math::wrap_angle(x_(sidx::kYaw));
    return;
  }
  kalman_step<M>(llt, PHt, S_inv_nu, x_, P_);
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
    RotationOf R_of;
    update<3>(
        Channel::kGnssPosition, e, 0,
        [&](const StateVector& x) -> Eigen::Vector3d {
          return g->p_w_antenna - (position(x) + R_of(x) * r + x.segment<3>(sidx::kGnssBias));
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
      RotationOf R_of;
      update<3>(
          Channel::kImuSpecificForce, e, 2,
          [&](const StateVector& x) -> Eigen::Vector3d {
            Eigen::Vector3d a_w(0.0, 0.0, g0);
            for (int i = 0; i < n_accel_cols_; ++i) {
              const int j = accel_cols_[static_cast<std::size_t>(i)];
              a_w += accel_rows_.col(j) * x(j);
            }
            return imu->f_b - R_of(x).transpose() * a_w;
          },
          kImuForceIdx.data(), 26, R);
    }
  } else if (const auto* tag = std::get_if<sensing::AprilTagMeasurement>(&e.m)) {
    using Vec6 = Eigen::Matrix<double, 6, 1>;
    RotationOf R_of;
    update<6>(
        Channel::kTagPose, e, 0,
        [&](const StateVector& x) -> Vec6 {
          const Eigen::Matrix3d& R_w_b = R_of(x);
          Vec6 nu;
          nu.head<3>() = tag->p_w_pad - (position(x) + R_w_b * r_pad);
          nu.tail<3>() = log_so3(tag->R_w_pad * R_w_b.transpose());
          return nu;
        },
        kTagPoseIdx.data(), 6, tag->cov_w);
  } else if (const auto* uv = std::get_if<sensing::UvdarMeasurement>(&e.m)) {
    RotationOf R_of;
    update<3>(
        Channel::kUvdarPosition, e, 0,
        [&](const StateVector& x) -> Eigen::Vector3d {
          return uv->p_w_pad - (position(x) + R_of(x) * r_pad);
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
    RotationOf R_of;
    update<1>(
        Channel::kDeckRange, e, 0,
        [&](const StateVector& x) -> Eigen::Matrix<double, 1, 1> {
          // Height of the deck plane (through the pad centre, normal n) at the hit point.
          const Eigen::Matrix3d& R_w_b = R_of(x);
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
