// Stochastic mode back end: problem (3) with the log form of (4) through Ipopt's C++ TNLP interface.
// The only translation unit that includes Ipopt headers.
//
// Variables x[i][k], k = 0..K (k = K virtual), bounds [lo, hi] ⊆ [0, 1].
// Rows 0..N−1:  Σ_k x[i][k] = 1                                   (3c)
// Rows N..:     Σ_i h(x[i][k]; L[i][k]) ≤ log(1 − P_k) − margin    (4), one per non-vacuous task,
// with h = log(1 − x·L) (concave) continued by its tangent below 1 − xL = kLogFloor, so L = 1 stays
// finite; h ≥ log(1 − xL) everywhere, hence every point feasible here is feasible for (4).
// Objective: minimize −Σ V·x / scale (scale = max |V|, for conditioning).
#include <sstream>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "solvers.hpp"

namespace twtlkit::alloc::detail {

namespace {

std::mutex& ipopt_mutex() {
  static std::mutex m;  // MUMPS (Ipopt 3.11) is not thread-safe: one solve at a time per process
  return m;
}

using Ipopt::Index;
using Ipopt::Number;

class AllocationTnlp final : public Ipopt::TNLP {
 public:
  AllocationTnlp(const AllocationProblem& p, const std::vector<double>& rhs, const std::vector<double>* start,
                 const std::vector<double>* lo, const std::vector<double>* hi)
      : p_(p), n_(p.num_robots()), k_(p.num_tasks()), cols_(k_ + 1), start_(start), lo_(lo), hi_(hi) {
    for (std::size_t k = 0; k < k_; ++k) {
      if (!std::isfinite(rhs[k])) continue;
      rows_.push_back(k);
      rhs_.push_back(rhs[k]);
    }
    scale_ = 0.0;
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t k = 0; k < cols_; ++k) scale_ = std::max(scale_, std::fabs(p.v(i, k)));
    if (scale_ == 0.0) scale_ = 1.0;
    // Jacobian / Hessian structure: entries of task rows only where L > 0.
    for (std::size_t r = 0; r < rows_.size(); ++r)
      for (std::size_t i = 0; i < n_; ++i)
        if (p.l(i, rows_[r]) > 0) task_entries_.push_back({r, i});
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(n_ * cols_);
    m = static_cast<Index>(n_ + rows_.size());
    nnz_jac = static_cast<Index>(n_ * cols_ + task_entries_.size());
    nnz_h = static_cast<Index>(task_entries_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    for (Index j = 0; j < n; ++j) {
      xl[j] = lo_ ? (*lo_)[static_cast<std::size_t>(j)] : 0.0;
      xu[j] = hi_ ? (*hi_)[static_cast<std::size_t>(j)] : 1.0;
    }
    for (std::size_t i = 0; i < n_; ++i) gl[i] = gu[i] = 1.0;
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      gl[n_ + r] = -1e20;
      gu[n_ + r] = rhs_[r];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (!init_x) return true;
    for (Index j = 0; j < n; ++j) {
      const auto u = static_cast<std::size_t>(j);
      double v = start_ ? (*start_)[u] : 1.0 / static_cast<double>(cols_);
      const double l = lo_ ? (*lo_)[u] : 0.0, h = hi_ ? (*hi_)[u] : 1.0;
      x[j] = std::clamp(v, l, h);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    double s = 0.0;
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t k = 0; k < cols_; ++k) s += p_.v(i, k) * x[i * cols_ + k];
    f = -s / scale_;
    return true;
  }

  bool eval_grad_f(Index, const Number*, bool, Number* g) override {
    for (std::size_t i = 0; i < n_; ++i)
      for (std::size_t k = 0; k < cols_; ++k) g[i * cols_ + k] = -p_.v(i, k) / scale_;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    for (std::size_t i = 0; i < n_; ++i) {
      double s = 0.0;
      for (std::size_t k = 0; k < cols_; ++k) s += x[i * cols_ + k];
      g[i] = s;
    }
    for (std::size_t r = 0; r < rows_.size(); ++r) g[n_ + r] = 0.0;
    for (const auto& [r, i] : task_entries_) g[n_ + r] += log_term_value(x[i * cols_ + rows_[r]], p_.l(i, rows_[r]));
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col, Number* values) override {
    if (values == nullptr) {
      std::size_t e = 0;
      for (std::size_t i = 0; i < n_; ++i)
        for (std::size_t k = 0; k < cols_; ++k, ++e) {
          row[e] = static_cast<Index>(i);
          col[e] = static_cast<Index>(i * cols_ + k);
        }
      for (const auto& [r, i] : task_entries_) {
        row[e] = static_cast<Index>(n_ + r);
        col[e] = static_cast<Index>(i * cols_ + rows_[r]);
        ++e;
      }
      return true;
    }
    std::size_t e = n_ * cols_;
    std::fill(values, values + e, 1.0);
    for (const auto& [r, i] : task_entries_) values[e++] = log_term_slope(x[i * cols_ + rows_[r]], p_.l(i, rows_[r])).d1;
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number, Index, const Number* lambda, bool, Index, Index* row,
              Index* col, Number* values) override {
    if (values == nullptr) {
      std::size_t e = 0;
      for (const auto& [r, i] : task_entries_) {
        row[e] = col[e] = static_cast<Index>(i * cols_ + rows_[r]);
        ++e;
      }
      return true;
    }
    std::size_t e = 0;
    for (const auto& [r, i] : task_entries_)
      values[e++] = lambda[n_ + r] * log_term_slope(x[i * cols_ + rows_[r]], p_.l(i, rows_[r])).d2;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number f, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    objective_ = -f * scale_;
    status_ = status;
  }

