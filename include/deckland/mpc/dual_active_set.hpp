#pragma once
/// @file
/// Dense dual active-set QP solver of the Goldfarb-Idnani family (Goldfarb and
/// Idnani, Math. Programming 27, 1983), written in the range-space form that DAQP
/// uses (Arnstrom, Bemporad, Axehill, IEEE TAC 2022): the real-time solver of the
/// condensed MPC (DESIGN.md §4, eq. 21-24 of the paper).
///
/// Problem (qp.hpp): minimise 1/2 x'Hx + g'x s.t. lower <= Ax <= upper,
/// x_lower <= x <= x_upper. Internally every active side is a row n'x >= b
/// (lower side: n = a, b = lower; upper side: n = -a, b = -upper; bounds use +-e_i).
///
/// Per solve: H = L L' (Cholesky, part of every solve because H changes every MPC
/// cycle). For the working set W with normals N, the solver keeps
///   M = L^{-1} N            (n x q, one triangular solve per added constraint)
///   R upper triangular with R'R = M'M = N' H^{-1} N,
/// which is the GI pair (J = L^{-T} Q, R) without ever forming J: the primal step
/// is z = L^{-T}(m_p - M r) and the dual step r = R^{-1} R^{-T} M' m_p. Adding a
/// constraint appends a column to R; dropping one removes a column and restores the
/// triangle with Givens rotations on R only (O(q^2)). Simple bounds need no dense
/// row: their m_p is a triangular solve of a unit vector starting at entry i.
///
/// Iteration (one GI step; every add, partial-step drop and warm-start drop
/// counts as one iteration against max_iterations):
///  1. the most violated constraint p (absolute violation > primal_tol) is chosen;
///     none left means optimal;
///  2. full step (p joins W) or partial step (the blocking constraint with the
///     smallest u_j / r_j leaves W, then 2 again with the same p);
///  3. if m_p depends linearly on the active normals (||m_p - M r|| <=
///     dependence_tol ||m_p||) and no active inequality can leave, the problem is
///     primal infeasible (the dual is unbounded): kInfeasible.
/// Before declaring optimality, x and the multipliers are recomputed from the
/// closed form of the final working set (one O(nq + q^2) "polish").
///
/// Warm start (set_warm_start): the given constraints are the starting working
/// set. Each is added to the factorisation (no step) after the equality rows,
/// skipping entries that are out of range, repeated, at an infinite bound, or
/// linearly dependent on those already taken. The closed-form minimiser on that
/// set is computed; while some inequality multiplier is negative, the most
/// negative constraint is dropped and the closed form recomputed. The result is a
/// dual-feasible GI starting pair (x minimises on the affine set of W, u >= 0),
/// from which the ordinary iteration runs. Any working set is a valid start of
/// the dual method, so a wrong warm start costs iterations but cannot change the
/// answer: the answer is accepted only when it is primal feasible and dual
/// feasible. Exact warm start: zero iterations beyond the closed form. Cost: one
/// triangular solve per general-row entry (O(Nv^2)) plus O(Nv q) for the
/// dependence check, i.e. cheaper than the GI add it replaces (no A x product).
/// For the MPC, shift_active_set() in qp_warm_start.hpp builds the set.
///
/// Equality rows (lower == upper) enter the working set first and are never
/// dropped; their multiplier has either sign. An equality row that is linearly
/// dependent on earlier ones is left out and treated as a two-sided row (so an
/// inconsistent one is reported as kInfeasible).
///
/// No heap allocation in solve(): all storage is fixed-size members. The object
/// is large (about 3 Nv^2 doubles plus O(Nc) vectors); keep it in a long-lived
/// owner, not on a small stack.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

#include "deckland/mpc/qp.hpp"

namespace deckland::mpc {

/// Settings of DualActiveSetSolver. Every tolerance is dimensionless or in the
/// units of the constraint rows; the MPC scales its rows to O(1).
struct DualActiveSetSettings {
  int max_iterations = 1000;     ///< cap on GI steps (adds + drops) per solve, >= 0
  double primal_tol = 1e-9;      ///< a side is violated when its slack < -primal_tol
  double dependence_tol = 1e-9;  ///< ||m_p - M r|| <= tol ||m_p|| means linearly dependent
  double dual_tol = 1e-12;       ///< working-set multipliers below -dual_tol max(1,|u|) drop
  double pd_tol = 1e-13;         ///< min(L_ii)^2 < pd_tol max(H_ii) counts as not positive definite

