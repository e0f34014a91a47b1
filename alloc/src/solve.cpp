// Mode dispatch, exact verification, rounding repair, infeasibility reports (see solve.hpp).
#include "twtlkit/alloc/solve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "exact.hpp"
#include "solvers.hpp"

namespace twtlkit::alloc {
namespace {

using detail::Q;
using Clock = std::chrono::steady_clock;

constexpr double kGrid = 1099511627776.0;  // 2^40 = 2^kAllocationGridBits
static_assert(kAllocationGridBits == 40);

std::vector<double> log_rhs(const AllocationProblem& p, double margin) {
  std::vector<double> rhs(p.num_tasks());
  for (std::size_t k = 0; k < p.num_tasks(); ++k) {
    const double t = p.tasks[k].threshold.value;
    rhs[k] = t > 0 ? std::log1p(-t) - margin : std::numeric_limits<double>::infinity();
  }
  return rhs;
}

// (4) per task: the interval filter settles almost every check; exact rationals decide the rest.
ExactCheck check_exact(const AllocationProblem& p, detail::LazyExactProblem& exact, const Allocation& a) {
  ExactCheck c;
  if (a.robots != p.num_robots() || a.columns != p.num_tasks() + 1 || a.p.size() != a.robots * a.columns) return c;
  c.rows_ok = detail::exact_rows_ok(a);
  c.constraints_ok = true;
  std::vector<double> column(a.robots);
  for (std::size_t k = 0; k < p.num_tasks(); ++k) {
    bool finite = true;
    for (std::size_t i = 0; i < a.robots; ++i) {
      column[i] = a.at(i, k);
      finite = finite && std::isfinite(column[i]);
    }
    bool violated = false;
    const auto filter = finite ? detail::filter_task_margin(p, k, column) : detail::MarginFilter{};
    if (!finite) {  // not an allocation at all; never hand NaN or ±∞ to the rationals
      c.margin.push_back(-std::numeric_limits<double>::infinity());
      violated = true;
    } else if (filter.sign == detail::MarginFilter::Sign::NonNegative) {
      c.margin.push_back(filter.lower);
    } else {
      std::vector<Q> q_column(a.robots);
      for (std::size_t i = 0; i < a.robots; ++i) q_column[i] = Q(column[i]);
      const Q margin = detail::exact_task_margin(exact.get().l[k], q_column, exact.get().threshold[k]);
      c.margin.push_back(detail::round_down(margin));
      violated = margin < 0;
    }
    if (violated) {
      c.constraints_ok = false;
      if (!c.first_violated) c.first_violated = TaskId(static_cast<std::uint32_t>(k));
    }
  }
  return c;
}

InfeasibilityReport reachability(const AllocationProblem& p, detail::LazyExactProblem& exact) {
  InfeasibilityReport r;
  const std::size_t n = p.num_robots();
  const std::vector<double> ones(n, 1.0);
  for (std::size_t k = 0; k < p.num_tasks(); ++k) {
    double log_prod = 0.0;
    for (std::size_t i = 0; i < n; ++i) log_prod += p.l(i, k) >= 1 ? -INFINITY : std::log1p(-p.l(i, k));
    r.max_probability.push_back(-std::expm1(log_prod));
    const auto filter = detail::filter_task_margin(p, k, ones);
    if (filter.sign == detail::MarginFilter::Sign::NonNegative) continue;
    if (filter.sign == detail::MarginFilter::Sign::Negative ||
        detail::exact_task_margin(exact.get().l[k], std::vector<Q>(n, Q(1)), exact.get().threshold[k]) < 0)
      r.unreachable.push_back(TaskId(static_cast<std::uint32_t>(k)));
  }
  return r;
}

void fill_report(const AllocationProblem& p, detail::LazyExactProblem& exact, AllocationResult& r) {
  const std::size_t n = p.num_robots(), k_count = p.num_tasks();
  r.objective = objective_value(p, r.allocation);
  r.task_probability.assign(k_count, 0.0);
  for (std::size_t k = 0; k < k_count; ++k) {
    double log_prod = 0.0;
    for (std::size_t i = 0; i < n; ++i) log_prod += std::log1p(-r.allocation.at(i, k) * p.l(i, k));
    r.task_probability[k] = -std::expm1(log_prod);
  }
  const ExactCheck check = check_exact(p, exact, r.allocation);
  r.task_margin = check.margin;
  r.exactly_verified = check.rows_ok && check.constraints_ok;
  if (!r.exactly_verified) {
    // Never report a point violating (4) (or (3c)/(3d)) as feasible.
    r.status = SolveStatus::Unknown;
    r.allocation = Allocation{};
    r.message += "; internal: exact check failed, answer withheld";
  }
}

Allocation from_x(const AllocationProblem& p, const std::vector<double>& x) {
  Allocation a{p.num_robots(), p.num_tasks() + 1, x};
  return a;
}

}  // namespace

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::Stochastic: return "stochastic";
    case Mode::Deterministic: return "deterministic";
    case Mode::Global: return "global";
  }
  return "?";
}

