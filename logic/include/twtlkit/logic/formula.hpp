#pragma once
// The TWTL abstract syntax tree (Vasile, Aksaray, Belta, TCS 2017, §3; paper §2.1):
//   φ ::= H^d s | H^d ¬s | ¬φ | φ1 ∧ φ2 | φ1 ∨ φ2 | φ1 · φ2 | [φ]^[a,b]
// where s is `true` or an atomic proposition. A Formula is an immutable value: a tree of shared,
// const nodes, so copying is O(1) and subtrees may be shared. Constructing a node is O(1);
// the queries below are O(size of the formula).
//
// `true` is H^0 true, a bare proposition `p` is H^0 p, `false` is H^0 ¬true (it never completes).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace twtlkit::logic {

/// A number of discrete time steps (durations d, window bounds a and b, ‖φ‖).
using Duration = std::uint32_t;

/// Largest duration or window bound the parser accepts; time bounds are computed in 64 bits and
/// rejected above this, so ‖φ‖ always fits in a Duration.
inline constexpr Duration kMaxDuration = 1'000'000;

/// Byte range [begin, end) of a node in the text it was parsed from (both 0 when built in code).
struct SourceSpan {
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

struct Formula;
using FormulaRef = std::shared_ptr<const Formula>;

/// H^d s or H^d ¬s: s (a proposition, or the constant true when `proposition` is empty) holds,
/// resp. does not hold, at each of the d+1 steps t … t+d.
struct Hold {
  Duration duration = 0;
  std::optional<std::string> proposition;  ///< empty: the constant `true`
  bool negated = false;
};

/// ¬φ for a non-atomic φ (¬ of an atom is a Hold with negated = true).
struct Negation {
  FormulaRef operand;
};

struct Conjunction {
  FormulaRef lhs, rhs;
};

struct Disjunction {
  FormulaRef lhs, rhs;
};

/// φ1 · φ2: φ2 starts the step after φ1 completes.
struct Concatenation {
  FormulaRef first, second;
};

/// [φ]^[a,b]: φ is satisfied by an attempt started within [t+a, t+b] and completed by t+b.
struct Within {
  FormulaRef operand;
  Duration lo = 0;  ///< a
  Duration hi = 0;  ///< b
};

using Node = std::variant<Hold, Negation, Conjunction, Disjunction, Concatenation, Within>;

struct Formula {
  Node node;
  SourceSpan span;
};

// ---- construction (no validation here; the parser and `validate` check bounds)
[[nodiscard]] FormulaRef make_hold(Duration d, std::optional<std::string> proposition,
                                   bool negated = false, SourceSpan span = {});
[[nodiscard]] FormulaRef make_true(SourceSpan span = {});
[[nodiscard]] FormulaRef make_false(SourceSpan span = {});
[[nodiscard]] FormulaRef make_not(FormulaRef operand, SourceSpan span = {});
[[nodiscard]] FormulaRef make_and(FormulaRef lhs, FormulaRef rhs, SourceSpan span = {});
[[nodiscard]] FormulaRef make_or(FormulaRef lhs, FormulaRef rhs, SourceSpan span = {});
[[nodiscard]] FormulaRef make_concat(FormulaRef first, FormulaRef second, SourceSpan span = {});
[[nodiscard]] FormulaRef make_within(FormulaRef operand, Duration lo, Duration hi,
                                     SourceSpan span = {});

// ---- queries
/// Structural equality, ignoring source spans.
[[nodiscard]] bool operator==(const Formula& a, const Formula& b);

/// ‖φ‖ per TCS 2017 Def. 3.3: ‖H^d s‖ = d, ‖φ1·φ2‖ = ‖φ1‖ + ‖φ2‖ + 1, ‖[φ]^[a,b]‖ = b,
/// max for ∧ and ∨, ‖¬φ‖ = ‖φ‖. Computed in 64 bits (no overflow for any parsable formula).
[[nodiscard]] std::uint64_t time_bound(const Formula& f);

/// The atomic propositions of φ, sorted and without duplicates. This order defines letters:
/// bit i of a letter means propositions(φ)[i] holds.
[[nodiscard]] std::vector<std::string> propositions(const Formula& f);

/// Number of nodes.
[[nodiscard]] std::size_t size(const Formula& f);

/// Within nodes in pre-order (the order of the relaxation vector τ).
[[nodiscard]] std::vector<const Within*> windows(const Formula& f);

}  // namespace twtlkit::logic
