#pragma once
// Reading the temporal relaxation τ* of a word off the relaxed DFA (TCS 2017 §5; PyTWTL's
// temporal_relaxation), for the relaxation-stable formulas.
//
// Why a restriction: the relaxed DFA reads every window as [a, ∞), so it accepts the words that
// satisfy φ(t) for a large enough t. Satisfaction of φ(t) is upward closed in t — and the relaxed
// DFA accepts exactly the words satisfying SOME relaxation — only when relaxing a window never
// moves the completion time of what follows it. That holds when every subformula completes, under
// any relaxation t, either at its unbounded completion time or not at all ("relaxation-stable"):
//   H^d s, and any formula without windows;
//   [ψ]^[a,b] with ψ window-free;
//   φ1 · φ2 and φ1 ∧ φ2 of relaxation-stable parts;
//   φ1 ∨ φ2 of window-free parts.
// The paper's tasks (Table 2, Fig. 2) are of this kind. Counter-examples outside it, where the
// relaxed DFA and "some relaxation holds" differ: [H^0 x · [H^0 a]^[0,0]]^[0,10] · H^0 y (a nested
// window) and ([H^0 a]^[0,0] | H^3 b) · H^0 c (a window under ∨): relaxing the inner window lets
// the outer part complete earlier and start the next part too early.
//
// Readout: a relaxed-DFA state is a tuple of the states of component automata (see
// construct.hpp); for a relaxation-stable φ its windows form no nesting, so each window node has
// at most one live instance along a run. Replaying the word through the components, carrying the
// start step w of each window instance, gives the instance's completion c and lateness
// c − (w + b); τ* is the largest lateness on the run, but at least min_relaxation(φ) (below that
// some window is empty). O(|w| · |φ|) after the components' transitions are memoised.

#include <cstdint>
#include <optional>
#include <vector>

#include "twtlkit/logic/formula.hpp"
#include "twtlkit/logic/letter.hpp"

namespace twtlkit::automata {

/// True when φ is relaxation-stable (see above). O(|φ|).
[[nodiscard]] bool is_relaxation_stable(const logic::Formula& f);

struct RunRelaxation {
  /// τ*: the least uniform relaxation t ≥ min_relaxation(φ) with word ⊨ φ(t).
  std::int64_t max = 0;
  /// Per window of φ in pre-order (logic::windows): the lateness c − (w + b) of its instance on
  /// the run, nullopt when the run does not use the window (e.g. a part never reached).
  std::vector<std::optional<std::int64_t>> per_window;
};

/// τ* and the per-window lateness of `word` (letters over logic::propositions(φ)) read off the
/// run of φ's relaxed DFA; nullopt when the relaxed DFA does not accept the word. Throws
/// std::invalid_argument when φ is not relaxation-stable or contains a general negation.
[[nodiscard]] std::optional<RunRelaxation> relaxation_of_run(const logic::Formula& f,
                                                             const logic::Word& word);

}  // namespace twtlkit::automata