const char* to_string(LocalSolver solver) {
  switch (solver) {
    case LocalSolver::InteriorPoint: return "interior-point";
    case LocalSolver::Ipopt: return "ipopt";
  }
  return "?";
}

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Optimal: return "optimal";
    case SolveStatus::Feasible: return "feasible";
    case SolveStatus::Infeasible: return "infeasible";
    case SolveStatus::Unknown: return "unknown";
  }
  return "?";
}

double objective_value(const AllocationProblem& p, const Allocation& a) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.robots; ++i)
    for (std::size_t k = 0; k < a.columns; ++k) s += a.at(i, k) * p.v(i, k);
  return s;
}

ExactCheck check_allocation_exact(const AllocationProblem& p, const Allocation& a) {
  if (auto e = validate(p)) throw std::invalid_argument(*e);  // the filter relies on it
  detail::LazyExactProblem exact(p);
  return check_exact(p, exact, a);
}

InfeasibilityReport single_task_reachability(const AllocationProblem& p) {
  if (auto e = validate(p)) throw std::invalid_argument(*e);
  detail::LazyExactProblem exact(p);
  return reachability(p, exact);
}

namespace detail {

std::optional<Allocation> round_and_repair(const AllocationProblem& p, const std::vector<double>& x) {
  LazyExactProblem exact(p);
  return round_and_repair(p, exact, x);
}

std::optional<Allocation> round_and_repair(const AllocationProblem& p, LazyExactProblem& exact,
                                           const std::vector<double>& x) {
  const std::size_t n = p.num_robots(), k_count = p.num_tasks(), cols = k_count + 1;
  if (x.size() != n * cols) return std::nullopt;
  Allocation a{n, cols, std::vector<double>(n * cols, 0.0)};
  for (std::size_t i = 0; i < n; ++i) {
    double sum = 0.0;  // exact: multiples of 2^-40 below 2^12
    for (std::size_t k = 0; k < k_count; ++k) {
      double v = std::isfinite(x[i * cols + k]) ? std::clamp(x[i * cols + k], 0.0, 1.0) : 0.0;
      if (v < 1e-9) v = 0.0;  // interior-point residue at a bound; the exact repair below covers the loss
      a.at(i, k) = std::round(v * kGrid) / kGrid;
      sum += a.at(i, k);
    }
    while (sum > 1.0) {  // take the excess from the largest entries
      std::size_t big = 0;
      for (std::size_t k = 1; k < k_count; ++k)
        if (a.at(i, k) > a.at(i, big)) big = k;
      const double cut = std::min(a.at(i, big), sum - 1.0);
      a.at(i, big) -= cut;
      sum -= cut;
    }
    a.at(i, k_count) = 1.0 - sum;
  }
  std::vector<double> float_column(n);
  std::vector<Q> column(n);
  // (4) for task k at the current point: the O(N) interval filter, and exact rationals only when it
  // cannot decide (at N = 10,000 one exact product costs milliseconds, the filter microseconds).
  const auto satisfied = [&](std::size_t k) {
    for (std::size_t i = 0; i < n; ++i) float_column[i] = a.at(i, k);
    const auto sign = filter_task_margin(p, k, float_column).sign;
    if (sign != MarginFilter::Sign::Unknown) return sign == MarginFilter::Sign::NonNegative;
    for (std::size_t i = 0; i < n; ++i) column[i] = Q(a.at(i, k));
    return exact_task_margin(exact.get().l[k], column, exact.get().threshold[k]) >= 0;
  };
  for (std::size_t k = 0; k < k_count; ++k) {
    double step = 16.0 / kGrid;
    for (int attempt = 0; !satisfied(k); ++attempt) {
      if (attempt >= 80) return std::nullopt;
      std::size_t best = n;
      for (std::size_t i = 0; i < n; ++i)
        if (a.at(i, k_count) > 0 && p.l(i, k) > 0 && (best == n || p.l(i, k) > p.l(best, k))) best = i;
      if (best == n) return std::nullopt;  // no virtual mass left to move; give up rather than break another task
      const double delta = std::min(step, a.at(best, k_count));
      a.at(best, k) += delta;
      a.at(best, k_count) -= delta;
      step *= 2.0;
    }
  }
  return a;
}

}  // namespace detail

