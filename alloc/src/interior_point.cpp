// Stochastic mode's own local solver: a feasible primal-dual interior-point method specialised to the
// log form of problem (3)/(4) (see solvers.hpp for the model). Written because a general NLP code
// spends almost all of its time on bookkeeping for this tiny, very structured problem (Ipopt 3.11:
// ≈ 20 ms per solve for 8 robots × 4 tasks, most of it in timing calls and allocation), and the
// bi-level loop solves it once per episode.
//
// Model (minimize form; scale = max |V|):
//   min  −Σ V·x / scale
//   s.t. Σ_k x[i][k] = 1                     (y_i)   robots i = 1..N                     (3c)
//        g_r(x) ≤ c_r                        (λ_r)   one row r per non-vacuous task k_r   (4)
//        x ≥ 0                               (z)                                        (3d)
// with g_r(x) = Σ_i h(x[i][k_r]; L[i][k_r]) and h the log term of solvers.hpp (concave, so the problem
// is nonconvex and the answer a local optimum, like Ipopt's).
//
// Method. Every iterate is strictly feasible: x > 0 on the simplices and slack s = c − g(x) > 0, so
// the line search needs no penalty or filter — it is Armijo backtracking on the primal barrier
// function f − μ Σ log x − μ Σ log s. Directions are primal-dual Newton steps (Wächter & Biegler,
// Math. Prog. 106, 2006, §2) with Ipopt's inertia correction (δ·I added to the Hessian until the KKT
// matrix has as many positive eigenvalues as variables), which makes them descent directions of the
// barrier function on the affine simplex constraints. Barrier updates are monotone (Fiacco–McCormick,
// Ipopt's κ_ε = 10, κ_μ = 0.2, θ_μ = 1.5), with fraction-to-the-boundary steps and Ipopt's multiplier
// safeguard. A start point that violates (4) first goes through phase 1: the same method on
//   min τ  s.t.  g_r(x) − τ ≤ c_r,  τ ≥ τ_lo,
// which is strictly feasible at once for τ large, and stops as soon as τ < 0 by a margin.
//
// What makes it fast is the structure of the KKT system: the Hessian of the Lagrangian is diagonal
// (each h depends on one variable), and each robot row of A and each task row of the Jacobian J touch
// disjoint variables, so after eliminating dx the reduced matrix M = [A; J] D⁻¹ [A; J]ᵀ + diag(0, S/Λ)
// has a diagonal robot block and a task block that is diagonal (plus rank one from τ in phase 1);
// eliminating dy leaves a dense K'×K' Schur complement. One iteration costs O(N·K'² + K'³). The inertia
// of the KKT matrix is read off exactly from the signs of D, of the robot block and of the eigenvalues
// of the Schur complement (Haynsworth's inertia additivity).
//
// Failure (line search stall, iteration limit, phase 1 stuck at a locally infeasible point,
// non-finite values) is reported, never hidden; solve.cpp then falls back to Ipopt and branch and
// bound, and rounds, repairs and checks every answer in exact arithmetic.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers.hpp"

namespace twtlkit::alloc::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Index = Eigen::Index;
constexpr int kMaxRows = static_cast<int>(kInteriorPointMaxTasks);
// The K'×K' Schur complement and its eigen-decomposition live in fixed-capacity storage: no heap
// allocation per iteration (malloc/free were ~15 % of a small solve).
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1>;

/// The instance's structure: task rows, objective scaling.
struct Structure {
  std::size_t n = 0, cols = 0, vars = 0;
  std::vector<std::size_t> task;           ///< k_r per row r
  std::vector<std::size_t> row_of_column;  ///< r with k_r = k, or rows() when column k has no row
  std::vector<double> rhs;                 ///< c_r
  std::vector<double> grad_f;              ///< −V / scale per variable
  double scale = 1.0;
  bool unsatisfiable_rhs = false;          ///< some c_r is −∞ or NaN (a threshold whose double is 1)
  [[nodiscard]] std::size_t rows() const { return task.size(); }
};

