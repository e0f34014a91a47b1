#pragma once
// One run of the bi-level loop (paper Alg. 3 around Alg. 2) over a Transport (transport.hpp):
//   stats from every live robot → Coordinator::allocate (Alg. 3 lines 2–6) → one assignment per
//   robot → each robot samples its task and runs its episode (Alg. 2) → outcomes; a task counts as
//   satisfied when a robot assigned to it satisfied its formula (§2.3). Episodes with scripted
//   failures (Remark 3) split the robots' part into commit (sample) and run, re-planning the failed
//   robots' tasks among the uncommitted robots in between; that needs a transport that can commit.
// The same function runs `simulate` (InProcessTransport) and `coordinator` (DDS): the transport is
// the only difference, so both give the same numbers for the same setup, options and seed.
// Complexity per episode: O(N·K) for the messages plus one solve plus the robots' episodes.

#include <string>

#include "twtlkit/fleet/simulation.hpp"
#include "twtlkit/fleet/transport.hpp"

namespace twtlkit::fleet {

/// The run parameters of one run of `setup` with `options` (what every robot needs to start it).
[[nodiscard]] RunParameters run_parameters(const fleet::SimulationSetup& setup,
                                           const fleet::SimulationOptions& options,
                                           std::string scenario_sha256 = {});

/// Runs one iteration over `transport`. When an allocation is infeasible with both bounds, or no
/// robot is left, the run stops there: SimulationResult::stopped says why, the episodes so far are
/// kept. Throws std::logic_error when the setup has scripted failures and the transport cannot
/// commit, and whatever the transport throws (robots missing, …).
[[nodiscard]] fleet::SimulationResult run_loop(const fleet::SimulationSetup& setup,
                                               const fleet::SimulationOptions& options,
                                               const fleet::AllocationSolver& solver,
                                               Transport& transport,
                                               const fleet::Replanner& replanner = {},
                                               const fleet::EpisodeCallback& progress = {},
                                               const fleet::CertificateSink& certificates = {});

}  // namespace twtlkit::fleet