namespace {

/// The state of one solve_allocation call, shared by the three modes.
struct Solve {
  Solve(const AllocationProblem& problem, const SolveOptions& o) : p(problem), options(o), exact(problem) {}
  const AllocationProblem& p;
  const SolveOptions& options;
  detail::LazyExactProblem exact;  // parsed once per solve, and only if a filter is inconclusive
  Clock::time_point t0 = Clock::now();
  AllocationResult r;

  [[nodiscard]] double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
  [[nodiscard]] double remaining(double at_least) const { return std::max(at_least, options.time_limit - elapsed()); }
  [[nodiscard]] std::size_t cols() const { return p.num_tasks() + 1; }
  /// Above starts.max_start_variables the expensive starts and the Ipopt fallback are skipped.
  [[nodiscard]] bool big() const { return p.num_robots() * cols() > options.starts.max_start_variables; }

  AllocationResult finish() {
    if (r.status == SolveStatus::Optimal || r.status == SolveStatus::Feasible) {
      fill_report(p, exact, r);
      if (r.upper_bound) r.gap = std::max(0.0, (*r.upper_bound - r.objective) / std::max(1.0, std::fabs(*r.upper_bound)));
    }
    r.solve_seconds = elapsed();
    return r;
  }
  void set_jointly_infeasible() {
    r.status = SolveStatus::Infeasible;
    r.infeasibility.jointly_infeasible = true;
    r.message = "Assumption 2 fails: every task is reachable alone but not all together "
                "(the branch-and-bound relaxation is infeasible everywhere)";
  }
};

// ---- Deterministic: the 0–1 program by Cbc, checked exactly ---------------------------------------
struct ZeroOne {
  enum class Kind { Proven, Incumbent, Infeasible, NoPoint, ExactCheckFailed } kind = Kind::NoPoint;
  std::optional<Allocation> allocation;  ///< exactly feasible 0–1 allocation (Proven / Incumbent)
  double bound = 0.0;                    ///< Cbc's bound on the 0–1 optimum
  int tightenings = 0;                   ///< rounds of threshold tightening after failed exact checks
};

ZeroOne zero_one(Solve& s, double time_limit) {
  const auto& p = s.p;
  const std::size_t n = p.num_robots(), cols = s.cols();
  const auto t_start = Clock::now();
  std::vector<double> b(p.num_tasks());
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double t = p.tasks[k].threshold.value;
    b[k] = t > 0 ? -std::log1p(-t) * (1 + 1e-12) + s.options.safety_margin : 0.0;
  }
  ZeroOne z;
  for (int round = 0; round < 8; ++round) {
    const double spent = std::chrono::duration<double>(Clock::now() - t_start).count();
    auto m = detail::cbc_solve(p, b, std::max(0.01, time_limit - spent));
    s.r.nodes += m.nodes;
    if (m.status == detail::MilpOutcome::Status::Infeasible) {
      z.kind = ZeroOne::Kind::Infeasible;
      return z;
    }
    if (m.x.empty()) return z;  // NoPoint
    Allocation a = from_x(p, m.x);
    for (std::size_t i = 0; i < n; ++i) {  // exactly one 1 per row
      std::size_t one = cols - 1;
      for (std::size_t k = 0; k < cols; ++k)
        if (a.at(i, k) == 1.0) one = k;
      for (std::size_t k = 0; k < cols; ++k) a.at(i, k) = k == one ? 1.0 : 0.0;
    }
    const auto check = check_exact(p, s.exact, a);
    if (check.rows_ok && check.constraints_ok) {
      z.kind = m.status == detail::MilpOutcome::Status::Optimal ? ZeroOne::Kind::Proven : ZeroOne::Kind::Incumbent;
      z.bound = std::max(m.bound, objective_value(p, a));
      z.allocation = std::move(a);
      z.tightenings = round;
      return z;
    }
    // Float model said feasible, exact arithmetic says not: tighten the violated rows and resolve.
    for (std::size_t k = 0; k < b.size(); ++k)
      if (check.margin[k] < 0) b[k] += std::pow(10.0, round - 9) * std::max(1.0, b[k]);
  }
  z.kind = ZeroOne::Kind::ExactCheckFailed;
  return z;
}

