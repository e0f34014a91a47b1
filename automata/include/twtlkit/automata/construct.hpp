#pragma once
// From TWTL formulas to DFAs: the normal DFA (accepts the words having a prefix that satisfies φ)
// and the temporally relaxed DFA (PyTWTL's "infinity" DFA, paper Fig. 2b: accepts the words that
// satisfy φ(τ) for some relaxation τ of the windows).
//
// Construction (ours, not PyTWTL's): the DFA is the reachable part of an online monitor of the
// completion semantics (TCS 2017 Def. 3.2 as read in issue 2: a subformula started at step t
// completes at its earliest satisfying step). A monitor state is hash-consed per subformula:
//   H^d s       letters still needed;
//   φ1 · … · φk (phase i, state of φi): chains are flattened (· is associative);
//   φ1 ∧ / ∨ φ2 the pair of component states (∧: a finished component is "done"; ∨: "failed");
//   [φ]^[a,b]   elapsed steps e and the set of states of the attempts of φ still alive (a fresh
//               attempt joins at every step with e ≥ a; every start counts).
// Attempt sets are canonical antichains: an attempt is dropped when another one provably
// completes no later on every continuation (structural domination, see src/monitor.cpp), or when
// it cannot complete before the window closes. That keeps e.g. the nested family
// [[H^1 a]^[0,n] · [H^1 b]^[0,n]]^[0,3n] at O(n²) states. The attempts that no other attempt can
// dominate (e.g. a chain's phase before the last one, inside a hold) are kept in hash-consed
// sorted lists shared between window states, stepped once per list cell and letter, so that
// [H^n a · H^n a]^[0,4n] — (2n+1)² states whose sets hold O(n) attempts each — costs O(n²),
// not n³ (issue 14; its relaxed DFA, 2n+3 states, still costs O(n²): each of its lists is new).
// The relaxed DFA reads every window as [a, ∞) (satisfaction of φ(τ) is upward closed in τ), so
// its elapsed counters stop at a.
// States that cannot reach acceptance are trimmed: rejection is a missing transition. The
// accepting state is absorbing on every letter.
//
// Cost: O(Σ over subformulas of (monitor states × local letters) + DFA states × 2^|AP|) time
// with memoised transitions, plus per window transition the attempts that can be dominated
// (hashed, sorted, compared within their domination class) and the list cells it creates
// (each cell is one attempt; a list shared by many window states is built once); memory the
// same. DfaOptions bounds states, table entries and work; a construction past a limit stops as
// soon as it is crossed, naming the sizes reached and (normal DFA) a rough estimate of the total.

#include <cstddef>
#include <stdexcept>
#include <string>

#include "twtlkit/automata/dfa.hpp"
#include "twtlkit/logic/formula.hpp"

namespace twtlkit::automata {

struct DfaOptions {
  /// Largest number of DFA states (before trimming) the construction may create.
  std::size_t max_states = 5'000'000;
  /// Largest number of subformula monitor states (summed over all subformulas).
  std::size_t max_monitor_states = 20'000'000;
  /// Largest number of transition-table entries (DFA states × 2^|AP|, and likewise for the
  /// memoised transitions of the subformulas): 4 bytes each, so the default bounds them to 256 MB
  /// (a 2-core, 24 GB machine builds that in seconds; larger tables mean a formula to rewrite).
  std::size_t max_table_entries = 64'000'000;
  /// Largest amount of construction work: words of monitor states hashed, attempt list cells
  /// created and walked, and attempt comparisons of the windows' antichains. A window whose
  /// attempts dominate each other rarely can hold many that must be compared; the state limits
  /// alone would stop such a formula only late, the default stops it after a few seconds.
  std::size_t max_work = 400'000'000;
};

/// The field of DfaOptions that a construction ran into.
enum class SizeLimit { States, MonitorStates, TableEntries, Work };

/// Thrown when a construction would exceed DfaOptions; `count()` is the size that was reached,
/// `limit()` which option stopped it.
class SizeLimitExceeded : public std::runtime_error {
 public:
  SizeLimitExceeded(const std::string& what, std::size_t count, SizeLimit limit)
      : std::runtime_error(what), count_(count), limit_(limit) {}
  [[nodiscard]] std::size_t count() const { return count_; }
  [[nodiscard]] SizeLimit limit() const { return limit_; }

 private:
  std::size_t count_;
  SizeLimit limit_;
};

/// The normal DFA of φ over the alphabet 2^propositions(φ): accepts exactly the words that have a
/// prefix satisfying φ. Trimmed, not minimized. Throws std::invalid_argument for a negation of a
/// non-atomic subformula, more than logic::kMaxPropositions propositions or nesting deeper than
/// 5000 levels (the parser allows 1000), SizeLimitExceeded past the limits of DfaOptions. The Dfa's formula() text is logic::to_string(φ).
[[nodiscard]] Dfa to_dfa(const logic::Formula& f, const DfaOptions& options = {});

/// The relaxed DFA of φ: accepts exactly the words that have a prefix satisfying φ with every
/// window [a,b] read as [a, ∞) (PyTWTL's "infinity" reading). When satisfaction is upward closed
/// in the relaxation (logic::relaxation_monotone; e.g. the paper's tasks) these are exactly the
/// words satisfying φ(t) for some relaxation t; for the relaxation-stable φ of relaxation.hpp,
/// relaxation_of_run reads τ* off the run.
/// Trimmed, not minimized; same errors as to_dfa.
[[nodiscard]] Dfa to_relaxed_dfa(const logic::Formula& f, const DfaOptions& options = {});

/// Either of the two, by kind.
[[nodiscard]] Dfa to_dfa(const logic::Formula& f, DfaKind kind, const DfaOptions& options = {});

}  // namespace twtlkit::automata