  /// Throws std::invalid_argument when a value is out of range.
  void validate() const {
    if (max_iterations < 0) throw std::invalid_argument("max_iterations must be >= 0");
    auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!positive(primal_tol)) throw std::invalid_argument("primal_tol must be > 0 and finite");
    if (!positive(dependence_tol) || dependence_tol >= 1.0) {
      throw std::invalid_argument("dependence_tol must be in (0, 1)");
    }
    if (!std::isfinite(dual_tol) || dual_tol < 0.0) {
      throw std::invalid_argument("dual_tol must be >= 0 and finite");
    }
    if (!positive(pd_tol) || pd_tol >= 1.0) throw std::invalid_argument("pd_tol must be in (0, 1)");
  }
};

template <int Nv, int Nc>
class DualActiveSetSolver final : public QpSolver<Nv, Nc> {
  static_assert(Nv > 0 && Nc >= 0, "DualActiveSetSolver needs Nv > 0, Nc >= 0");

 public:
  using Problem = DenseQp<Nv, Nc>;
  using VectorV = Eigen::Matrix<double, Nv, 1>;
  using VectorC = Eigen::Matrix<double, Nc, 1>;
  /// Most entries set_warm_start() keeps (more are ignored).
  static constexpr int kWarmStartCapacity = Nc + Nv;

  explicit DualActiveSetSolver(const DualActiveSetSettings& settings = {}) : settings_(settings) {
    settings_.validate();
    clear_state();
  }

  /// See the file comment. x receives the solution (kSolved), the last iterate
  /// (kIterationLimit, kInfeasible) or zero (kInvalidInput, kNumericalTrouble
  /// before any iterate exists). Never throws, never allocates.
  QpInfo solve(const Problem& qp, VectorV& x) override;

  std::string_view name() const override { return "dual_active_set"; }

  /// Starting working set for the next solve() calls (kept until replaced or
  /// cleared). Copies at most kWarmStartCapacity entries. No allocation.
  void set_warm_start(std::span<const ActiveConstraint> ws) {
    warm_count_ = static_cast<int>(std::min<std::size_t>(ws.size(), kWarmStartCapacity));
    std::copy_n(ws.begin(), warm_count_, warm_.begin());
  }
  void clear_warm_start() { warm_count_ = 0; }

  /// Working set at the end of the last solve (the optimal active set when
  /// kSolved), equality rows first. Valid until the next solve().
  std::span<const ActiveConstraint> active_set() const {
    return std::span<const ActiveConstraint>(active_out_.data(), static_cast<std::size_t>(q_));
  }
  /// Multipliers of the general rows / simple bounds at the end of the last
  /// solve, convention of qp.hpp (H x + g + A' lambda + mu = 0).
  const VectorC& row_multipliers() const { return lambda_; }
  const VectorV& bound_multipliers() const { return mu_; }
  /// Warm-start entries that made it into the starting working set (after the
  /// dependence checks and the negative-multiplier drops) in the last solve.
  int warm_start_kept() const { return warm_kept_; }

  const DualActiveSetSettings& settings() const { return settings_; }
  /// Throws std::invalid_argument on invalid settings (not for use in the loop).
  void set_settings(const DualActiveSetSettings& settings) {
    settings.validate();
    settings_ = settings;
  }
  void set_max_iterations(int max_iterations) {
    DualActiveSetSettings s = settings_;
    s.max_iterations = max_iterations;
    set_settings(s);
  }

 private:
  using MatrixV = Eigen::Matrix<double, Nv, Nv>;
  static constexpr int kNumIds = Nc + Nv;  ///< internal ids: rows 0..Nc-1, bounds Nc..Nc+Nv-1
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  /// Per-id state: not in W, lower side, upper side, equality row.
  enum class Flag : std::uint8_t { kFree, kLower, kUpper, kEquality };

  void clear_state() {
    q_ = 0;
    warm_kept_ = 0;
    flags_.fill(Flag::kFree);
    lambda_.setZero();
    mu_.setZero();
  }
  bool valid_input(const Problem& qp) const;
  /// n'x >= b with n = sign * (row or unit vector): b of that side.
  static double side_rhs(const Problem& qp, int id, double sign) {
    if (id < Nc) return sign > 0.0 ? qp.lower(id) : -qp.upper(id);
    return sign > 0.0 ? qp.x_lower(id - Nc) : -qp.x_upper(id - Nc);
  }
  /// out = L^{-1} n for the side (id, sign).
  void side_direction(const Problem& qp, int id, double sign, VectorV& out) const;
  /// Adds (id, sign) to W without a step if it is independent of W. Uses mp_.
  bool try_append(const Problem& qp, int id, double sign, bool equality);
  /// Appends the constraint whose direction is mp_ (dual step y_ = R^{-T} M' mp_).
  void append(int id, double sign, bool equality, double b, double rho, double u);
  /// Removes working-set entry k, restores R with Givens rotations.
  void drop(int k);
  /// Closed-form minimiser on W; drops negative multipliers. False if the cap hit.
  bool solve_working_set(VectorV& x, int& iterations);
  void write_outputs();