Structure make_structure(const AllocationProblem& p, const std::vector<double>& rhs) {
  Structure st;
  st.n = p.num_robots();
  st.cols = p.num_tasks() + 1;
  st.vars = st.n * st.cols;
  for (std::size_t k = 0; k < p.num_tasks(); ++k) {
    if (rhs[k] == kInf) continue;  // vacuous task (P_k = 0)
    if (!std::isfinite(rhs[k])) {
      st.unsatisfiable_rhs = true;
      continue;
    }
    st.task.push_back(k);
    st.rhs.push_back(rhs[k]);
  }
  st.row_of_column.assign(st.cols, st.rows());
  for (std::size_t r = 0; r < st.rows(); ++r) st.row_of_column[st.task[r]] = r;
  st.scale = 0.0;
  for (std::size_t j = 0; j < st.vars; ++j) st.scale = std::max(st.scale, std::fabs(p.v(j / st.cols, j % st.cols)));
  if (st.scale == 0.0) st.scale = 1.0;
  st.grad_f.resize(st.vars);
  for (std::size_t j = 0; j < st.vars; ++j) st.grad_f[j] = -p.v(j / st.cols, j % st.cols) / st.scale;
  return st;
}

/// g_r(x) and the per-robot first and second derivatives of each row (rows × n, row-major).
struct Evaluation {
  std::vector<double> g, d1, d2;
  bool finite = true;
};

/// g_r(x) only (line search trials).
void constraint_values(const AllocationProblem& p, const Structure& st, const std::vector<double>& x,
                       std::vector<double>& g) {
  g.assign(st.rows(), 0.0);
  for (std::size_t r = 0; r < st.rows(); ++r) {
    const std::size_t k = st.task[r];
    for (std::size_t i = 0; i < st.n; ++i)
      if (p.l(i, k) > 0) g[r] += log_term_value(x[i * st.cols + k], p.l(i, k));
  }
}

/// The derivatives of e at x, with e.g already holding g(x) (the accepted trial computed it).
void complete_evaluation(const AllocationProblem& p, const Structure& st, const std::vector<double>& x,
                         Evaluation& e) {
  const std::size_t rows = st.rows(), n = st.n;
  e.d1.assign(rows * n, 0.0);
  e.d2.assign(rows * n, 0.0);
  e.finite = true;
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t k = st.task[r];
    for (std::size_t i = 0; i < n; ++i) {
      const double l = p.l(i, k);
      if (l <= 0) continue;
      const LogTermSlope t = log_term_slope(x[i * st.cols + k], l);
      e.d1[r * n + i] = t.d1;
      e.d2[r * n + i] = t.d2;
    }
    e.finite = e.finite && std::isfinite(e.g[r]);
  }
}

void evaluate(const AllocationProblem& p, const Structure& st, const std::vector<double>& x, Evaluation& e) {
  constraint_values(p, st, x, e.g);
  complete_evaluation(p, st, x, e);
}

/// Largest α ∈ (0, 1] with v + α·dv ≥ (1 − τ)·v componentwise.
double fraction_to_boundary(const std::vector<double>& v, const std::vector<double>& dv, double tau) {
  double alpha = 1.0;
  for (std::size_t j = 0; j < v.size(); ++j)
    if (dv[j] < 0) alpha = std::min(alpha, -tau * v[j] / dv[j]);
  return alpha;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double e : v) m = std::max(m, std::fabs(e));
  return m;
}

/// One run of the feasible barrier method: phase 2 (the allocation objective) or phase 1 (min τ).
/// run() is the outer loop; each of its steps is a member below: start (multipliers), residuals and
/// the KKT error, the condensed Newton system with inertia correction, and the line search + update.
class BarrierRun {
 public:
  enum class Phase { Feasibility, Optimality };
  struct Result {
    bool converged = false;
    bool feasible_found = false;  ///< phase 1: reached τ < −margin
    bool out_of_time = false;
    std::string status;
    int iterations = 0;
  };

  BarrierRun(const AllocationProblem& p, const Structure& st, const InteriorPointOptions& o, Phase phase)
      : p_(p), st_(st), o_(o), phase_(phase) {}

  /// x: strictly inside the simplices. Phase 2 needs g(x) < c; phase 1 sets τ itself.
  Result run(std::vector<double>& x, double mu, int max_iterations);

