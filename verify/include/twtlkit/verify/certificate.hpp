#pragma once
// Bound certificates: what an auditor needs to re-verify static lower bounds without trusting the
// tool that computed them — the interval model itself (explicit states and transitions with exact
// interval endpoints), the goal set, the horizon, the quantifier and, per initial state, the
// claimed lower bound as an exact rational "p/q" (plus a decimal for the human reader). Provenance
// (scenario or model file with its SHA-256, robot, task, formula, ε_i, policy) is recorded for the
// reader and for allocation certificates that cite bound certificates by content hash.
//
// Format (JSON, kind "bound-certificate", format_version 1):
//   {"kind": "bound-certificate", "format_version": 1, "generator": …, "meaning": …,
//    "source": {"kind": "scenario"|"model", "file": …, "sha256": …},
//    "bounds": [{"robot": …, "task": …, "formula": …, "epsilon_i": "p/q", "policy": …,
//                "horizon": T, "quantifier": "min"|"maxmin"|…,
//                "claims": [{"initial": state, "start": cell, "lower_bound": "p/q",
//                            "lower_bound_decimal": x}…],
//                "model": {"model_type": …, "states": […], "goal": […], "transitions": […]}}…]}
// The "model" object is in the `twtlkit verify` model format (without "initial"); an entry may
// instead say "model_ref": k to reuse the model of the earlier entry k.
//
// audit_bound_certificate re-checks, for every claim, claimed ≤ the exact robust value, computed
// by exact_robust_reachability (rational arithmetic, no floating point, none of the fast path's
// code), after re-validating every interval row exactly (exact_validate).
// Cost: that of the exact path on every model in the file.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "twtlkit/logic/diagnostic.hpp"
#include "twtlkit/verify/exact_number.hpp"
#include "twtlkit/verify/interval_model.hpp"
#include "twtlkit/verify/robust_reachability.hpp"

namespace twtlkit::verify {

/// "bound-certificate": the value of the top-level "kind" field.
inline constexpr std::string_view kBoundCertificateKind = "bound-certificate";

struct BoundClaim {
  ModelState initial;        ///< a state of the entry's model
  std::string start;         ///< human description of where it starts, e.g. "(0,0)"; may be empty
  ExactNumber lower_bound;   ///< the claim: V_horizon(initial) ≥ lower_bound
};

struct BoundEntry {
  std::string robot, task, formula;   ///< may be empty (standalone models)
  std::string policy;                 ///< "pi-eps", "robust-optimal" or "model"
  std::string epsilon;                ///< ε_i as "p/q"; may be empty
  std::uint32_t horizon = 0;
  Quantifier quantifier = Quantifier::Min;
  const IntervalModel* model = nullptr;
  const std::vector<bool>* goal = nullptr;
  std::vector<BoundClaim> claims;
  /// When set: this entry's model is that of entry `*model_ref` (an earlier one), written as
  /// "model_ref": k instead of a copy (robots with identical knowledge share one model).
  std::optional<std::size_t> model_ref;
};

struct CertificateSource {
  std::string kind;    ///< "scenario" or "model"
  std::string file;    ///< as given by the user
  std::string sha256;  ///< of the file's bytes
};

/// Writes a certificate (a human-readable JSON text).
[[nodiscard]] std::string write_bound_certificate(const CertificateSource& source,
                                                  const std::vector<BoundEntry>& bounds);

struct AuditedClaim {
  std::size_t bound = 0;  ///< index into "bounds"
  std::string robot, task, initial, start, quantifier;
  std::uint32_t horizon = 0;
  ExactNumber claimed;
  ExactNumber exact;      ///< the exact robust value
  bool holds = false;     ///< claimed ≤ exact
};

struct AuditReport {
  bool valid = false;      ///< every claim holds and every row is valid
  bool malformed = false;  ///< the file could not be read as a bound certificate
  std::vector<std::string> findings;     ///< violations first (the first violated claim first)
  logic::Diagnostics diagnostics;        ///< for malformed files: located messages
  std::vector<AuditedClaim> claims;
  CertificateSource source;
};

/// Re-verifies every claim of a bound certificate exactly (see above). Never throws on bad input;
/// a file that is not a well-formed bound certificate gives malformed = true with diagnostics.
[[nodiscard]] AuditReport audit_bound_certificate(std::string_view json_text,
                                                  const std::string& file_name = "<certificate>");

/// The value of the top-level "kind" field of a JSON certificate, "" if absent or unreadable.
[[nodiscard]] std::string certificate_kind(std::string_view json_text);

}  // namespace twtlkit::verify
