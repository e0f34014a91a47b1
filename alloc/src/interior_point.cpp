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
class BarrierRun {
 public:
  enum class Phase { Feasibility, Optimality };
  struct Result {
    bool converged = false;
    bool feasible_found = false;  ///< phase 1: reached τ < −margin
    std::string status;
    int iterations = 0;
  };

  BarrierRun(const AllocationProblem& p, const Structure& st, const InteriorPointOptions& o, Phase phase)
      : p_(p), st_(st), o_(o), phase_(phase) {}

  /// x: strictly inside the simplices. Phase 2 needs g(x) < c; phase 1 sets τ itself.
  Result run(std::vector<double>& x, double mu, int max_iterations);

 private:
  [[nodiscard]] bool tau_on() const { return phase_ == Phase::Feasibility; }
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

  const AllocationProblem& p_;
  const Structure& st_;
  const InteriorPointOptions& o_;
  Phase phase_;
  double tau_lo_ = -1.0;
};

BarrierRun::Result BarrierRun::run(std::vector<double>& x, double mu, int max_iterations) {
  const std::size_t n = st_.n, cols = st_.cols, vars = st_.vars, rows = st_.rows();
  Result res;
  Evaluation ev;
  evaluate(p_, st_, x, ev);
  if (!ev.finite) {
    res.status = "non-finite constraint value";
    return res;
  }
  // τ (phase 1 only): start with every slack at least 1, bound τ_lo one unit below zero.
  double tau = 0.0, z_tau = 0.0;
  if (tau_on()) {
    for (std::size_t r = 0; r < rows; ++r) tau = std::max(tau, ev.g[r] - st_.rhs[r] + 1.0);
    tau_lo_ = -1.0;
    z_tau = mu / (tau - tau_lo_);
  }
  std::vector<double> s;
  slacks_from(ev.g, tau, s);
  for (double v : s)
    if (!(v > 0)) {
      res.status = "start point violates (4)";
      return res;
    }
  // Centred multipliers; y by least squares on each robot's stationarity rows.
  std::vector<double> z(vars), lambda(rows), y(n, 0.0);
  for (std::size_t j = 0; j < vars; ++j) z[j] = mu / x[j];
  for (std::size_t r = 0; r < rows; ++r) lambda[r] = mu / s[r];
  const auto grad_obj = [&](std::size_t j) { return tau_on() ? 0.0 : st_.grad_f[j]; };
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k < cols; ++k) {
      const std::size_t j = i * cols + k, r = st_.row_of_column[k];
      sum += grad_obj(j) - z[j] + (r < rows ? lambda[r] * ev.d1[r * n + i] : 0.0);
    }
    y[i] = -sum / static_cast<double>(cols);
  }

  double last_delta = 0.0;  // last nonzero inertia correction (Ipopt's δ_w^last)
  std::vector<double> rx(vars), rt(vars), d(vars), dx(vars), dz(vars), dy(n), ds(rows), dl(rows);
  std::vector<double> a(n), u(n), ry(n), e_diag(rows), x_trial(vars), g_trial, s_trial;
  SmallMatrix schur(static_cast<Index>(rows), static_cast<Index>(rows));
  Eigen::MatrixXd b_mat(static_cast<Index>(n), static_cast<Index>(rows));
  SmallVector rhs_l(static_cast<Index>(rows)), jacobi(static_cast<Index>(rows));
  Eigen::SelfAdjointEigenSolver<SmallMatrix> eig(static_cast<Index>(rows));

  for (int iter = 0;; ++iter) {
    res.iterations = iter;
    if (tau_on() && tau < -o_.phase1_margin) {
      res.feasible_found = true;
      res.status = "strictly feasible point found";
      return res;
    }
    // ---- Residuals: stationarity (rx, rx_τ) and complementarity. The constraints hold exactly. -----
    for (std::size_t j = 0; j < vars; ++j) rx[j] = grad_obj(j) + y[j / cols] - z[j];
    double rx_tau = 0.0;
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t i = 0; i < n; ++i) rx[i * cols + st_.task[r]] += lambda[r] * ev.d1[r * n + i];
    if (tau_on()) {
      rx_tau = 1.0 - z_tau;
      for (double l : lambda) rx_tau -= l;
    }
    double simplex_residual = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double sum = -1.0;
      for (std::size_t k = 0; k < cols; ++k) sum += x[i * cols + k];
      ry[i] = sum;
      simplex_residual = std::max(simplex_residual, std::fabs(sum));
    }
    const auto error_at = [&](double target) {
      double dual_sum = 0.0;
      for (double v : y) dual_sum += std::fabs(v);
      for (double v : lambda) dual_sum += std::fabs(v);
      for (double v : z) dual_sum += std::fabs(v);
      const double s_d = std::max(1.0, dual_sum / static_cast<double>(n + rows + vars) / 100.0);
      double comp = 0.0;
      for (std::size_t j = 0; j < vars; ++j) comp = std::max(comp, std::fabs(x[j] * z[j] - target));
      for (std::size_t r = 0; r < rows; ++r) comp = std::max(comp, std::fabs(s[r] * lambda[r] - target));
      if (tau_on()) comp = std::max(comp, std::fabs((tau - tau_lo_) * z_tau - target));
      return std::max({max_abs(rx) / s_d, std::fabs(rx_tau) / s_d, simplex_residual, comp / s_d});
    };
    if (error_at(0.0) <= o_.tol) {
      res.converged = true;
      res.status = tau_on() ? "phase 1 converged at a point violating (4) (locally infeasible)" : "solved";
      return res;
    }
    if (iter >= max_iterations) {
      res.status = "iteration limit";
      return res;
    }
    while (mu > o_.tol / 10.0 && error_at(mu) <= 10.0 * mu)
      mu = std::max(o_.tol / 10.0, std::min(0.2 * mu, std::pow(mu, 1.5)));
    const double frac = std::max(0.99, 1.0 - mu);

    // ---- Condensed Newton system ------------------------------------------------------------------
    // r̃ = ∇obj + Aᵀy + Jᵀλ − μ/x (bound multipliers eliminated), E = S/Λ, and for the slack rows
    // t_r = −μ/λ_r + s_r (the rows hold exactly, so their residual is 0).
    for (std::size_t j = 0; j < vars; ++j) rt[j] = rx[j] + z[j] - mu / x[j];
    const double rt_tau = tau_on() ? rx_tau + z_tau - mu / (tau - tau_lo_) : 0.0;
    for (std::size_t r = 0; r < rows; ++r) e_diag[r] = s[r] / lambda[r];
    double delta = 0.0, d_tau = 0.0;
    bool solved = false;
    for (int attempt = 0; attempt < 80 && !solved; ++attempt) {
      std::size_t negative_d = 0, negative_m = 0;
      bool singular = false;
      for (std::size_t j = 0; j < vars; ++j) {
        const std::size_t r = st_.row_of_column[j % cols];
        d[j] = (r < rows ? lambda[r] * ev.d2[r * n + j / cols] : 0.0) + z[j] / x[j] + delta;
        if (!(std::fabs(d[j]) > 1e-300)) singular = true;
        if (d[j] < 0) ++negative_d;
      }
      if (tau_on()) d_tau = z_tau / (tau - tau_lo_) + delta;  // always > 0
      for (std::size_t i = 0; i < n && !singular; ++i) {
        double sum = 0.0, scale = 0.0;
        for (std::size_t k = 0; k < cols; ++k) {
          sum += 1.0 / d[i * cols + k];
          scale = std::max(scale, std::fabs(1.0 / d[i * cols + k]));
        }
        a[i] = sum;
        if (!(std::fabs(sum) > 1e-12 * scale)) singular = true;
        if (sum < 0) ++negative_m;
      }
      if (!singular) {
        // B[i][r] = J_{r,i} / D_{i,k_r};  S = diag(G + E) + 11ᵀ/D_τ − Bᵀ diag(1/a) B.
        for (std::size_t r = 0; r < rows; ++r)
          for (std::size_t i = 0; i < n; ++i)
            b_mat(static_cast<Index>(i), static_cast<Index>(r)) = ev.d1[r * n + i] / d[i * cols + st_.task[r]];
        for (std::size_t r = 0; r < rows; ++r)
          for (std::size_t q = 0; q <= r; ++q) {
            double sum = tau_on() ? 1.0 / d_tau : 0.0;
            for (std::size_t i = 0; i < n; ++i)
              sum -= b_mat(static_cast<Index>(i), static_cast<Index>(r)) * b_mat(static_cast<Index>(i), static_cast<Index>(q)) / a[i];
            if (q == r) {
              for (std::size_t i = 0; i < n; ++i) sum += ev.d1[r * n + i] * b_mat(static_cast<Index>(i), static_cast<Index>(r));
              sum += e_diag[r];
            }
            schur(static_cast<Index>(r), static_cast<Index>(q)) = schur(static_cast<Index>(q), static_cast<Index>(r)) = sum;
          }
        // Symmetric diagonal scaling (a congruence: inertia unchanged) before the eigen-decomposition:
        // an inactive row's E = s/λ can be 1e14 near the end while an active row's eigenvalue is 1e-8,
        // and an unscaled cutoff would call the latter singular.
        for (std::size_t r = 0; r < rows; ++r) {
          const double diagonal = std::fabs(schur(static_cast<Index>(r), static_cast<Index>(r)));
          jacobi(static_cast<Index>(r)) = diagonal > 0 && std::isfinite(diagonal) ? 1.0 / std::sqrt(diagonal) : 1.0;
        }
        if (rows > 0) {
          schur = jacobi.asDiagonal() * schur * jacobi.asDiagonal();
          eig.compute(schur);
          if (eig.info() != Eigen::Success) singular = true;
        }
        if (!singular && rows > 0) {
          const auto& values = eig.eigenvalues();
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
            for (std::size_t k = 0; k < cols; ++k) sum += rt[i * cols + k] / d[i * cols + k];
            u[i] = ry[i] - sum;
          }
          for (std::size_t r = 0; r < rows; ++r) {
            double w = mu / lambda[r] - s[r];
            for (std::size_t i = 0; i < n; ++i) w -= b_mat(static_cast<Index>(i), static_cast<Index>(r)) * rt[i * cols + st_.task[r]];
            if (tau_on()) w += rt_tau / d_tau;  // J's τ column is −1
            for (std::size_t i = 0; i < n; ++i) w -= b_mat(static_cast<Index>(i), static_cast<Index>(r)) * u[i] / a[i];
            rhs_l(static_cast<Index>(r)) = w;
          }
          if (rows > 0) {
            const SmallVector scaled_rhs = jacobi.asDiagonal() * rhs_l;
            const SmallVector sol = jacobi.asDiagonal() *
                (eig.eigenvectors() * (eig.eigenvalues().cwiseInverse().asDiagonal() * (eig.eigenvectors().transpose() * scaled_rhs)));
            for (std::size_t r = 0; r < rows; ++r) dl[r] = sol(static_cast<Index>(r));
          }
          for (std::size_t i = 0; i < n; ++i) {
            double sum = u[i];
            for (std::size_t r = 0; r < rows; ++r) sum -= b_mat(static_cast<Index>(i), static_cast<Index>(r)) * dl[r];
            dy[i] = sum / a[i];
          }
          for (std::size_t j = 0; j < vars; ++j) dx[j] = rt[j] + dy[j / cols];
          for (std::size_t r = 0; r < rows; ++r)
            for (std::size_t i = 0; i < n; ++i) dx[i * cols + st_.task[r]] += ev.d1[r * n + i] * dl[r];
          for (std::size_t j = 0; j < vars; ++j) dx[j] = -dx[j] / d[j];
          solved = true;
          if (delta > 0) last_delta = delta;
          break;
        }
      }
      // Ipopt's inertia-correction schedule (δ_0 = 10⁻⁴, κ⁻ = 1/3, κ⁺ = 8, κ̄⁺ = 100).
      if (delta == 0.0) delta = last_delta == 0.0 ? 1e-4 : std::max(1e-20, last_delta / 3.0);
      else delta *= last_delta == 0.0 ? 100.0 : 8.0;
      if (delta > 1e40) break;
    }
    if (!solved) {
      res.status = "inertia correction failed";
      return res;
    }
    double dtau = 0.0;
    if (tau_on()) {
      double sum_dl = 0.0;
      for (double v : dl) sum_dl += v;
      dtau = -(rt_tau - sum_dl) / d_tau;
    }
    // Linearized slack step (the true slack after the step is larger: g is concave).
    for (std::size_t r = 0; r < rows; ++r) {
      double jd = 0.0;
      for (std::size_t i = 0; i < n; ++i) jd += ev.d1[r * n + i] * dx[i * cols + st_.task[r]];
      ds[r] = -jd + (tau_on() ? dtau : 0.0);
    }
    for (std::size_t j = 0; j < vars; ++j) dz[j] = mu / x[j] - z[j] - z[j] / x[j] * dx[j];
    const double dz_tau = tau_on() ? mu / (tau - tau_lo_) - z_tau - z_tau / (tau - tau_lo_) * dtau : 0.0;
    bool finite = std::isfinite(dtau);
    for (double v : dx) finite = finite && std::isfinite(v);
    for (double v : dl) finite = finite && std::isfinite(v);
    if (!finite) {
      res.status = "non-finite search direction";
      return res;
    }

    // ---- Step lengths and Armijo line search on the barrier function ------------------------------
    double alpha_max = std::min(fraction_to_boundary(x, dx, frac), fraction_to_boundary(s, ds, frac));
    double alpha_dual = std::min(fraction_to_boundary(z, dz, frac), fraction_to_boundary(lambda, dl, frac));
    if (tau_on()) {
      if (dtau < 0) alpha_max = std::min(alpha_max, -frac * (tau - tau_lo_) / dtau);
      if (dz_tau < 0) alpha_dual = std::min(alpha_dual, -frac * z_tau / dz_tau);
    }
    const double phi_now = barrier(x, tau, s, mu);
    double slope = tau_on() ? dtau * (1.0 - mu / (tau - tau_lo_)) : 0.0;
    for (std::size_t j = 0; j < vars; ++j) slope += (grad_obj(j) - mu / x[j]) * dx[j];
    for (std::size_t r = 0; r < rows; ++r) slope -= mu / s[r] * ds[r];
    double alpha = alpha_max;
    bool accepted = false;
    for (int backtrack = 0; backtrack < 50; ++backtrack, alpha *= 0.5) {
      for (std::size_t j = 0; j < vars; ++j) x_trial[j] = x[j] + alpha * dx[j];
      constraint_values(p_, st_, x_trial, g_trial);
      slacks_from(g_trial, tau + alpha * dtau, s_trial);
      const double phi_trial = barrier(x_trial, tau + alpha * dtau, s_trial, mu);
      // Armijo (η = 10⁻⁴); a slope that round-off made nonnegative admits no increase beyond round-off.
      const double allowed = std::min(0.0, 1e-4 * alpha * slope) + 1e-14 * std::max(1.0, std::fabs(phi_now));
      if (phi_trial <= phi_now + allowed) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      res.status = "line search failed";
      return res;
    }
    x.swap(x_trial);
    s.swap(s_trial);
    tau += alpha * dtau;
    for (std::size_t i = 0; i < n; ++i) y[i] += alpha * dy[i];
    // Dual step; Ipopt's safeguard keeps each multiplier within a factor κ_Σ = 10^10 of μ / slack.
    for (std::size_t j = 0; j < vars; ++j) z[j] = std::clamp(z[j] + alpha_dual * dz[j], mu / (1e10 * x[j]), 1e10 * mu / x[j]);
    for (std::size_t r = 0; r < rows; ++r)
      lambda[r] = std::clamp(lambda[r] + alpha_dual * dl[r], mu / (1e10 * s[r]), 1e10 * mu / s[r]);
    if (tau_on()) z_tau = std::clamp(z_tau + alpha_dual * dz_tau, mu / (1e10 * (tau - tau_lo_)), 1e10 * mu / (tau - tau_lo_));
    ev.g.swap(g_trial);  // g at the accepted trial point, which x now is
    complete_evaluation(p_, st_, x, ev);
    if (!ev.finite) {
      res.status = "non-finite constraint value";
      return res;
    }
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
      out.x = x;
      return out;
    }
    mu = options.mu_init;  // the point is near the boundary: start phase 2 well inside the central path
  }
  BarrierRun phase2(problem, st, options, BarrierRun::Phase::Optimality);
  const auto r2 = phase2.run(x, mu, std::max(0, iterations_left));
  out.iterations += r2.iterations;
  out.converged = r2.converged;
  out.status = r2.status;
  out.x = x;
  out.objective = 0.0;
  for (std::size_t j = 0; j < st.vars; ++j) out.objective -= st.grad_f[j] * x[j] * st.scale;
  return out;
}

}  // namespace twtlkit::alloc::detail