 private:
  [[nodiscard]] bool tau_on() const { return phase_ == Phase::Feasibility; }
  [[nodiscard]] double grad_obj(std::size_t j) const { return tau_on() ? 0.0 : st_.grad_f[j]; }
  /// s = c − g + τ (phase 1), from constraint values g.
  void slacks_from(const std::vector<double>& g, double tau_value, std::vector<double>& s) const {
    s.resize(st_.rows());
    for (std::size_t r = 0; r < st_.rows(); ++r) s[r] = st_.rhs[r] - g[r] + (tau_on() ? tau_value : 0.0);
  }
  /// Objective value (scaled) of x and τ.
  [[nodiscard]] double objective(const std::vector<double>& x, double tau_value) const {
    if (tau_on()) return tau_value;
    double f = 0.0;
    for (std::size_t j = 0; j < st_.vars; ++j) f += st_.grad_f[j] * x[j];
    return f;
  }
  /// Barrier function; +∞ outside the strict interior.
  [[nodiscard]] double barrier(const std::vector<double>& x, double tau_value, const std::vector<double>& s,
                               double mu) const {
    double phi = objective(x, tau_value);
    for (double v : x) {
      if (!(v > 0)) return kInf;
      phi -= mu * std::log(v);
    }
    for (double v : s) {
      if (!(v > 0)) return kInf;
      phi -= mu * std::log(v);
    }
    if (tau_on()) {
      if (!(tau_value - tau_lo_ > 0)) return kInf;
      phi -= mu * std::log(tau_value - tau_lo_);
    }
    return std::isfinite(phi) ? phi : kInf;
  }

  /// Constraint values, τ, slacks and centred multipliers at the start point; false (with status) when
  /// the point is unusable.
  bool start(const std::vector<double>& x, double mu, Result& res);
  /// Stationarity (rx, rx_τ) and simplex residuals at the current iterate. The constraints hold exactly.
  void residuals(const std::vector<double>& x);
  /// Scaled KKT error with complementarity measured against `target` (Ipopt's E_μ).
  [[nodiscard]] double kkt_error(const std::vector<double>& x, double target) const;
  /// The primal-dual Newton direction (condensed system, Schur complement in the task rows), with
  /// Ipopt's inertia correction; false when no correction gives the right inertia or it is not finite.
  bool newton_direction(const std::vector<double>& x, double mu, Result& res);
  /// Fraction-to-the-boundary step lengths, Armijo backtracking on the barrier function and the
  /// primal-dual update; false (with status) when the line search fails or values become non-finite.
  bool step(std::vector<double>& x, double mu, double frac, Result& res);

  const AllocationProblem& p_;
  const Structure& st_;
  const InteriorPointOptions& o_;
  Phase phase_;
  double tau_lo_ = -1.0;
  // Iterate (besides x, which the caller owns): τ, slacks, multipliers, and g with its derivatives.
  double tau_ = 0.0, z_tau_ = 0.0;
  std::vector<double> s_, z_, lambda_, y_;
  Evaluation ev_;
  double last_delta_ = 0.0;  // last nonzero inertia correction (Ipopt's δ_w^last)
  // Residuals and the Newton direction.
  double rx_tau_ = 0.0, simplex_residual_ = 0.0;
  std::vector<double> rx_, ry_;
  std::vector<double> dx_, dz_, dy_, ds_, dl_;
  double dtau_ = 0.0, dz_tau_ = 0.0;
  // Workspace of the condensed system and the line search (kept across iterations: no reallocation).
  std::vector<double> rt_, d_, a_, u_, e_diag_, x_trial_, g_trial_, s_trial_;
  SmallMatrix schur_;
  Eigen::MatrixXd b_mat_, b_over_a_;
  SmallVector rhs_l_, jacobi_;
  Eigen::SelfAdjointEigenSolver<SmallMatrix> eig_;
};

