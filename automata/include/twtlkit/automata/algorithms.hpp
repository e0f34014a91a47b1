#pragma once
// Algorithms on Dfa values: trimming, completion, minimization, equivalence. Each takes a Dfa by
// const& and returns a new one; the convention of twtlkit's DFAs is "trap-free": a missing
// transition rejects, and trim() removes every state that cannot reach acceptance.
// States of every result are numbered in breadth-first order from the initial state (letters in
// increasing order), so equal languages give identical minimized tables.

#include "twtlkit/automata/dfa.hpp"

namespace twtlkit::automata {

/// Removes the states that are unreachable from the initial state or cannot reach an accepting
/// state, and the transitions into them (they become missing = rejecting). For an empty language the result is
/// the initial state alone, without transitions. O(states · 2^|AP|).
[[nodiscard]] Dfa trim(const Dfa& dfa);

/// Makes every transition explicit: missing transitions go to a new non-accepting trap state
/// with self-loops (added only if some transition is missing). O(states · 2^|AP|).
[[nodiscard]] Dfa complete(const Dfa& dfa);

/// The minimal trap-free DFA of the same language: Hopcroft's partition refinement (Hopcroft
/// 1971; the "smaller half" worklist) on the completed, trimmed automaton, after which the trap
/// class is removed again. O(2^|AP| · n log n) time, O(2^|AP| · n) memory for n states.
[[nodiscard]] Dfa minimize(const Dfa& dfa);

/// True when both DFAs accept the same language: breadth-first search of the product of their
/// completions (a missing transition is a shared trap), O(n1 · n2 · 2^|AP|) in the worst case but
/// only over reachable pairs. Throws std::invalid_argument if the proposition lists differ.
[[nodiscard]] bool equivalent(const Dfa& a, const Dfa& b);

}  // namespace twtlkit::automata
