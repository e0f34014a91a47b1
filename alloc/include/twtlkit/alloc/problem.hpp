#pragma once
// AllocationProblem: the data of the paper's problem (3) with lower bounds substituted (§4.1,
// Proposition 4.1): N robots, K TWTL tasks with thresholds P_k ∈ [0, 1), a virtual task K+1,
// values V[i][k] (k = 1..K+1) and lower bounds L[i][k] ∈ [0, 1] (k = 1..K) on task-completion
// probability. Every probability keeps the exact decimal (or "p/q") text it was read from, so that
// certificates and audits use the exact rational, not its double rounding.
//
// Allocation: an N × (K+1) matrix P of doubles whose EXACT binary values are the allocation (the
// solvers return entries on the dyadic grid 2^-kAllocationGridBits, so rows sum to exactly 1 in
// rational arithmetic, not just in floating point).
//
// Storage is dense row-major, O(N·K). Validation lives in make_problem / read_instance.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "twtlkit/logic/strong_id.hpp"

namespace twtlkit::alloc {

struct RobotTag;
struct TaskTag;
using RobotId = logic::StrongId<RobotTag>;
/// Index of a TWTL task, 0-based (the paper's k = 1..K is TaskId(k-1)); the virtual task is K.
using TaskId = logic::StrongId<TaskTag>;

/// Size limits enforced by the readers (clear messages beyond them).
inline constexpr std::size_t kMaxRobots = 100000;
inline constexpr std::size_t kMaxTasks = 1000;
inline constexpr std::size_t kMaxEntries = 5000000;  ///< N·(K+1)

/// Allocation entries are multiples of 2^-kAllocationGridBits (exact in double; sums of up to
/// 2^12 of them in [0, 1] are exact too).
inline constexpr int kAllocationGridBits = 40;

/// A probability or value read from input: its double rounding and its exact text.
struct ExactValue {
  double value = 0.0;
  std::string text;  ///< exact decimal or "p/q"; parse with the exact helpers
};

struct Task {
  std::string name;
  ExactValue threshold;  ///< P_k ∈ [0, 1)
};

/// Where a lower bound L[i][k] comes from (paper §4.2/§4.3: static bound, or adaptive Wilson bound).
/// AnytimeClopperPearson (beyond the paper): Clopper–Pearson at level α_n = α·6/(π²n²), a bound
/// that holds for every n at once with probability ≥ 1 − α (the loop re-reads it every episode).
enum class ConfidenceMethod { Wilson, ClopperPearson, AnytimeClopperPearson };

/// "wilson", "clopper-pearson", "anytime-clopper-pearson" (instance files, certificates, the CLI).
[[nodiscard]] const char* confidence_method_name(ConfidenceMethod method);
/// The method of a confidence_method_name, or nullopt.
[[nodiscard]] std::optional<ConfidenceMethod> parse_confidence_method(std::string_view name);

struct StaticProvenance {
  std::string certificate;  ///< path of the bound certificate (relative to the instance), may be empty
  std::string sha256;       ///< hex content hash of that file, may be empty
  std::string robot;        ///< robot name in the bound certificate (default: this robot's name)
  std::string task;         ///< task name in the bound certificate (default: this task's name)
  std::string initial;      ///< the claim's initial state (default: the smallest claim of the entry)
};

struct AdaptiveProvenance {
  std::uint64_t n = 0;          ///< episodes run with this policy from this start
  std::uint64_t n_success = 0;  ///< of which satisfied the task
  ConfidenceMethod method = ConfidenceMethod::Wilson;
  std::string z;      ///< Wilson: z as exact text (e.g. "2.58")
  std::string alpha;  ///< (anytime) Clopper–Pearson: one-sided error level as exact text ("0.01")
};

using Provenance = std::variant<std::monostate, StaticProvenance, AdaptiveProvenance>;

class AllocationProblem {
 public:
  AllocationProblem() = default;

  [[nodiscard]] std::size_t num_robots() const { return robots.size(); }
  [[nodiscard]] std::size_t num_tasks() const { return tasks.size(); }
  /// V[i][k], k ∈ [0, K] (k = K is the virtual task).
  [[nodiscard]] double v(std::size_t i, std::size_t k) const { return value[i * (tasks.size() + 1) + k].value; }
  /// L[i][k], k ∈ [0, K).
  [[nodiscard]] double l(std::size_t i, std::size_t k) const { return lower_bound[i * tasks.size() + k].value; }
  [[nodiscard]] const ExactValue& l_exact(std::size_t i, std::size_t k) const {
    return lower_bound[i * tasks.size() + k];
  }

  std::string name;
  std::vector<Task> tasks;                 ///< K entries
  std::vector<std::string> robots;         ///< N names
  std::vector<ExactValue> value;           ///< N × (K+1), row-major
  std::vector<ExactValue> lower_bound;     ///< N × K, row-major
  std::vector<Provenance> provenance;      ///< empty, or N × K row-major
};

/// N × (K+1) row-major allocation; entries are exact dyadic doubles (see header comment).
struct Allocation {
  std::size_t robots = 0;
  std::size_t columns = 0;  ///< K + 1
  std::vector<double> p;

  [[nodiscard]] double at(std::size_t i, std::size_t k) const { return p[i * columns + k]; }
  double& at(std::size_t i, std::size_t k) { return p[i * columns + k]; }
};

/// Builds a problem from doubles (exact texts are the exact decimal expansions of the doubles) and
/// validates it like the reader does; throws std::invalid_argument with the reader's message.
/// value is N × (K+1) and lower_bound N × K (row-major).
[[nodiscard]] AllocationProblem make_problem(std::string name, std::vector<std::string> task_names,
                                             const std::vector<double>& thresholds,
                                             std::vector<std::string> robot_names,
                                             const std::vector<double>& value,
                                             const std::vector<double>& lower_bound);

/// Checks sizes, ranges (L ∈ [0,1], P_k ∈ [0,1)), finiteness, duplicates, limits, and that every
/// exact text parses and agrees with its double (up to rounding). Returns the first problem found as
/// a message naming the field (e.g. "lower_bound[3][1]: 1.5 is outside [0, 1]"), or nullopt.
[[nodiscard]] std::optional<std::string> validate(const AllocationProblem& problem);

}  // namespace twtlkit::alloc