bool BarrierRun::start(const std::vector<double>& x, double mu, Result& res) {
  const std::size_t n = st_.n, cols = st_.cols, vars = st_.vars, rows = st_.rows();
  evaluate(p_, st_, x, ev_);
  if (!ev_.finite) {
    res.status = "non-finite constraint value";
    return false;
  }
  // τ (phase 1 only): start with every slack at least 1, bound τ_lo one unit below zero.
  tau_ = 0.0;
  z_tau_ = 0.0;
  if (tau_on()) {
    for (std::size_t r = 0; r < rows; ++r) tau_ = std::max(tau_, ev_.g[r] - st_.rhs[r] + 1.0);
    tau_lo_ = -1.0;
    z_tau_ = mu / (tau_ - tau_lo_);
  }
  slacks_from(ev_.g, tau_, s_);
  for (double v : s_)
    if (!(v > 0)) {
      res.status = "start point violates (4)";
      return false;
    }
  // Centred multipliers; y by least squares on each robot's stationarity rows.
  z_.resize(vars);
  lambda_.resize(rows);
  y_.assign(n, 0.0);
  for (std::size_t j = 0; j < vars; ++j) z_[j] = mu / x[j];
  for (std::size_t r = 0; r < rows; ++r) lambda_[r] = mu / s_[r];
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k < cols; ++k) {
      const std::size_t j = i * cols + k, r = st_.row_of_column[k];
      sum += grad_obj(j) - z_[j] + (r < rows ? lambda_[r] * ev_.d1[r * n + i] : 0.0);
    }
    y_[i] = -sum / static_cast<double>(cols);
  }
  last_delta_ = 0.0;
  rx_.resize(vars);
  ry_.resize(n);
  rt_.resize(vars);
  d_.resize(vars);
  dx_.resize(vars);
  dz_.resize(vars);
  dy_.resize(n);
  ds_.resize(rows);
  dl_.resize(rows);
  a_.resize(n);
  u_.resize(n);
  e_diag_.resize(rows);
  x_trial_.resize(vars);
  schur_.resize(static_cast<Index>(rows), static_cast<Index>(rows));
  b_mat_.resize(static_cast<Index>(n), static_cast<Index>(rows));
  b_over_a_.resize(static_cast<Index>(n), static_cast<Index>(rows));
  rhs_l_.resize(static_cast<Index>(rows));
  jacobi_.resize(static_cast<Index>(rows));
  return true;
}

void BarrierRun::residuals(const std::vector<double>& x) {
  const std::size_t n = st_.n, cols = st_.cols, vars = st_.vars, rows = st_.rows();
  for (std::size_t j = 0; j < vars; ++j) rx_[j] = grad_obj(j) + y_[j / cols] - z_[j];
  rx_tau_ = 0.0;
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t i = 0; i < n; ++i) rx_[i * cols + st_.task[r]] += lambda_[r] * ev_.d1[r * n + i];
  if (tau_on()) {
    rx_tau_ = 1.0 - z_tau_;
    for (double l : lambda_) rx_tau_ -= l;
  }
  simplex_residual_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double sum = -1.0;
    for (std::size_t k = 0; k < cols; ++k) sum += x[i * cols + k];
    ry_[i] = sum;
    simplex_residual_ = std::max(simplex_residual_, std::fabs(sum));
  }
}

double BarrierRun::kkt_error(const std::vector<double>& x, double target) const {
  const std::size_t n = st_.n, vars = st_.vars, rows = st_.rows();
  double dual_sum = 0.0;
  for (double v : y_) dual_sum += std::fabs(v);
  for (double v : lambda_) dual_sum += std::fabs(v);
  for (double v : z_) dual_sum += std::fabs(v);
  const double s_d = std::max(1.0, dual_sum / static_cast<double>(n + rows + vars) / 100.0);
  double comp = 0.0;
  for (std::size_t j = 0; j < vars; ++j) comp = std::max(comp, std::fabs(x[j] * z_[j] - target));
  for (std::size_t r = 0; r < rows; ++r) comp = std::max(comp, std::fabs(s_[r] * lambda_[r] - target));
  if (tau_on()) comp = std::max(comp, std::fabs((tau_ - tau_lo_) * z_tau_ - target));
  return std::max({max_abs(rx_) / s_d, std::fabs(rx_tau_) / s_d, simplex_residual_, comp / s_d});
}