AllocationResult solve_deterministic(Solve& s) {
  auto& r = s.r;
  const ZeroOne z = zero_one(s, s.remaining(0.01));
  switch (z.kind) {
    case ZeroOne::Kind::Infeasible:
      r.status = SolveStatus::Infeasible;
      r.infeasibility.jointly_infeasible = true;
      r.message = "Cbc proved the 0-1 program infeasible: no deterministic assignment meets every threshold";
      break;
    case ZeroOne::Kind::NoPoint:
      r.status = SolveStatus::Unknown;
      r.message = "Cbc found no assignment within the time limit";
      break;
    case ZeroOne::Kind::ExactCheckFailed:
      r.status = SolveStatus::Unknown;
      r.message = "Cbc's assignments kept failing the exact check after tightening";
      break;
    case ZeroOne::Kind::Proven:
    case ZeroOne::Kind::Incumbent: {
      const bool proven = z.kind == ZeroOne::Kind::Proven;
      r.allocation = *z.allocation;
      r.status = proven ? SolveStatus::Optimal : SolveStatus::Feasible;
      r.upper_bound = z.bound;
      r.message = std::string("Cbc ") + (proven ? "proved optimality" : "stopped at the time limit") +
                  " of the 0-1 program (log-domain thresholds within 1e-9)" +
                  (z.tightenings > 0 ? "; thresholds tightened " + std::to_string(z.tightenings) + "x after exact checks" : "");
      break;
    }
  }
  return s.finish();
}

// ---- Stochastic: several starts, each polished by the local solver ---------------------------------

/// One local solve: the own interior-point method (μ₀ = mu_init), or Ipopt (also when the former fails).
/// Ipopt backs up the own method only for the uniform and warm starts (`fallback`): a failed polish of another
/// start costs an Ipopt run (tens of ms to seconds) for a point the other starts usually beat. Never after
/// the time limit, nor above starts.max_start_variables: there one factorization of Ipopt's KKT matrix
/// (MUMPS) takes minutes, and Ipopt checks its own time limit only between iterations.
detail::LocalOutcome local_solve(const Solve& s, const std::vector<double>& rhs, const std::vector<double>* start,
                                 double mu_init, bool fallback) {
  const auto& o = s.options;
  if (o.local_solver == LocalSolver::InteriorPoint) {
    detail::InteriorPointOptions io;
    io.max_iterations = o.max_iterations;
    io.mu_init = mu_init;
    io.deadline = s.t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.time_limit));
    auto own = detail::interior_point_solve(s.p, rhs, start, io);
    if (own.converged || !fallback || own.out_of_time || s.big()) {
      own.status = "interior point, " + own.status;
      return own;
    }
    auto fallback = detail::ipopt_solve(s.p, rhs, start, nullptr, nullptr, o.max_iterations, s.remaining(0.01));
    fallback.status = "Ipopt after the interior-point method stopped (" + own.status + "), " + fallback.status;
    return fallback;
  }
  auto ipopt = detail::ipopt_solve(s.p, rhs, start, nullptr, nullptr, o.max_iterations, s.remaining(0.01));
  ipopt.status = "Ipopt, " + ipopt.status;
  return ipopt;
}

