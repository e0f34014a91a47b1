#pragma once
// Allocation certificates: a person-readable JSON record of an allocation and everything needed to
// re-check it without trusting the solver, and the exact auditor.
//
// Format (kind "allocation-certificate", format_version 1):
//   {"kind": "allocation-certificate", "format_version": 1, "generator": …, "meaning": …,
//    "instance": {"name": …, "file": …, "sha256": …},   the source of an `allocate` certificate
//    "scenario": {"file": …, "sha256": …},              instead, for the loop's episode certificates
//    "tasks": [{"name": …, "threshold": "0.9"}…], "robots": […],
//    "allocation": [["0.25", "0", "0.75"]…],            exact decimals or "p/q", N × (K+1)
//    "lower_bound": [["0.8123", …]…],                   exact, N × K
//    "provenance": [[prov…]…],                          N × K (optional; see instance_io.hpp; a
//                      static entry may add "robot", "task" (names in the bound certificate) and
//                      "initial" (the claim's initial state; default: the smallest claim)
//    "value": [[…]…],                                   exact, N × (K+1)
//    "objective": "…" (exact Σ P·V), "objective_decimal": x,
//    "task_probability": [x…], "task_margin_lower": [x…]  (for the reader; not trusted)
//    "solver": {"mode": …, "status": …, "upper_bound": x|null, "gap": x|null, "nodes": n,
//               "start": "uniform"|"uniform-central"|"warm"|"greedy"|"relaxation"|"zero-one"|
//                        "branch-and-bound" (stochastic/global, optional),
//               "zero_one_objective": x, "zero_one_proven": bool (optional), "solve_seconds": x,
//               "message": …}}
//
// audit_allocation_certificate reads the file into a value, then re-checks it with exact
// rationals (CGAL), using none of the solver code: (3d) entries ≥ 0, (3c) rows sum to exactly 1,
// L ∈ [0, 1], thresholds ∈ [0, 1), (4) per task with its exact margin, the stated objective
// equals Σ P·V exactly, objective ≤ the claimed upper bound; adaptive provenance: the stated L ≤
// the Wilson (eq. (9)) or Clopper–Pearson lower bound for those counts (verify/confidence.hpp,
// decided exactly); static provenance: the referenced bound certificate (path relative to the
// certificate) has the stated SHA-256, verifies (verify::audit_bound_certificate, its models
// re-derived from its scenario when at hand) and claims a bound ≥ L for that robot and task (and
// the named initial state); an episode certificate's bound certificate has its scenario.
// Then the chain of trust (paper (4) holds only for the P_k and L it is given): the instance (or
// scenario) the certificate names is looked up (verify/audit_sources.hpp); found with the recorded
// SHA-256 it is re-read with the project's reader and every input it states is compared exactly —
// an instance states names, thresholds, values, lower bounds and provenance; a scenario states
// task names, thresholds and robots. Found with another SHA-256, or differing, is a finding.
// What could not be bound (no source at hand, lower bounds without provenance, bound certificates
// whose models were not re-derived) is listed in `unbound`, and the verdict is then VALID-UNBOUND.
// AllocationAuditOptions::expected_thresholds states P_k independently: a certificate whose
// threshold is below it is invalid, one at or above it has that threshold bound.
// The solver's optimality/gap claims are reported, not verified. Cost: O(N·K) rational
// operations, reading the sources, plus the referenced bound audits (each once per call).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "twtlkit/alloc/problem.hpp"
#include "twtlkit/alloc/solve.hpp"
#include "twtlkit/logic/diagnostic.hpp"
#include "twtlkit/verify/audit_sources.hpp"

namespace twtlkit::alloc {

inline constexpr std::string_view kAllocationCertificateKind = "allocation-certificate";

/// The file an allocation certificate's inputs come from.
enum class CertificateSourceKind {
  Instance,  ///< an instance file (`twtlkit allocate`): written as "instance"
  Scenario,  ///< the scenario of the bi-level loop (episode certificates): written as "scenario"
};

struct CertificateContext {
  std::string file;    ///< as the user gave it; may be empty (no source recorded)
  std::string sha256;  ///< of the file's bytes; may be empty
  CertificateSourceKind kind = CertificateSourceKind::Instance;
};

/// Writes the certificate of `result` (which must carry an allocation) for `problem`.
/// Throws std::invalid_argument when result has no allocation.
[[nodiscard]] std::string write_allocation_certificate(const AllocationProblem& problem,
                                                       const AllocationResult& result,
                                                       const CertificateContext& context = {});

struct TaskAudit {
  std::string name;
  std::string threshold;      ///< exact text
  double margin = 0.0;        ///< exact margin rounded to nearest (display)
  double margin_lower = 0.0;  ///< the largest double ≤ the exact margin
  /// The exact margin 1 − Π(1 − P·L) − P_k (a finite decimal or "p/q"; print it with probability_text);
  /// empty when longer than verify::kMaxExactNumberChars (at N = 10,000 it has ~10⁵ digits).
  std::string margin_exact;
  bool holds = false;         ///< (4) holds exactly
};

struct AllocationAuditReport {
  bool valid = false;      ///< no claim and no link to a source failed (verdict VALID or VALID-UNBOUND)
  bool malformed = false;
  verify::Verdict verdict = verify::Verdict::Invalid;
  std::vector<std::string> findings;  ///< violated claims in check order (first = first violated)
  std::vector<std::string> unbound;   ///< inputs taken on trust (empty: every input was bound)
  std::vector<std::string> notes;     ///< what was checked, solver claims not verified
  logic::Diagnostics diagnostics;     ///< for malformed input
  std::vector<TaskAudit> tasks;
  std::size_t robots = 0;
  std::size_t adaptive_checked = 0, static_checked = 0;
};

/// An auditor's own statement of a task's threshold (`twtlkit audit --expect-threshold TASK=P`).
struct ExpectedThreshold {
  std::string task;
  std::string threshold;  ///< exact decimal or "p/q"
};

struct AllocationAuditOptions {
  /// Where sources are looked up; an empty certificate_dir means the call's base_dir.
  verify::SourceSearch sources;
  std::vector<ExpectedThreshold> expected_thresholds;
  /// Called as the audit advances (done of total steps: one per task's exact product (4), one
  /// per lower bound whose provenance is checked), for the CLI's progress line; may be empty.
  std::function<void(std::uint64_t done, std::uint64_t total)> progress = {};
};

/// Re-checks an allocation certificate exactly (see above); `base_dir` is the certificate's
/// directory. Never throws on bad input.
[[nodiscard]] AllocationAuditReport audit_allocation_certificate(std::string_view json_text,
                                                                 const std::string& base_dir,
                                                                 const std::string& file_name = "<certificate>",
                                                                 const AllocationAuditOptions& options = {});

}  // namespace twtlkit::alloc
