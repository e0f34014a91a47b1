#pragma once
// IntervalModel: an interval DTMC (one choice per state) or interval MDP (several labeled choices
// per state) in row-grouped CSR form: states → choices → successors, each successor carrying an
// interval [lo, hi] of admissible transition probabilities (paper §4.2 A, Assumption 1; the
// semantics of "interval Markov chains" in the uncertain/adversarial reading: at every step nature
// may pick any distribution inside the intervals of the row).
//
// Every endpoint is kept exactly (an id into a table of exact values, see exact_number.hpp) and as
// outward-rounded doubles: the fast path reads [lower_down, upper_up] (a superset of the
// true interval, for sound lower bounds of minima) and [lower_up, upper_down] (a subset, for sound
// lower bounds of maxima). Values are immutable once built; IntervalModelBuilder validates every
// row exactly: 0 ≤ lo ≤ hi ≤ 1, no duplicate successor, and Σ lo ≤ 1 ≤ Σ hi — it names the state
// and action of a wrong row and never renormalizes. Lower bounds of 0 are ordinary.
// A state with no choice is a deadlock: it keeps its value (goal or not) forever.
// Memory: O(states + choices + transitions), 48 bytes per transition.

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "twtlkit/logic/strong_id.hpp"
#include "twtlkit/verify/exact_number.hpp"

namespace twtlkit::verify {

struct ModelStateTag;
/// A state of an interval model.
using ModelState = logic::StrongId<ModelStateTag>;

enum class ModelType { Idtmc, Imdp };

/// "idtmc" / "imdp".
[[nodiscard]] std::string_view to_string(ModelType type);

class IntervalModel {
 public:
  IntervalModel() = default;

  [[nodiscard]] ModelType type() const { return type_; }
  [[nodiscard]] std::uint32_t num_states() const {
    return static_cast<std::uint32_t>(state_names_.size());
  }
  [[nodiscard]] std::uint32_t num_choices() const {
    return static_cast<std::uint32_t>(choice_action_.size());
  }
  [[nodiscard]] std::size_t num_transitions() const { return column_.size(); }

  [[nodiscard]] const std::string& state_name(ModelState s) const { return state_names_[s.index()]; }
  /// The state called `name`, if any; O(1) expected.
  [[nodiscard]] std::optional<ModelState> find_state(std::string_view name) const;
  [[nodiscard]] const std::vector<std::string>& state_names() const { return state_names_; }

  /// Choices of s are the indices [choice_begin(s), choice_end(s)).
  [[nodiscard]] std::uint32_t choice_begin(ModelState s) const { return group_start_[s.index()]; }
  [[nodiscard]] std::uint32_t choice_end(ModelState s) const { return group_start_[s.index() + 1]; }
  /// The action label of a choice ("" in an interval DTMC).
  [[nodiscard]] const std::string& action_name(std::uint32_t choice) const {
    return action_names_[choice_action_[choice]];
  }
  [[nodiscard]] std::uint32_t action_id(std::uint32_t choice) const { return choice_action_[choice]; }
  [[nodiscard]] const std::vector<std::string>& action_names() const { return action_names_; }

  /// Transitions of a choice are the indices [row_begin(c), row_end(c)), sorted by target.
  [[nodiscard]] std::uint32_t row_begin(std::uint32_t choice) const { return row_start_[choice]; }
  [[nodiscard]] std::uint32_t row_end(std::uint32_t choice) const { return row_start_[choice + 1]; }
  [[nodiscard]] ModelState target(std::size_t t) const { return ModelState(column_[t]); }
  /// The exact endpoints of transition t, in canonical text (see value()).
  [[nodiscard]] ExactNumber lower(std::size_t t) const { return value(lower_id_[t]); }
  [[nodiscard]] ExactNumber upper(std::size_t t) const { return value(upper_id_[t]); }
  /// Entry `id` of the value table with its text made canonical ("p/q"); O(1) when it already
  /// is, otherwise one exact parse of the stored text (values read from a file keep the text
  /// they were written in until an exact consumer asks, see IntervalModelBuilder::value_text).
  [[nodiscard]] ExactNumber value(std::uint32_t id) const;