bool BarrierRun::newton_direction(const std::vector<double>& x, double mu, Result& res) {
  const std::size_t n = st_.n, cols = st_.cols, vars = st_.vars, rows = st_.rows();
  const auto& ev = ev_;
  // r̃ = ∇obj + Aᵀy + Jᵀλ − μ/x (bound multipliers eliminated), E = S/Λ, and for the slack rows
  // t_r = −μ/λ_r + s_r (the rows hold exactly, so their residual is 0).
  for (std::size_t j = 0; j < vars; ++j) rt_[j] = rx_[j] + z_[j] - mu / x[j];
  const double rt_tau = tau_on() ? rx_tau_ + z_tau_ - mu / (tau_ - tau_lo_) : 0.0;
  for (std::size_t r = 0; r < rows; ++r) e_diag_[r] = s_[r] / lambda_[r];
  double delta = 0.0, d_tau = 0.0;
  bool solved = false;
  for (int attempt = 0; attempt < 80 && !solved; ++attempt) {
    std::size_t negative_d = 0, negative_m = 0;
    bool singular = false;
    for (std::size_t j = 0; j < vars; ++j) {
      const std::size_t r = st_.row_of_column[j % cols];
      d_[j] = (r < rows ? lambda_[r] * ev.d2[r * n + j / cols] : 0.0) + z_[j] / x[j] + delta;
      if (!(std::fabs(d_[j]) > 1e-300)) singular = true;
      if (d_[j] < 0) ++negative_d;
    }
    if (tau_on()) d_tau = z_tau_ / (tau_ - tau_lo_) + delta;  // always > 0
    for (std::size_t i = 0; i < n && !singular; ++i) {
      double sum = 0.0, scale = 0.0;
      for (std::size_t k = 0; k < cols; ++k) {
        sum += 1.0 / d_[i * cols + k];
        scale = std::max(scale, std::fabs(1.0 / d_[i * cols + k]));
      }
      a_[i] = sum;
      if (!(std::fabs(sum) > 1e-12 * scale)) singular = true;
      if (sum < 0) ++negative_m;
    }
    if (!singular) {
      // B[i][r] = J_{r,i} / D_{i,k_r};  S = diag(G + E) + 11ᵀ/D_τ − Bᵀ diag(1/a) B.
      for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t i = 0; i < n; ++i) {
          const double b = ev.d1[r * n + i] / d_[i * cols + st_.task[r]];
          b_mat_(static_cast<Index>(i), static_cast<Index>(r)) = b;
          b_over_a_(static_cast<Index>(i), static_cast<Index>(r)) = b / a_[i];
        }
      // −Bᵀ diag(1/a) B as one matrix product (blocked and vectorized by Eigen): at N = 10,000,
      // K = 50 this is the O(N·K²) part of an iteration.
      if (rows > 0) schur_.noalias() = -(b_mat_.transpose() * b_over_a_);
      for (std::size_t r = 0; r < rows; ++r) {
        double diagonal = e_diag_[r];
        for (std::size_t i = 0; i < n; ++i) diagonal += ev.d1[r * n + i] * b_mat_(static_cast<Index>(i), static_cast<Index>(r));
        schur_(static_cast<Index>(r), static_cast<Index>(r)) += diagonal;
      }
      if (tau_on()) schur_.array() += 1.0 / d_tau;
      // Symmetric diagonal scaling (a congruence: inertia unchanged) before the eigen-decomposition:
      // an inactive row's E = s/λ can be 1e14 near the end while an active row's eigenvalue is 1e-8,
      // and an unscaled cutoff would call the latter singular.
      for (std::size_t r = 0; r < rows; ++r) {
        const double diagonal = std::fabs(schur_(static_cast<Index>(r), static_cast<Index>(r)));
        jacobi_(static_cast<Index>(r)) = diagonal > 0 && std::isfinite(diagonal) ? 1.0 / std::sqrt(diagonal) : 1.0;
      }
      if (rows > 0) {
        schur_ = jacobi_.asDiagonal() * schur_ * jacobi_.asDiagonal();
        eig_.compute(schur_);
        if (eig_.info() != Eigen::Success) singular = true;
      }
      if (!singular && rows > 0) {
        const auto& values = eig_.eigenvalues();
        const double cutoff = 1e-13 * std::max(1.0, values.cwiseAbs().maxCoeff());
        for (Index q = 0; q < values.size(); ++q) {
          if (std::fabs(values(q)) <= cutoff) singular = true;
          if (values(q) < 0) ++negative_m;
        }
      }
      // Correct inertia ⇔ M has exactly as many negative eigenvalues as D (D_τ > 0 always).
      if (!singular && negative_m == negative_d) {
        // u = r_y − A D⁻¹ r̃ (robots; r_y = Ax − 1 is round-off, corrected here so that it cannot
        // accumulate), w = −t − J D⁻¹ r̃ (tasks), then dy eliminated.
        for (std::size_t i = 0; i < n; ++i) {
          double sum = 0.0;
          for (std::size_t k = 0; k < cols; ++k) sum += rt_[i * cols + k] / d_[i * cols + k];
          u_[i] = ry_[i] - sum;
        }
        for (std::size_t r = 0; r < rows; ++r) {
          double w = mu / lambda_[r] - s_[r];
          for (std::size_t i = 0; i < n; ++i) w -= b_mat_(static_cast<Index>(i), static_cast<Index>(r)) * rt_[i * cols + st_.task[r]];
          if (tau_on()) w += rt_tau / d_tau;  // J's τ column is −1
          for (std::size_t i = 0; i < n; ++i) w -= b_over_a_(static_cast<Index>(i), static_cast<Index>(r)) * u_[i];
          rhs_l_(static_cast<Index>(r)) = w;
        }
        if (rows > 0) {
          const SmallVector scaled_rhs = jacobi_.asDiagonal() * rhs_l_;
          const SmallVector sol = jacobi_.asDiagonal() *
              (eig_.eigenvectors() * (eig_.eigenvalues().cwiseInverse().asDiagonal() * (eig_.eigenvectors().transpose() * scaled_rhs)));
          for (std::size_t r = 0; r < rows; ++r) dl_[r] = sol(static_cast<Index>(r));
        }
        // dy = (u − B·dλ) / a, column by column (B is column-major).
        for (std::size_t i = 0; i < n; ++i) dy_[i] = u_[i];
        for (std::size_t r = 0; r < rows; ++r)
          for (std::size_t i = 0; i < n; ++i) dy_[i] -= b_mat_(static_cast<Index>(i), static_cast<Index>(r)) * dl_[r];
        for (std::size_t i = 0; i < n; ++i) dy_[i] /= a_[i];
        for (std::size_t j = 0; j < vars; ++j) dx_[j] = rt_[j] + dy_[j / cols];
        for (std::size_t r = 0; r < rows; ++r)
          for (std::size_t i = 0; i < n; ++i) dx_[i * cols + st_.task[r]] += ev.d1[r * n + i] * dl_[r];
        for (std::size_t j = 0; j < vars; ++j) dx_[j] = -dx_[j] / d_[j];
        solved = true;
        if (delta > 0) last_delta_ = delta;
        break;
      }
    }
    // Ipopt's inertia-correction schedule (δ_0 = 10⁻⁴, κ⁻ = 1/3, κ⁺ = 8, κ̄⁺ = 100).
    if (delta == 0.0) delta = last_delta_ == 0.0 ? 1e-4 : std::max(1e-20, last_delta_ / 3.0);
    else delta *= last_delta_ == 0.0 ? 100.0 : 8.0;
    if (delta > 1e40) break;
  }
  if (!solved) {
    res.status = "inertia correction failed";
    return false;
  }
  dtau_ = 0.0;
  if (tau_on()) {
    double sum_dl = 0.0;
    for (double v : dl_) sum_dl += v;
    dtau_ = -(rt_tau - sum_dl) / d_tau;
  }
  // Linearized slack step (the true slack after the step is larger: g is concave).
  for (std::size_t r = 0; r < rows; ++r) {
    double jd = 0.0;
    for (std::size_t i = 0; i < n; ++i) jd += ev.d1[r * n + i] * dx_[i * cols + st_.task[r]];
    ds_[r] = -jd + (tau_on() ? dtau_ : 0.0);
  }
  for (std::size_t j = 0; j < vars; ++j) dz_[j] = mu / x[j] - z_[j] - z_[j] / x[j] * dx_[j];
  dz_tau_ = tau_on() ? mu / (tau_ - tau_lo_) - z_tau_ - z_tau_ / (tau_ - tau_lo_) * dtau_ : 0.0;
  bool finite = std::isfinite(dtau_);
  for (double v : dx_) finite = finite && std::isfinite(v);
  for (double v : dl_) finite = finite && std::isfinite(v);
  if (!finite) {
    res.status = "non-finite search direction";
    return false;
  }
  return true;
}