  DualActiveSetSettings settings_;
  Eigen::LLT<MatrixV> llt_;
  MatrixV M_;  ///< columns 0..q-1: L^{-1} n_k
  MatrixV R_;  ///< upper triangle of the leading q x q block: R'R = M'M
  VectorV gt_, mp_, v_, y_, r_, w_, z_, u_, b_, rhs_;
  VectorC ax_;
  VectorC lambda_;
  VectorV mu_;
  std::array<int, Nv> ws_id_{};
  std::array<double, Nv> ws_sign_{};
  std::array<bool, Nv> ws_eq_{};
  std::array<Flag, kNumIds> flags_{};
  std::array<ActiveConstraint, kWarmStartCapacity> warm_{};
  std::array<ActiveConstraint, Nv> active_out_{};
  int warm_count_ = 0;
  int warm_kept_ = 0;
  int q_ = 0;
};

// ---------------------------------------------------------------------------

template <int Nv, int Nc>
bool DualActiveSetSolver<Nv, Nc>::valid_input(const Problem& qp) const {
  if (!qp.H.allFinite() || !qp.g.allFinite() || !qp.A.allFinite()) return false;
  auto ok = [](double lo, double hi) {
    return !std::isnan(lo) && !std::isnan(hi) && lo <= hi && lo < kInf && hi > -kInf;
  };
  for (int i = 0; i < Nc; ++i) {
    if (!ok(qp.lower(i), qp.upper(i))) return false;
  }
  for (int i = 0; i < Nv; ++i) {
    if (!ok(qp.x_lower(i), qp.x_upper(i))) return false;
  }
  return true;
}

template <int Nv, int Nc>
void DualActiveSetSolver<Nv, Nc>::side_direction(const Problem& qp, int id, double sign,
                                                 VectorV& out) const {
  if (id < Nc) {
    out.noalias() = sign * qp.A.row(id).transpose();
    llt_.matrixL().solveInPlace(out);
    return;
  }
  const int i = id - Nc;
  out.setZero();
  out(i) = sign;
  auto tail = out.tail(Nv - i);
  llt_.matrixLLT()
      .bottomRightCorner(Nv - i, Nv - i)
      .template triangularView<Eigen::Lower>()
      .solveInPlace(tail);
}

template <int Nv, int Nc>
void DualActiveSetSolver<Nv, Nc>::append(int id, double sign, bool equality, double b, double rho,
                                         double u) {
  const int q = q_;
  M_.col(q) = mp_;
  R_.col(q).head(q) = y_.head(q);
  R_(q, q) = rho;
  u_(q) = u;
  b_(q) = b;
  ws_id_[q] = id;
  ws_sign_[q] = sign;
  ws_eq_[q] = equality;
  flags_[id] = equality ? Flag::kEquality : (sign > 0.0 ? Flag::kLower : Flag::kUpper);
  q_ = q + 1;
}

template <int Nv, int Nc>
bool DualActiveSetSolver<Nv, Nc>::try_append(const Problem& qp, int id, double sign,
                                             bool equality) {
  if (q_ >= Nv) return false;
  side_direction(qp, id, sign, mp_);
  const int q = q_;
  auto y = y_.head(q);
  auto r = r_.head(q);
  y.noalias() = M_.leftCols(q).transpose() * mp_;
  R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().transpose().solveInPlace(y);
  r = y;
  R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().solveInPlace(r);
  w_ = mp_;
  w_.noalias() -= M_.leftCols(q) * r;
  const double rho = w_.norm();
  if (!(rho > settings_.dependence_tol * mp_.norm())) return false;
  append(id, sign, equality, side_rhs(qp, id, sign), rho, 0.0);
  return true;
}