/// Greedy fill: everyone on the virtual task; then, task by task (hardest first), robots move onto it
/// in order of −log(1 − L) per unit of value lost, the last one only as far as (4) needs. A float point
/// (the repair and the polish make it exact and better); nullopt when it runs out of robots.
std::optional<std::vector<double>> greedy_fill(const AllocationProblem& p) {
  const std::size_t n = p.num_robots(), k_count = p.num_tasks(), cols = k_count + 1;
  std::vector<double> x(n * cols, 0.0);
  for (std::size_t i = 0; i < n; ++i) x[i * cols + k_count] = 1.0;
  std::vector<double> need(k_count);
  std::vector<std::size_t> order(k_count);
  for (std::size_t k = 0; k < k_count; ++k) {
    const double t = p.tasks[k].threshold.value;
    need[k] = t > 0 ? -std::log1p(-t) * (1 + 1e-9) : 0.0;
    order[k] = k;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return need[a] > need[b]; });
  std::vector<std::size_t> robots(n);
  for (std::size_t k : order) {
    if (!(need[k] > 0)) continue;
    const auto weight = [&](std::size_t i) { return p.l(i, k) >= 1 ? 50.0 : -std::log1p(-p.l(i, k)); };
    const auto loss = [&](std::size_t i) { return std::max(1e-9, p.v(i, k_count) - p.v(i, k)); };
    for (std::size_t i = 0; i < n; ++i) robots[i] = i;
    std::stable_sort(robots.begin(), robots.end(),
                     [&](std::size_t a, std::size_t b) { return weight(a) / loss(a) > weight(b) / loss(b); });
    double missing = need[k];
    for (std::size_t i : robots) {
      if (missing <= 0) break;
      const double free = x[i * cols + k_count], l = p.l(i, k);
      if (!(free > 0) || !(l > 0)) continue;
      // The share t of robot i that gives −log(1 − t·L) = missing, capped by its free mass.
      const double t = std::min(free, l >= 1 ? free : -std::expm1(-missing) / l);
      x[i * cols + k] += t;
      x[i * cols + k_count] -= t;
      missing -= l * t >= 1 ? missing : -std::log1p(-t * l);
    }
    if (missing > 1e-12) return std::nullopt;
  }
  return x;
}

struct Candidate {
  StartKind kind;
  Allocation point;  ///< exactly feasible
  double objective;
  std::string how;
};

/// Offers a float point (rounded, repaired, checked exactly) as a candidate.
void offer(Solve& s, std::vector<Candidate>& candidates, StartKind kind, const std::vector<double>& x, std::string how) {
  if (x.size() != s.p.num_robots() * s.cols()) return;
  auto point = detail::round_and_repair(s.p, s.exact, x);
  if (!point) return;
  const double objective = objective_value(s.p, *point);
  candidates.push_back({kind, std::move(*point), objective, std::move(how)});
}

void polish(Solve& s, std::vector<Candidate>& candidates, StartKind kind, const std::vector<double>* start,
            double mu_init, double margin) {
  auto local = local_solve(s, log_rhs(s.p, margin), start, mu_init, kind == StartKind::Uniform || kind == StartKind::UniformCentral || kind == StartKind::Warm);
  offer(s, candidates, kind, local.x,
        local.status + " (" + std::to_string(local.iterations) + " iterations" + (local.converged ? "" : ", not converged") + ")");
}