bool BarrierRun::step(std::vector<double>& x, double mu, double frac, Result& res) {
  const std::size_t n = st_.n, vars = st_.vars, rows = st_.rows();
  double alpha_max = std::min(fraction_to_boundary(x, dx_, frac), fraction_to_boundary(s_, ds_, frac));
  double alpha_dual = std::min(fraction_to_boundary(z_, dz_, frac), fraction_to_boundary(lambda_, dl_, frac));
  if (tau_on()) {
    if (dtau_ < 0) alpha_max = std::min(alpha_max, -frac * (tau_ - tau_lo_) / dtau_);
    if (dz_tau_ < 0) alpha_dual = std::min(alpha_dual, -frac * z_tau_ / dz_tau_);
  }
  const double phi_now = barrier(x, tau_, s_, mu);
  double slope = tau_on() ? dtau_ * (1.0 - mu / (tau_ - tau_lo_)) : 0.0;
  for (std::size_t j = 0; j < vars; ++j) slope += (grad_obj(j) - mu / x[j]) * dx_[j];
  for (std::size_t r = 0; r < rows; ++r) slope -= mu / s_[r] * ds_[r];
  double alpha = alpha_max;
  bool accepted = false;
  for (int backtrack = 0; backtrack < 50; ++backtrack, alpha *= 0.5) {
    for (std::size_t j = 0; j < vars; ++j) x_trial_[j] = x[j] + alpha * dx_[j];
    constraint_values(p_, st_, x_trial_, g_trial_);
    slacks_from(g_trial_, tau_ + alpha * dtau_, s_trial_);
    const double phi_trial = barrier(x_trial_, tau_ + alpha * dtau_, s_trial_, mu);
    // Armijo (η = 10⁻⁴); a slope that round-off made nonnegative admits no increase beyond round-off.
    const double allowed = std::min(0.0, 1e-4 * alpha * slope) + 1e-14 * std::max(1.0, std::fabs(phi_now));
    if (phi_trial <= phi_now + allowed) {
      accepted = true;
      break;
    }
  }
  if (!accepted) {
    res.status = "line search failed";
    return false;
  }
  x.swap(x_trial_);
  s_.swap(s_trial_);
  tau_ += alpha * dtau_;
  for (std::size_t i = 0; i < n; ++i) y_[i] += alpha * dy_[i];
  // Dual step; Ipopt's safeguard keeps each multiplier within a factor κ_Σ = 10^10 of μ / slack.
  for (std::size_t j = 0; j < vars; ++j) z_[j] = std::clamp(z_[j] + alpha_dual * dz_[j], mu / (1e10 * x[j]), 1e10 * mu / x[j]);
  for (std::size_t r = 0; r < rows; ++r)
    lambda_[r] = std::clamp(lambda_[r] + alpha_dual * dl_[r], mu / (1e10 * s_[r]), 1e10 * mu / s_[r]);
  if (tau_on()) z_tau_ = std::clamp(z_tau_ + alpha_dual * dz_tau_, mu / (1e10 * (tau_ - tau_lo_)), 1e10 * mu / (tau_ - tau_lo_));
  ev_.g.swap(g_trial_);  // g at the accepted trial point, which x now is
  complete_evaluation(p_, st_, x, ev_);
  if (!ev_.finite) {
    res.status = "non-finite constraint value";
    return false;
  }
  return true;
}