template <int Nv, int Nc>
void DualActiveSetSolver<Nv, Nc>::drop(int k) {
  const int q = q_;
  flags_[ws_id_[k]] = Flag::kFree;
  for (int j = k; j < q - 1; ++j) {
    M_.col(j) = M_.col(j + 1);
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    u_(j) = u_(j + 1);
    b_(j) = b_(j + 1);
    ws_id_[j] = ws_id_[j + 1];
    ws_sign_[j] = ws_sign_[j + 1];
    ws_eq_[j] = ws_eq_[j + 1];
  }
  // R is now upper Hessenberg in columns k..q-2: rotate rows (j, j+1) to clear R(j+1, j).
  for (int j = k; j < q - 1; ++j) {
    const double a = R_(j, j);
    const double bb = R_(j + 1, j);
    const double h = std::hypot(a, bb);
    if (h == 0.0) continue;
    const double c = a / h;
    const double s = bb / h;
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int col = j + 1; col < q - 1; ++col) {
      const double t1 = R_(j, col);
      const double t2 = R_(j + 1, col);
      R_(j, col) = c * t1 + s * t2;
      R_(j + 1, col) = -s * t1 + c * t2;
    }
  }
  q_ = q - 1;
}

template <int Nv, int Nc>
bool DualActiveSetSolver<Nv, Nc>::solve_working_set(VectorV& x, int& iterations) {
  bool within_cap = true;
  for (;;) {
    const int q = q_;
    if (q == 0) break;
    auto u = u_.head(q);
    u.noalias() = M_.leftCols(q).transpose() * gt_;
    u += b_.head(q);
    R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().transpose().solveInPlace(u);
    R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().solveInPlace(u);
    double scale = 1.0;
    for (int k = 0; k < q; ++k) scale = std::max(scale, std::abs(u(k)));
    int worst = -1;
    double worst_u = -settings_.dual_tol * scale;
    for (int k = 0; k < q; ++k) {
      if (!ws_eq_[k] && u(k) < worst_u) {
        worst_u = u(k);
        worst = k;
      }
    }
    if (worst < 0) {
      for (int k = 0; k < q; ++k) {
        if (!ws_eq_[k]) u(k) = std::max(u(k), 0.0);
      }
      break;
    }
    if (iterations >= settings_.max_iterations) {
      within_cap = false;
      break;
    }
    ++iterations;
    drop(worst);
  }
  // x = L^{-T} (M u - g~)
  z_ = -gt_;
  if (q_ > 0) z_.noalias() += M_.leftCols(q_) * u_.head(q_);
  llt_.matrixU().solveInPlace(z_);
  x = z_;
  return within_cap;
}

template <int Nv, int Nc>
void DualActiveSetSolver<Nv, Nc>::write_outputs() {
  lambda_.setZero();
  mu_.setZero();
  for (int k = 0; k < q_; ++k) {
    const int id = ws_id_[k];
    // n = sign * a and H x + g - sum u n = 0  =>  coefficient of a is -sign * u.
    const double coeff = -ws_sign_[k] * u_(k);
    ActiveConstraint& out = active_out_[static_cast<std::size_t>(k)];
    out.side = ws_sign_[k] > 0.0 ? ActiveConstraint::Side::kLower : ActiveConstraint::Side::kUpper;
    if (id < Nc) {
      lambda_(id) = coeff;
      out.kind = ActiveConstraint::Kind::kRow;
      out.index = id;
    } else {
      mu_(id - Nc) = coeff;
      out.kind = ActiveConstraint::Kind::kBound;
      out.index = id - Nc;
    }
  }
}