AllocationResult solve_stochastic(Solve& s) {
  const auto& p = s.p;
  const auto& o = s.options;
  auto& r = s.r;
  const std::size_t vars = p.num_robots() * s.cols();
  const std::vector<double>* warm = o.warm_start && o.warm_start->p.size() == vars ? &o.warm_start->p : nullptr;
  const bool own = o.local_solver == LocalSolver::InteriorPoint;
  std::vector<Candidate> candidates;

  // The cheap starts. Ipopt: the warm start when given, else the uniform point. The own solver is
  // cheap enough for a multistart: the warm start and the uniform point with two initial barrier
  // parameters (they follow different central paths into different local optima). If no start's
  // point can be repaired, all are retried with a larger safety margin.
  // Each start's candidates are timed and recorded (AllocationResult::starts).
  const auto timed = [&](StartKind kind, const auto& run) {
    if (!candidates.empty() && s.elapsed() >= o.time_limit) return;  // out of time: keep the points found
    const auto t = Clock::now();
    const std::size_t before = candidates.size();
    run();
    AllocationResult::StartRecord record{kind, std::nullopt, std::chrono::duration<double>(Clock::now() - t).count()};
    for (std::size_t c = before; c < candidates.size(); ++c)
      if (!record.objective || candidates[c].objective > *record.objective) record.objective = candidates[c].objective;
    r.starts.push_back(record);
  };
  for (double margin : {o.safety_margin, 1e3 * o.safety_margin + 1e-9}) {
    if (warm != nullptr) timed(StartKind::Warm, [&] {
      polish(s, candidates, StartKind::Warm, warm, 0.1, margin);
      // With starts.warm_itself a warm start never returns below its own (repaired, feasible) point.
      if (o.starts.warm_itself) offer(s, candidates, StartKind::Warm, *warm, "the warm start itself");
    });
    if (own || warm == nullptr) timed(StartKind::Uniform, [&] { polish(s, candidates, StartKind::Uniform, nullptr, 0.1, margin); });
    if (own) timed(StartKind::UniformCentral, [&] { polish(s, candidates, StartKind::UniformCentral, nullptr, 1.0, margin); });
    if (o.starts.greedy) timed(StartKind::Greedy, [&] {
      if (const auto g = greedy_fill(p)) polish(s, candidates, StartKind::Greedy, &*g, 0.1, margin);
    });
    if (!candidates.empty()) break;
  }
  const bool expensive_ok = !s.big() && (warm == nullptr || o.starts.with_warm_start);
  // A few nodes of the global mode: the root relaxation's bound, and local solves from LP points.
  if (o.starts.relaxation_nodes > 0 && expensive_ok) {
    bool infeasible = false;
    timed(StartKind::Relaxation, [&] {
      detail::GlobalOptions go;
      go.node_limit = o.starts.relaxation_nodes;
      go.time_limit = s.remaining(0.05);
      const auto g = detail::global_solve(p, nullptr, go);
      r.nodes += g.nodes;
      infeasible = g.infeasible;
      if (std::isfinite(g.upper_bound) && !g.infeasible) r.upper_bound = g.upper_bound;
      if (g.incumbent)
        candidates.push_back({StartKind::Relaxation, *g.incumbent, objective_value(p, *g.incumbent),
                              "local solves from " + std::to_string(g.nodes) + " relaxation point(s)"});
    });
    if (infeasible) {
      s.set_jointly_infeasible();
      return s.finish();
    }
  }
  // The deterministic 0–1 optimum (every 0–1 allocation is a stochastic one), itself and polished.
  if (o.starts.zero_one && expensive_ok) timed(StartKind::ZeroOne, [&] {
    const ZeroOne z = zero_one(s, std::min(o.starts.zero_one_time, s.remaining(0.01)));
    if (!z.allocation) return;
    r.zero_one_objective = objective_value(p, *z.allocation);
    r.zero_one_proven = z.kind == ZeroOne::Kind::Proven;
    candidates.push_back({StartKind::ZeroOne, *z.allocation, *r.zero_one_objective,
                          std::string("the 0-1 ") + (r.zero_one_proven ? "optimum" : "incumbent") + " of Cbc"});
    polish(s, candidates, StartKind::ZeroOne, &z.allocation->p, 0.1, o.safety_margin);
  });

  const Candidate* best = nullptr;
  for (const Candidate& c : candidates)
    if (best == nullptr || c.objective > best->objective) best = &c;
  if (best != nullptr) {
    r.status = SolveStatus::Feasible;
    r.allocation = best->point;
    r.start = best->kind;
    if (r.upper_bound) r.upper_bound = std::max(*r.upper_bound, best->objective);  // LP tolerance
    r.message = best->how + "; start " + to_string(best->kind) + ", best of " + std::to_string(candidates.size()) +
                " certified point(s), rounded and verified exactly";
    return s.finish();
  }
  // No start gave a point: branch and bound until a first one, then polish it.
  detail::GlobalOptions go;
  go.feasibility_only = true;
  go.time_limit = s.remaining(0.1);
  auto g = detail::global_solve(p, nullptr, go);
  r.nodes += g.nodes;
  if (g.infeasible) {
    s.set_jointly_infeasible();
    return s.finish();
  }
  if (!g.incumbent) {
    r.status = SolveStatus::Unknown;
    r.message = "no feasible point found within the limits; infeasibility not proven";
    return s.finish();
  }
  candidates.push_back({StartKind::BranchAndBound, *g.incumbent, objective_value(p, *g.incumbent), ""});
  polish(s, candidates, StartKind::BranchAndBound, &g.incumbent->p, 0.1, o.safety_margin);
  best = &candidates.front();
  for (const Candidate& c : candidates)
    if (c.objective > best->objective) best = &c;
  r.status = SolveStatus::Feasible;
  r.allocation = best->point;
  r.start = StartKind::BranchAndBound;
  r.message = "the local solver found no feasible point; branch and bound did, then it was polished";
  return s.finish();
}