BarrierRun::Result BarrierRun::run(std::vector<double>& x, double mu, int max_iterations) {
  Result res;
  if (!start(x, mu, res)) return res;
  for (int iter = 0;; ++iter) {
    res.iterations = iter;
    if (tau_on() && tau_ < -o_.phase1_margin) {
      res.feasible_found = true;
      res.status = "strictly feasible point found";
      return res;
    }
    residuals(x);
    if (kkt_error(x, 0.0) <= o_.tol) {
      res.converged = true;
      res.status = tau_on() ? "phase 1 converged at a point violating (4) (locally infeasible)" : "solved";
      return res;
    }
    if (iter >= max_iterations) {
      res.status = "iteration limit";
      return res;
    }
    if (std::chrono::steady_clock::now() > o_.deadline) {
      res.status = "time limit";
      res.out_of_time = true;
      return res;
    }
    while (mu > o_.tol / 10.0 && kkt_error(x, mu) <= 10.0 * mu)
      mu = std::max(o_.tol / 10.0, std::min(0.2 * mu, std::pow(mu, 1.5)));
    const double frac = std::max(0.99, 1.0 - mu);
    if (!newton_direction(x, mu, res) || !step(x, mu, frac, res)) return res;
  }
}

/// x on the simplices with every entry ≥ push (rows renormalized).
std::vector<double> interior_start(const Structure& st, const std::vector<double>* start, double push) {
  std::vector<double> x(st.vars);
  for (std::size_t i = 0; i < st.n; ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k < st.cols; ++k) {
      const std::size_t j = i * st.cols + k;
      // Cold starts: the uniform point, perturbed by a deterministic 10⁻³ so that identical robots
      // are not kept exactly symmetric (Newton steps preserve symmetry, and phase 1 can stall at a
      // symmetric saddle point where an asymmetric allocation is feasible).
      const double wiggle = static_cast<double>((i * 7919 + k * 104729) % 2001) / 1000.0 - 1.0;
      double v = start != nullptr ? (*start)[j] : (1.0 + 1e-3 * wiggle) / static_cast<double>(st.cols);
      v = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
      x[j] = std::max(v, push);
      sum += x[j];
    }
    for (std::size_t k = 0; k < st.cols; ++k) x[i * st.cols + k] /= sum;
  }
  return x;
}

}  // namespace

