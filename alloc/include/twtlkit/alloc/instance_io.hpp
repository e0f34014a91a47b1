#pragma once
// Reading and writing allocation instances (JSON). Format, as other tools write it:
//   {"name": str, "tasks": [{"name": str, "threshold": num}…], "robots": [str…],
//    "value": [[num × (K+1)] × N], "lower_bound": [[num × K] × N],
//    "provenance": [[prov × K] × N]}            <- optional twtlkit extension
// prov = {"kind": "static", "certificate": path?, "sha256": hex?}
//      | {"kind": "adaptive", "n": int, "n_success": int, "method": "wilson", "z": num}
//      | {"kind": "adaptive", "n": int, "n_success": int, "method": "clopper-pearson", "alpha": num}
//      | null
// Numbers are read EXACTLY: the reader keeps the literal text of every JSON number (via nlohmann's
// SAX interface, which hands over the original characters), and also accepts the number as a string
// holding exact decimal text or "p/q" (e.g. "threshold": "9/10"). Unknown keys are rejected.
// O(size of the text).

#include <optional>
#include <string>
#include <string_view>

#include "twtlkit/alloc/problem.hpp"
#include "twtlkit/logic/diagnostic.hpp"

namespace twtlkit::alloc {

struct InstanceReadResult {
  std::optional<AllocationProblem> problem;  ///< set iff diagnostics has no error
  logic::Diagnostics diagnostics;
};

/// Parses and validates an instance. Syntax errors are located (line:col); semantic errors name the
/// JSON path (e.g. "lower_bound[2][0]: 1.5 is outside [0, 1]"); nlohmann's SAX gives no positions
/// for values, so those carry the file name only.
[[nodiscard]] InstanceReadResult read_instance(std::string_view text, const std::string& file_name);

/// Writes `problem` as instance JSON; exact texts are written as JSON numbers when they are plain
/// decimals, else as strings, so read_instance(write_instance(p)) reproduces p exactly.
[[nodiscard]] std::string write_instance(const AllocationProblem& problem);

}  // namespace twtlkit::alloc