// ---- Global: spatial branch and bound from the stochastic answer -----------------------------------
AllocationResult solve_global(Solve& s) {
  auto& r = s.r;
  const auto& o = s.options;
  // Incumbent: the stochastic pipeline with every start.
  SolveOptions local_options = o;
  local_options.mode = Mode::Stochastic;
  local_options.starts = multistart();
  local_options.time_limit = std::max(0.05, 0.5 * o.time_limit);
  const AllocationResult local = solve_allocation(s.p, local_options);
  r.nodes += local.nodes;
  if (local.status == SolveStatus::Infeasible) {
    r.status = SolveStatus::Infeasible;
    r.infeasibility = local.infeasibility;
    r.message = local.message;
    return s.finish();
  }
  std::optional<Allocation> start;
  if (local.status == SolveStatus::Feasible) {
    start = local.allocation;
    r.start = local.start;
    r.zero_one_objective = local.zero_one_objective;
    r.zero_one_proven = local.zero_one_proven;
  }
  detail::GlobalOptions go;
  go.gap = o.gap;
  go.time_limit = s.remaining(0.01);
  go.progress = o.progress;
  auto g = detail::global_solve(s.p, start ? &*start : nullptr, go);
  r.nodes += g.nodes;
  if (g.infeasible) {
    s.set_jointly_infeasible();
    return s.finish();
  }
  if (!g.incumbent) {
    r.status = SolveStatus::Unknown;
    r.message = "no feasible point found within the time limit";
    if (std::isfinite(g.upper_bound)) r.upper_bound = g.upper_bound;
    return s.finish();
  }
  r.allocation = *g.incumbent;
  r.upper_bound = g.upper_bound;
  r.status = g.finished ? SolveStatus::Optimal : SolveStatus::Feasible;
  r.message = std::string("spatial branch and bound, ") + std::to_string(g.nodes) + " nodes, " +
              std::to_string(g.tightened) + " bounds tightened, " + (g.finished ? "gap reached" : "stopped at the time limit");
  if (!std::isfinite(g.upper_bound)) r.upper_bound.reset();
  return s.finish();
}

}  // namespace

const char* to_string(StartKind start) {
  switch (start) {
    case StartKind::Uniform: return "uniform";
    case StartKind::UniformCentral: return "uniform-central";
    case StartKind::Warm: return "warm";
    case StartKind::Greedy: return "greedy";
    case StartKind::Relaxation: return "relaxation";
    case StartKind::ZeroOne: return "zero-one";
    case StartKind::BranchAndBound: return "branch-and-bound";
  }
  return "?";
}

AllocationResult solve_allocation(const AllocationProblem& p, const SolveOptions& options) {
  if (auto e = validate(p)) throw std::invalid_argument(*e);
  Solve s(p, options);
  s.r.mode = options.mode;
  s.r.infeasibility = reachability(p, s.exact);
  if (!s.r.infeasibility.unreachable.empty()) {
    s.r.status = SolveStatus::Infeasible;
    s.r.message = "Assumption 2 fails: " + std::to_string(s.r.infeasibility.unreachable.size()) +
                  " task(s) cannot reach their threshold even with every robot assigned";
    return s.finish();
  }
  switch (options.mode) {
    case Mode::Stochastic: return solve_stochastic(s);
    case Mode::Deterministic: return solve_deterministic(s);
    case Mode::Global: return solve_global(s);
  }
  return s.finish();
}

}  // namespace twtlkit::alloc