  std::vector<double> x_;
  double objective_ = 0.0;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;

 private:
  struct Entry {
    std::size_t r, i;
  };
  const AllocationProblem& p_;
  std::size_t n_, k_, cols_;
  const std::vector<double>* start_;
  const std::vector<double>* lo_;
  const std::vector<double>* hi_;
  std::vector<std::size_t> rows_;
  std::vector<double> rhs_;
  std::vector<Entry> task_entries_;
  double scale_ = 1.0;
};

// One long-lived application per process. Creating an IpoptApplication registers all of Ipopt's
// options (a few hundred strings) and Initialize() re-parses them; that dominated a 40-variable solve.
// Each OptimizeTNLP still builds a fresh algorithm (and MUMPS instance) from the current options, so a
// failed solve leaves nothing behind for the next one. Created on first use and used only under
// ipopt_mutex(). Deliberately never destroyed: its destructor would run MUMPS' terminate during static
// destruction, outside the lock and after other statics it may touch are gone. Between solves it still
// holds the last TNLP (whose references are then stale); Ipopt never calls it again.
Ipopt::IpoptApplication* shared_application() {
  static Ipopt::SmartPtr<Ipopt::IpoptApplication>* const holder = [] {
    auto* h = new Ipopt::SmartPtr<Ipopt::IpoptApplication>(IpoptApplicationFactory());
    Ipopt::IpoptApplication& a = **h;
    a.Options()->SetStringValue("sb", "yes");
    a.Options()->SetIntegerValue("print_level", 0);
    a.Options()->SetNumericValue("tol", 1e-9);
    a.Options()->SetNumericValue("constr_viol_tol", 1e-10);
    // Adaptive mu also for warm starts: "monotone" from mu_init 1e-4 was 2-3x faster per warm solve but
    // changed the Case 1 simulation's allocations (reward per episode 447.6 -> 395.5), so it is not used.
    a.Options()->SetStringValue("mu_strategy", "adaptive");
    // MUMPS' default extra workspace (1000 % of its estimate) made each factorization grow and trim the
    // heap by megabytes (page faults, brk); 50 % suffices here, and Ipopt doubles it and refactorizes
    // if MUMPS ever reports too little (INFO(1) = -9). Measured: about −30 % CPU per solve.
    a.Options()->SetIntegerValue("mumps_mem_percent", 50);
    // Initialize() without arguments would read ./ipopt.opt, so a stray file in the user's working
    // directory could silently change the solver; read options from an empty stream instead.
    std::istringstream no_options_file;
    if (a.Initialize(no_options_file) != Ipopt::Solve_Succeeded) *h = nullptr;
    return h;
  }();
  return Ipopt::IsValid(*holder) ? Ipopt::GetRawPtr(*holder) : nullptr;
}

}  // namespace

LocalOutcome ipopt_solve(const AllocationProblem& problem, const std::vector<double>& rhs,
                         const std::vector<double>* start, const std::vector<double>* lo,
                         const std::vector<double>* hi, int max_iterations, double time_limit) {
  // Every Ipopt call, including creating the shared application and the MUMPS init/terminate inside
  // OptimizeTNLP (the previous solve's algorithm is released there), happens under this lock.
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  LocalOutcome out;
  Ipopt::IpoptApplication* app = shared_application();
  if (app == nullptr) {
    out.status = "ipopt initialization failed";
    return out;
  }
  // Per-solve options: all of them are set on every call so nothing carries over from the last solve.
  app->Options()->SetIntegerValue("max_iter", max_iterations);
  app->Options()->SetNumericValue("max_cpu_time", std::max(0.01, time_limit));
  if (start != nullptr) {
    // Warm start: the previous point is close; push it only slightly into the interior.
    app->Options()->SetNumericValue("bound_push", 1e-6);
    app->Options()->SetNumericValue("bound_frac", 1e-6);
    app->Options()->SetNumericValue("mu_init", 1e-4);
  } else {
    // Ipopt's defaults.
    app->Options()->SetNumericValue("bound_push", 1e-2);
    app->Options()->SetNumericValue("bound_frac", 1e-2);
    app->Options()->SetNumericValue("mu_init", 1e-1);
  }
  Ipopt::SmartPtr<AllocationTnlp> tnlp = new AllocationTnlp(problem, rhs, start, lo, hi);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
  out.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  out.x = tnlp->x_;
  out.objective = tnlp->objective_;
  out.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  switch (status) {
    case Ipopt::Solve_Succeeded: out.status = "solved"; break;
    case Ipopt::Solved_To_Acceptable_Level: out.status = "solved to acceptable level"; break;
    case Ipopt::Infeasible_Problem_Detected: out.status = "local infeasibility"; break;
    case Ipopt::Maximum_Iterations_Exceeded: out.status = "iteration limit"; break;
    case Ipopt::Maximum_CpuTime_Exceeded: out.status = "time limit"; break;
    default: out.status = "ipopt status " + std::to_string(static_cast<int>(status)); break;
  }
  return out;
}

}  // namespace twtlkit::alloc::detail
