#pragma once
// Deterministic instance generators for tests, benchmarks and examples (seeded; same seed, same
// instance on every platform: a SplitMix64 stream, no std::distribution).
//
// case2_instance: paper §5 Case 2 — the 8 robots of Table 1 duplicated `copies` times (N = 8·copies),
// K = 4 tasks with thresholds 0.9 0.9 0.7 0.7 (Table 2). Values and lower bounds are synthetic but
// shaped by Table 1 (the paper does not list them):
//   lower bounds  drones (robots 1–4, ε_i = 0.2)      L ∈ [0.55, 0.80]
//                 mobile robots 5, 6 (ε_i = 0.3)      L ∈ [0.35, 0.60]
//                 mobile robots 7, 8 (ε_i = 0.25)     L ∈ [0.45, 0.70]
//   tasks 3, 4 (wider windows) get +0.05.
//   values        virtual task (own reward): drones 1, 2: 5·u, drones 3, 4: 1·u, mobiles: 1·u,
//                 u ∈ [0.8, 1.2]; TWTL tasks: 0.2·(own reward scale)·u' with u' ∈ [0, 1]
//                 (some reward is collected on the way).
// Every number is a decimal with at most 4 digits after the point (exact text kept).
// random_instance: N robots, K tasks, L ∈ [l_lo, l_hi], thresholds ∈ [t_lo, t_hi], V ∈ [0, 1], all
// 4-digit decimals.
// O(N·K).

#include <cstdint>

#include "twtlkit/alloc/problem.hpp"

namespace twtlkit::alloc {

[[nodiscard]] AllocationProblem case2_instance(std::size_t copies, std::uint64_t seed);

struct RandomInstanceOptions {
  std::size_t robots = 4;
  std::size_t tasks = 2;
  double l_lo = 0.3, l_hi = 0.9;
  double t_lo = 0.5, t_hi = 0.9;
  std::uint64_t seed = 1;
};
[[nodiscard]] AllocationProblem random_instance(const RandomInstanceOptions& options);

/// Returns a copy of `problem` whose thresholds are scaled so that the hardest task needs `fraction`
/// of its all-robots reachability 1 − Π(1 − L) (fraction close to 1: nearly infeasible). 4-digit
/// decimals, rounded down so the instance stays feasible task by task.
[[nodiscard]] AllocationProblem tighten_thresholds(const AllocationProblem& problem, double fraction);

}  // namespace twtlkit::alloc