template <int Nv, int Nc>
QpInfo DualActiveSetSolver<Nv, Nc>::solve(const Problem& qp, VectorV& x) {
  QpInfo info;
  clear_state();
  x.setZero();
  if (!valid_input(qp)) {
    info.status = QpStatus::kInvalidInput;
    return info;
  }
  llt_.compute(qp.H);
  if (llt_.info() != Eigen::Success) {
    info.status = QpStatus::kNumericalTrouble;
    return info;
  }
  const double dmin = llt_.matrixLLT().diagonal().minCoeff();
  const double hmax = qp.H.diagonal().maxCoeff();
  if (!(dmin > 0.0) || !(dmin * dmin >= settings_.pd_tol * hmax)) {
    info.status = QpStatus::kNumericalTrouble;
    return info;
  }
  // Unconstrained minimiser x = -H^{-1} g = -L^{-T} g~ with g~ = L^{-1} g.
  gt_ = qp.g;
  llt_.matrixL().solveInPlace(gt_);
  x = -gt_;
  llt_.matrixU().solveInPlace(x);

  int iterations = 0;
  QpStatus status = QpStatus::kSolved;
  // Equality rows first, then the warm start (see the file comment).
  for (int i = 0; i < Nc; ++i) {
    if (qp.lower(i) == qp.upper(i)) try_append(qp, i, 1.0, true);
  }
  for (int k = 0; k < warm_count_; ++k) {
    const ActiveConstraint& c = warm_[static_cast<std::size_t>(k)];
    const bool is_row = c.kind == ActiveConstraint::Kind::kRow;
    if (c.index < 0 || c.index >= (is_row ? Nc : Nv)) continue;
    const int id = is_row ? c.index : Nc + c.index;
    if (flags_[id] != Flag::kFree) continue;
    const double sign = c.side == ActiveConstraint::Side::kLower ? 1.0 : -1.0;
    if (!std::isfinite(side_rhs(qp, id, sign))) continue;
    try_append(qp, id, sign, false);
  }
  bool within_cap = true;
  if (q_ > 0) within_cap = solve_working_set(x, iterations);
  for (int k = 0; k < q_; ++k) warm_kept_ += ws_eq_[k] ? 0 : 1;
  bool polished = true;

  while (within_cap) {
    // 1. Most violated side among the constraints outside W.
    ax_.noalias() = qp.A * x;
    int p = -1;
    double p_sign = 1.0;
    double p_slack = -settings_.primal_tol;
    auto consider = [&](int id, double value, double lo, double hi) {
      if (flags_[id] != Flag::kFree) return;
      if (value - lo < p_slack) {
        p_slack = value - lo;
        p = id;
        p_sign = 1.0;
      }
      if (hi - value < p_slack) {
        p_slack = hi - value;
        p = id;
        p_sign = -1.0;
      }
    };
    for (int i = 0; i < Nc; ++i) consider(i, ax_(i), qp.lower(i), qp.upper(i));
    for (int i = 0; i < Nv; ++i) consider(Nc + i, x(i), qp.x_lower(i), qp.x_upper(i));
    if (p < 0) {
      if (polished) break;
      within_cap = solve_working_set(x, iterations);
      polished = true;
      continue;
    }
    polished = false;
    // 2. Steps towards satisfying p.
    side_direction(qp, p, p_sign, mp_);
    const double mp_norm = mp_.norm();
    double sp = p_slack;  // n_p'x - b_p < 0
    double up = 0.0;      // multiplier of p, accumulated over partial steps
    for (;;) {
      if (iterations >= settings_.max_iterations) {
        within_cap = false;
        break;
      }
      ++iterations;
      const int q = q_;
      auto y = y_.head(q);
      auto r = r_.head(q);
      y.noalias() = M_.leftCols(q).transpose() * mp_;
      R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().transpose().solveInPlace(y);
      r = y;
      R_.topLeftCorner(q, q).template triangularView<Eigen::Upper>().solveInPlace(r);
      w_ = mp_;
      w_.noalias() -= M_.leftCols(q) * r;
      const double w2 = w_.squaredNorm();
      // A full working set spans R^Nv, so p's normal depends on it whatever rounding says
      // (a fuzzed, badly scaled problem once left w2 above the tolerance there, and append()
      // wrote past the factors).
      const bool dependent = q >= Nv || !(std::sqrt(w2) > settings_.dependence_tol * mp_norm);
      // Largest dual step that keeps the active inequality multipliers >= 0.
      double t1 = kInf;
      int blocking = -1;
      for (int k = 0; k < q; ++k) {
        if (ws_eq_[k] || !(r(k) > 0.0)) continue;
        const double ratio = u_(k) / r(k);
        if (ratio < t1) {
          t1 = ratio;
          blocking = k;
        }
      }
      const double t2 = dependent ? kInf : -sp / w2;
      if (blocking < 0 && dependent) {
        status = QpStatus::kInfeasible;
        within_cap = false;  // leave the outer loop
        break;
      }
      const double t = std::min(t1, t2);
      if (!dependent) {
        z_ = w_;
        llt_.matrixU().solveInPlace(z_);  // z = L^{-T} w = H^{-1} n_p - H^{-1} N r
        x.noalias() += t * z_;
        sp += t * w2;
      }
      u_.head(q) -= t * r;
      up += t;
      if (t2 <= t1) {
        append(p, p_sign, false, side_rhs(qp, p, p_sign), std::sqrt(w2), up);
        break;
      }
      u_(blocking) = 0.0;
      drop(blocking);
    }
  }
  if (status == QpStatus::kSolved && !within_cap) status = QpStatus::kIterationLimit;
  if (!x.allFinite()) {
    status = QpStatus::kNumericalTrouble;
    x.setZero();
  }
  write_outputs();
  info.status = status;
  info.iterations = iterations;
  info.objective = 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
  return info;
}

}  // namespace deckland::mpc