  // Raw arrays for the solvers (same indexing as above).
  [[nodiscard]] std::span<const std::uint32_t> group_start() const { return group_start_; }
  [[nodiscard]] std::span<const std::uint32_t> row_start() const { return row_start_; }
  [[nodiscard]] std::span<const std::uint32_t> columns() const { return column_; }
  [[nodiscard]] std::span<const double> lower_down() const { return lower_down_; }
  [[nodiscard]] std::span<const double> lower_up() const { return lower_up_; }
  [[nodiscard]] std::span<const double> upper_down() const { return upper_down_; }
  [[nodiscard]] std::span<const double> upper_up() const { return upper_up_; }
  [[nodiscard]] std::span<const std::uint32_t> lower_ids() const { return lower_id_; }
  [[nodiscard]] std::span<const std::uint32_t> upper_ids() const { return upper_id_; }
  /// The table of exact endpoint values referenced by lower_ids()/upper_ids(). A text is the
  /// canonical "p/q" or, for a value read from a file, the number as written there ("0.125",
  /// "2.5e-3"): always a text parse_exact reads to the same rational; down/up are tight.
  [[nodiscard]] const std::vector<ExactNumber>& values() const { return values_; }

  /// Approximate heap footprint in bytes.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  friend class IntervalModelBuilder;
  ModelType type_ = ModelType::Idtmc;
  std::vector<std::string> state_names_;
  std::unordered_map<std::string, std::uint32_t> state_index_;
  std::vector<std::string> action_names_;
  std::vector<std::uint32_t> group_start_{0};
  std::vector<std::uint32_t> choice_action_;
  std::vector<std::uint32_t> row_start_{0};
  std::vector<std::uint32_t> column_;
  std::vector<std::uint32_t> lower_id_, upper_id_;
  std::vector<double> lower_down_, lower_up_, upper_down_, upper_up_;
  std::vector<ExactNumber> values_;
  std::vector<char> value_canonical_;  ///< per value: its text is already canonical
};

/// A row (state, action) that failed validation, or a builder misuse.
struct ModelProblem {
  ModelState state;       ///< the row's state (invalid() for problems not tied to a row)
  std::string action;     ///< the row's action label ("" in an interval DTMC)
  std::size_t entry = 0;  ///< index (in add order) of the first offending add_transition call
  std::string message;    ///< e.g. "sum of lower bounds 11/10 exceeds 1"
};

struct BuildResult {
  std::optional<IntervalModel> model;  ///< set when there were no problems
  std::vector<ModelProblem> problems;  ///< in row order; empty on success
};

/// Collects states and transitions in any order, then sorts, groups and validates them.
/// O(T log T) for T transitions; the exact checks run only where the doubles cannot decide.
class IntervalModelBuilder {
 public:
  explicit IntervalModelBuilder(ModelType type) : type_(type) {}

  /// Adds a state; names must be unique and non-empty (a duplicate is reported by build()).
  ModelState add_state(std::string name);
  [[nodiscard]] std::uint32_t num_states() const { return static_cast<std::uint32_t>(names_.size()); }
  /// The id of an action label (interned; "" is the only label of an interval DTMC).
  std::uint32_t action(std::string_view name);
  /// The id of an exact value in the model's value table (interned by canonical text).
  std::uint32_t value(const ExactNumber& number);
  /// The id of the value written as `text` (anything parse_exact reads), interned by that text.
  /// For a short decimal the tight double enclosure is computed straight from the text and the
  /// rational is left for later: build() decides its checks with the enclosures and parses
  /// exactly only the values they cannot decide, and the exact paths parse the text when they
  /// run. This keeps reading a model with a million distinct decimals at O(text). Returns
  /// nullopt (and the reason in `error`) for a text that is not a number.
  std::optional<std::uint32_t> value_text(std::string_view text, std::string* error = nullptr);

  /// Adds the successor `to` with probability interval [lo, hi] to the choice `action` of `from`.
  void add_transition(ModelState from, std::uint32_t action, ModelState to, std::uint32_t lo,
                      std::uint32_t hi);
  void add_transition(ModelState from, std::string_view action, ModelState to,
                      const ExactNumber& lo, const ExactNumber& hi) {
    add_transition(from, this->action(action), to, value(lo), value(hi));
  }
  void reserve(std::size_t states, std::size_t transitions);

  /// Validates and builds; the builder is left empty.
  [[nodiscard]] BuildResult build();

 private:
  struct Entry {  // 24 bytes: build() refuses 2^32 entries, so the add order fits 32 bits
    std::uint32_t from, action, to, lo, hi;
    std::uint32_t order;
  };
  ModelType type_;
  std::vector<std::string> names_;
  struct TextHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::vector<std::string> actions_;
  std::unordered_map<std::string, std::uint32_t, TextHash, std::equal_to<>> action_index_;
  std::vector<ExactNumber> values_;
  std::vector<char> value_canonical_;
  std::unordered_map<std::string, std::uint32_t, TextHash, std::equal_to<>> value_index_;
  std::vector<Entry> entries_;
};

}  // namespace twtlkit::verify
