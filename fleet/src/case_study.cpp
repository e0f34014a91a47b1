// The paper's Case 1 and Case 2 (§5) over run_simulation.
#include "twtlkit/fleet/case_study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>

#include <fmt/format.h>

#include "twtlkit/verify/probability_text.hpp"

namespace twtlkit::fleet {
namespace {

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sample_std(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double process_cpu_seconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The options of job j (bound kind j / iterations, iteration j % iterations) of a Case 1 run.
SimulationOptions job_options(const CaseOneOptions& options, std::size_t j) {
  SimulationOptions so;
  so.episodes = options.episodes;
  so.bounds = options.bounds[j / options.iterations];
  so.agent = options.agent;
  so.seed = options.seed;
  // Both bound kinds of iteration m use the same streams (common random numbers), which makes
  // their comparison sharper without affecting either one's distribution.
  so.iteration = j % options.iterations;
  so.certificate_every = options.certificate_every;
  so.static_certificate = options.static_certificate;
  return so;
}

// Runs every (bound kind, iteration) job through `job` on a pool of `threads` threads (the calling
// thread is one of them); callbacks are serialized; the first exception stops the pool and is
// rethrown.
std::vector<SimulationResult> run_jobs(const CaseOneOptions& options, const CaseOneJob& job,
                                       unsigned threads) {
  const std::size_t n_jobs = options.bounds.size() * options.iterations;
  std::vector<SimulationResult> results(n_jobs);
  std::mutex callback_mutex;
  std::atomic<std::uint64_t> done{0};
  const std::uint64_t total = n_jobs * options.episodes;
  std::atomic<std::size_t> next_job{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<bool> stop{false};

  auto worker = [&] {
    for (;;) {
      const std::size_t j = next_job.fetch_add(1);
      if (j >= n_jobs || stop.load()) return;
      const SimulationOptions so = job_options(options, j);
      CertificateSink sink;
      if (options.on_certificate)
        sink = [&, kind = so.bounds, iteration = so.iteration](std::uint64_t e,
                                                              const AllocationDecision& d) {
          std::lock_guard lock(callback_mutex);
          options.on_certificate(kind, iteration, e, d);
        };
      EpisodeCallback cb;
      if (options.progress)
        cb = [&](std::uint64_t) {
          const std::uint64_t now = ++done;
          if (now % 20 == 0 || now == total) {
            std::lock_guard lock(callback_mutex);
            options.progress(now, total);
          }
        };
      try {
        results[j] = job(so, cb, sink);
        if (!results[j].stopped.empty()) {  // no later job: the fleet cannot go on
          std::lock_guard lock(failure_mutex);
          stop = true;
          return;
        }
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

// Totals of one run's allocation times, for the whole Case 1's means.
struct AllocationTotals {
  double wall = 0.0, cpu = 0.0;
};

// The summary of bound kind r over its iterations (results[r·M … r·M + M − 1]): rates and their
// spread, the reward curve, assignment shares per window, allocation times; the raw
// per-iteration rates and rewards go to `out`.
RunSummary summarize_run(const SimulationSetup& setup, const CaseOneOptions& options,
                         const std::vector<SimulationResult>& results, std::size_t r,
                         std::uint64_t window_length, CaseOneResult& out,
                         AllocationTotals& totals) {
  const std::size_t k_count = setup.task_names.size();
  const std::size_t n_robots = setup.robot_names.size();
  RunSummary run;
  run.bounds = options.bounds[r];
  run.window_length = window_length;
  run.reward_curve.assign(options.episodes, 0.0);
  const std::uint64_t n_windows =
      window_length == 0 ? 0 : (options.episodes + window_length - 1) / window_length;
  run.shares.assign(n_windows, std::vector<std::vector<double>>(
                                   n_robots, std::vector<double>(k_count + 2, 0.0)));
  std::vector<std::vector<double>> rates(k_count), early(k_count);
  std::vector<std::vector<double>> it_rates;
  std::vector<double> it_rewards;
  double alloc_sum = 0.0, alloc_cpu_sum = 0.0;
  std::vector<std::uint64_t> iterations_at(options.episodes,
                                           0);  // iterations that reached episode e
  for (std::uint64_t m = 0; m < options.iterations; ++m) {
    const SimulationResult& res = results[r * options.iterations + m];
    if (!res.failures.empty() || !res.restarts.empty() || !res.replans.empty())
      run.events.push_back({m, res.failures, res.restarts, res.replans});
    if (res.episodes.empty()) continue;  // not run (the Case stopped before), or stopped at once
    ++run.iterations_run;
    run.wall_seconds += res.wall_seconds;
    std::vector<double> sat(k_count, 0.0), sat_early(k_count, 0.0);
    double reward = 0.0;
    for (std::uint64_t e = 0; e < res.episodes.size(); ++e) {
      const EpisodeRecord& rec = res.episodes[e];
      for (std::size_t k = 0; k < k_count; ++k) {
        sat[k] += rec.satisfied[k];
        if (e < out.early_episodes) sat_early[k] += rec.satisfied[k];
      }
      reward += rec.reward;
      run.reward_curve[e] += rec.reward / static_cast<double>(options.iterations);
      ++iterations_at[e];
      alloc_sum += rec.allocation_seconds;
      alloc_cpu_sum += rec.allocation_cpu_seconds;
      run.fallbacks += rec.fell_back ? 1 : 0;
      run.replans += rec.replanned ? 1 : 0;
      auto& window = run.shares[e / window_length];
      for (std::size_t i = 0; i < n_robots; ++i) window[i][role_column(rec.assigned[i], k_count)] += 1.0;
    }
    const double ne = static_cast<double>(std::max<std::size_t>(res.episodes.size(), 1));
    std::vector<double> this_rates(k_count);
    for (std::size_t k = 0; k < k_count; ++k) {
      this_rates[k] = sat[k] / ne;
      rates[k].push_back(this_rates[k]);
      // Over the early episodes this iteration ran (all of them unless it stopped before).
      const std::uint64_t early_run = std::min<std::uint64_t>(out.early_episodes, res.episodes.size());
      early[k].push_back(early_run ? sat_early[k] / static_cast<double>(early_run) : 0.0);
    }
    it_rates.push_back(std::move(this_rates));
    it_rewards.push_back(reward / ne);
  }
  // A stopped Case: the mean over the iterations that reached episode e (exactly the plain mean
  // when every iteration ran, which leaves these numbers untouched).
  for (std::uint64_t e = 0; e < options.episodes; ++e)
    if (iterations_at[e] > 0 && iterations_at[e] != options.iterations)
      run.reward_curve[e] *=
          static_cast<double>(options.iterations) / static_cast<double>(iterations_at[e]);
  // Shares over the (episode, iteration) pairs that ran in each window; windows no iteration
  // reached are left out (a stopped Case), so are the episodes of the reward curve.
  std::uint64_t reached = 0;
  while (reached < options.episodes && iterations_at[reached] > 0) ++reached;
  run.reward_curve.resize(reached);
  run.shares.resize(window_length == 0 ? 0 : (reached + window_length - 1) / window_length);
  for (std::uint64_t w = 0; w < run.shares.size(); ++w) {
    std::uint64_t pairs = 0;
    for (std::uint64_t e = w * window_length; e < std::min(reached, (w + 1) * window_length); ++e)
      pairs += iterations_at[e];
    for (auto& robot : run.shares[w])
      for (double& x : robot) x /= static_cast<double>(std::max<std::uint64_t>(pairs, 1));
  }
  for (std::size_t k = 0; k < k_count; ++k) {
    TaskRate t;
    t.name = setup.task_names[k];
    t.threshold = setup.thresholds[k];
    t.rate_mean = mean(rates[k]);
    t.rate_std = sample_std(rates[k]);
    t.early_mean = mean(early[k]);
    t.early_std = sample_std(early[k]);
    t.min_rate = rates[k].empty() ? 0.0 : *std::min_element(rates[k].begin(), rates[k].end());
    run.tasks.push_back(t);
  }
  run.reward_per_episode_mean = mean(it_rewards);
  const double n_episodes = static_cast<double>(
      std::accumulate(iterations_at.begin(), iterations_at.end(), std::uint64_t{0}));
  run.allocation_seconds_mean = n_episodes > 0 ? alloc_sum / n_episodes : 0.0;
  run.allocation_cpu_seconds_mean = n_episodes > 0 ? alloc_cpu_sum / n_episodes : 0.0;
  totals.wall += alloc_sum;
  totals.cpu += alloc_cpu_sum;
  out.iteration_rates.push_back(std::move(it_rates));
  out.iteration_rewards.push_back(std::move(it_rewards));
  return run;
}

}  // namespace

CaseOneResult run_case_one(const SimulationSetup& setup, const CaseOneOptions& options,
                           const AllocationSolver& solver, const Replanner& replanner) {
  return run_case_one(setup, options,
                      [&](const SimulationOptions& so, const EpisodeCallback& cb,
                          const CertificateSink& sink) {
                        return run_simulation(setup, so, solver, replanner, cb, sink);
                      });
}

CaseOneResult run_case_one(const SimulationSetup& setup, const CaseOneOptions& options,
                           const CaseOneJob& job) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = process_cpu_seconds();
  const std::size_t n_jobs = options.bounds.size() * options.iterations;
  const unsigned threads = std::max(
      1u, std::min<unsigned>(options.threads,
                             static_cast<unsigned>(std::max<std::size_t>(n_jobs, 1))));
  const std::vector<SimulationResult> results =
      run_jobs(options, job, threads);

  CaseOneResult out;
  out.task_names = setup.task_names;
  out.robot_names = setup.robot_names;
  out.episodes = options.episodes;
  out.iterations = options.iterations;
  out.early_episodes = std::min(options.early_episodes, options.episodes);
  out.threads = threads;
  out.setup_seconds = setup.setup_seconds;
  const std::uint64_t windows = std::max<std::uint64_t>(
      1, std::min(options.share_windows, std::max<std::uint64_t>(options.episodes, 1)));
  const std::uint64_t window_length = (options.episodes + windows - 1) / std::max<std::uint64_t>(windows, 1);
  AllocationTotals totals;
  for (std::size_t j = 0; j < results.size() && out.stopped.empty(); ++j)
    if (!results[j].stopped.empty())
      out.stopped = fmt::format("{} bounds, iteration {}, {}",
                                bound_kind_name(options.bounds[j / options.iterations]),
                                j % options.iterations, results[j].stopped);
  for (std::size_t r = 0; r < options.bounds.size(); ++r)
    out.runs.push_back(summarize_run(setup, options, results, r, window_length, out, totals));
  const std::uint64_t alloc_count = options.bounds.size() * options.iterations * options.episodes;
  out.allocation_seconds_total = totals.wall;
  out.allocation_cpu_seconds_total = totals.cpu;
  out.cpu_seconds = process_cpu_seconds() - cpu0;
  out.allocation_seconds_mean = alloc_count ? totals.wall / static_cast<double>(alloc_count) : 0.0;
  out.wall_seconds = seconds_since(t0);
  return out;
}

std::vector<CaseTwoPoint> run_case_two(const mdp::Scenario& scenario, const CaseTwoOptions& options,
                                       const AllocationSolver& solver) {
  std::vector<CaseTwoPoint> points;
  std::uint64_t total = options.factors.size() * options.episodes, done = 0;
  for (std::size_t factor : options.factors) {
    const SimulationSetup setup = build_setup(duplicate_robots(scenario, factor));
    SimulationOptions so;
    so.episodes = options.episodes;
    so.bounds = BoundKind::Adaptive;
    so.agent = options.agent;
    so.seed = options.seed;
    EpisodeCallback cb;
    if (options.progress)
      cb = [&](std::uint64_t d) {
        if (d % 20 == 0 || d == options.episodes) options.progress(done + d, total);
      };
    const SimulationResult res = run_simulation(setup, so, solver, {}, cb);
    done += options.episodes;
    CaseTwoPoint p;
    p.factor = factor;
    p.robots = setup.robot_names.size();
    std::vector<double> times, cpu;
    for (const EpisodeRecord& rec : res.episodes) {
      times.push_back(rec.allocation_seconds);
      cpu.push_back(rec.allocation_cpu_seconds);
      p.fallbacks += rec.fell_back ? 1 : 0;
    }
    p.allocation_seconds_mean = mean(times);
    p.allocation_cpu_seconds_mean = mean(cpu);
    if (!times.empty()) {
      std::sort(times.begin(), times.end());
      p.allocation_seconds_median = times[times.size() / 2];
      p.allocation_seconds_max = times.back();
    }
    p.wall_seconds = res.wall_seconds;
    points.push_back(p);
  }
  return points;
}

namespace {

// A success rate at full precision (issue 13 §5: six decimals printed a rate of 1 − 10⁻⁷ as 1),
// rounded down like every printed probability (verify/probability_text.hpp); `significant` 17
// in CSV, 15 in the summary text.
std::string rate_text(double rate, int significant) {
  return std::isfinite(rate) ? verify::probability_text(rate, verify::Rounding::Down, significant) : "nan";
}

}  // namespace

std::string rates_csv(const CaseOneResult& result) {
  std::string out = "task,threshold,bounds,rate_mean,rate_std,early_mean,early_std,min_rate\n";
  for (const RunSummary& run : result.runs)
    for (const TaskRate& t : run.tasks)
      out += fmt::format("{},{},{},{},{},{},{},{}\n", t.name, t.threshold, bound_kind_name(run.bounds),
                         rate_text(t.rate_mean, 17), t.rate_std, rate_text(t.early_mean, 17), t.early_std,
                         rate_text(t.min_rate, 17));
  return out;
}

std::string rewards_csv(const CaseOneResult& result) {
  std::string out = "episode";
  for (const RunSummary& run : result.runs) out += fmt::format(",{}_reward", bound_kind_name(run.bounds));
  out += "\n";
  for (std::uint64_t e = 0; e < result.episodes; ++e) {
    out += std::to_string(e);
    for (const RunSummary& run : result.runs)  // empty: an episode this run never reached
      out += e < run.reward_curve.size() ? fmt::format(",{:.6f}", run.reward_curve[e]) : ",";
    out += "\n";
  }
  return out;
}

std::string shares_csv(const CaseOneResult& result) {
  std::string out = "bounds,window_start,window_end,robot,task,share\n";
  const std::size_t k_count = result.task_names.size();
  for (const RunSummary& run : result.runs)
    for (std::size_t w = 0; w < run.shares.size(); ++w) {
      const std::uint64_t a = w * run.window_length;
      const std::uint64_t b = std::min<std::uint64_t>(a + run.window_length, result.episodes);
      for (std::size_t i = 0; i < run.shares[w].size(); ++i)
        for (std::size_t k = 0; k < run.shares[w][i].size(); ++k) {
          const std::string task = k < k_count ? result.task_names[k]
                                   : k == k_count ? std::string("unassigned")
                                                  : std::string("failed");
          out += fmt::format("{},{},{},{},{},{:.6f}\n", bound_kind_name(run.bounds), a, b,
                             result.robot_names[i], task, run.shares[w][i][k]);
        }
    }
  return out;
}

std::string case_two_csv(const std::vector<CaseTwoPoint>& points) {
  std::string out =
      "factor,robots,allocation_seconds_mean,allocation_cpu_seconds_mean,allocation_seconds_median,"
      "allocation_seconds_max,fallbacks,wall_seconds\n";
  for (const CaseTwoPoint& p : points)
    out += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.3f}\n", p.factor, p.robots,
                       p.allocation_seconds_mean, p.allocation_cpu_seconds_mean,
                       p.allocation_seconds_median,
                       p.allocation_seconds_max, p.fallbacks, p.wall_seconds);
  return out;
}

std::string run_events_text(const CaseOneResult& result) {
  std::string out;
  auto robot = [&](RobotId i) {
    return i.index() < result.robot_names.size() ? result.robot_names[i.index()]
                                                 : std::to_string(i.value());
  };
  for (const RunSummary& run : result.runs)
    for (const IterationEvents& ev : run.events) {
      out += fmt::format("\n{} bounds, iteration {}:\n", bound_kind_name(run.bounds), ev.iteration);
      for (const FailureRecord& f : ev.failures)
        out += fmt::format("  failure: robot {} from episode {}: {}\n", robot(f.robot), f.episode,
                           f.cause);
      for (const RestartRecord& r : ev.restarts)
        out += fmt::format("  restart: robot {} back from episode {}: {}\n", robot(r.robot),
                           r.episode, r.detail);
      for (const ReplanRecord& p : ev.replans) {
        std::string failed, affected, residual;
        for (RobotId i : p.failed) failed += (failed.empty() ? "" : ", ") + robot(i);
        for (TaskId k : p.affected)
          affected += (affected.empty() ? "" : ", ") + result.task_names.at(k.index());
        for (std::size_t k = 0; k < p.residual_thresholds.size(); ++k)
          residual += fmt::format("{}{}={}", k ? ", " : "", result.task_names.at(k),
                                  p.residual_thresholds[k]);
        out += fmt::format(
            "  re-plan of episode {} (failed: {}): affected tasks [{}], residual thresholds [{}], "
            "{}{}\n",
            p.episode, failed, affected, residual, p.feasible ? "feasible" : "infeasible",
            p.executed ? ", executed"
                       : ", not executed (every live robot had already run the episode)");
      }
    }
  if (!result.ignored_messages.empty()) {
    out += "\nmessages ignored or rejected:";
    for (const auto& [reason, count] : result.ignored_messages)
      out += fmt::format(" {} {};", reason, count);
    out.back() = '\n';
  }
  if (!result.stopped.empty()) out += "\nSTOPPED: " + result.stopped + "\n";
  return out;
}

std::string case_one_summary(const CaseOneResult& result) {
  std::string out = fmt::format("Case 1: {} episodes x {} iterations, {} robots, {} tasks\n",
                                result.episodes, result.iterations, result.robot_names.size(),
                                result.task_names.size());
  for (const RunSummary& run : result.runs) {
    out += fmt::format("\n{} lower bounds: reward per episode {:.3f} (mean over iterations); "
                       "allocation {:.3f} ms/episode wall, {:.3f} ms CPU; {} fallbacks to static\n",
                       bound_kind_name(run.bounds), run.reward_per_episode_mean,
                       run.allocation_seconds_mean * 1e3, run.allocation_cpu_seconds_mean * 1e3,
                       run.fallbacks);
    for (const TaskRate& t : run.tasks) {
      // A rate below P_k is expected now and then (the allocation makes (4) tight); say by how many
      // standard errors of the pooled rate (n = episodes × iterations Bernoulli trials at P_k).
      std::string below;
      if (t.rate_mean < t.threshold) {
        const double n = static_cast<double>(result.episodes * result.iterations);
        const double se = std::sqrt(t.threshold * (1.0 - t.threshold) / std::max(1.0, n));
        const double z = se > 0 ? (t.threshold - t.rate_mean) / se : 0.0;
        below = fmt::format("  below P_k by {:.1f} s.e.{}", z,
                            z > 3.0 ? " (SIGNIFICANT)" : " (within sampling noise)");
      }
      out += fmt::format("  {:<8} P_k={}  rate {} ± {:.4f} (min {}){}  first {}: {} ± {:.4f}\n", t.name,
                         t.threshold, rate_text(t.rate_mean, 15), t.rate_std, rate_text(t.min_rate, 15), below,
                         result.early_episodes, rate_text(t.early_mean, 15), t.early_std);
    }
    if (!run.shares.empty()) {
      const auto& first = run.shares.front();
      const auto& last = run.shares.back();
      out += "  share of episodes on a TWTL task (first window -> last window):\n";
      const std::size_t k_count = result.task_names.size();
      for (std::size_t i = 0; i < result.robot_names.size(); ++i) {
        double f = 0, l = 0;
        for (std::size_t k = 0; k < k_count; ++k) f += first[i][k], l += last[i][k];
        out += fmt::format("    {:<10} {:.2f} -> {:.2f}\n", result.robot_names[i], f, l);
      }
    }
  }
  out += run_events_text(result);
  out += fmt::format(
      "\nwall {:.2f} s on {} thread(s), CPU {:.2f} s; allocation CPU {:.2f} s ({:.0f} % of CPU), "
      "allocation wall {:.2f} s summed over threads ({:.3f} ms mean per episode)\n",
      result.wall_seconds, result.threads, result.cpu_seconds, result.allocation_cpu_seconds_total,
      result.cpu_seconds > 0 ? 100.0 * result.allocation_cpu_seconds_total / result.cpu_seconds : 0.0,
      result.allocation_seconds_total, result.allocation_seconds_mean * 1e3);
  return out;
}

}  // namespace twtlkit::fleet