LocalOutcome interior_point_solve(const AllocationProblem& problem, const std::vector<double>& rhs,
                                  const std::vector<double>* start, const InteriorPointOptions& options) {
  const Structure st = make_structure(problem, rhs);
  LocalOutcome out;
  if (st.rows() > kInteriorPointMaxTasks) {
    out.status = "too many tasks for the interior-point solver";
    return out;
  }
  if (st.unsatisfiable_rhs) {
    out.status = "a threshold rounds to 1 in floating point; the float model cannot represent it";
    return out;
  }
  // A row that cannot be met even with every robot fully on its task is infeasible in the float
  // model (h is decreasing in x): say so at once instead of letting phase 1 run to its limit.
  for (std::size_t r = 0; r < st.rows(); ++r) {
    double best = 0.0;
    for (std::size_t i = 0; i < st.n; ++i)
      if (problem.l(i, st.task[r]) > 0) best += log_term_value(1.0, problem.l(i, st.task[r]));
    if (!(best < st.rhs[r])) {
      out.status = "task " + std::to_string(st.task[r]) + " cannot be met in the floating-point model";
      return out;
    }
  }
  const bool warm = start != nullptr && start->size() == st.vars;
  std::vector<double> x = interior_start(st, warm ? start : nullptr, warm ? options.warm_bound_push : options.bound_push);
  std::vector<double> g;
  constraint_values(problem, st, x, g);
  bool strictly_feasible = true;
  for (std::size_t r = 0; r < st.rows(); ++r) strictly_feasible = strictly_feasible && st.rhs[r] - g[r] > 0;
  int iterations_left = options.max_iterations;
  double mu = warm ? options.warm_mu_init : options.mu_init;
  if (!strictly_feasible) {
    BarrierRun phase1(problem, st, options, BarrierRun::Phase::Feasibility);
    const auto r1 = phase1.run(x, options.mu_init, iterations_left);
    out.iterations += r1.iterations;
    iterations_left -= r1.iterations;
    // Any strictly feasible end point will do, also when phase 1 converged with τ in (−margin, 0].
    constraint_values(problem, st, x, g);
    bool feasible = true;
    for (std::size_t r = 0; r < st.rows(); ++r) feasible = feasible && st.rhs[r] - g[r] > 0;
    if (!r1.feasible_found && !feasible) {
      out.status = "phase 1: " + r1.status;
      out.out_of_time = r1.out_of_time;
      out.x = x;
      return out;
    }
    mu = options.mu_init;  // the point is near the boundary: start phase 2 well inside the central path
  }
  BarrierRun phase2(problem, st, options, BarrierRun::Phase::Optimality);
  const auto r2 = phase2.run(x, mu, std::max(0, iterations_left));
  out.iterations += r2.iterations;
  out.converged = r2.converged;
  out.out_of_time = r2.out_of_time;
  out.status = r2.status;
  out.x = x;
  out.objective = 0.0;
  for (std::size_t j = 0; j < st.vars; ++j) out.objective -= st.grad_f[j] * x[j] * st.scale;
  return out;
}

}  // namespace twtlkit::alloc::detail
