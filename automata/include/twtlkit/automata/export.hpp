#pragma once
// Text exports of a Dfa: JSON in the schema other tools read (issue 2), Graphviz DOT, and a plain
// table for humans. All are O(states · 2^|AP|).

#include <string>

#include "twtlkit/automata/dfa.hpp"

namespace twtlkit::automata {

/// {"formula": str, "kind": "normal"|"relaxed", "propositions": [str…], "num_states": int,
///  "initial": int, "accepting": [int…], "transitions": [{"from": int, "to": int,
///  "letters": [int…]}]} — one transition object per (from, to) pair with its letters in
/// increasing order, sorted by (from, to); bit i of a letter means propositions[i] holds; a letter
/// missing from a state's transitions rejects.
[[nodiscard]] std::string to_json(const Dfa& dfa);

/// Reads the JSON schema of to_json back (strictly: unknown or missing keys, out-of-range states,
/// duplicate letters of a state are errors); throws std::invalid_argument naming the problem.
[[nodiscard]] Dfa from_json(const std::string& text);

/// Graphviz DOT via Boost.Graph's write_graphviz: states as circles (accepting: double circles),
/// one edge per (from, to) labelled with its letters as proposition sets, e.g. `{P,D} {}`.
[[nodiscard]] std::string to_dot(const Dfa& dfa);

/// A letter as a readable proposition set, e.g. `{D,P}` or `{}`.
[[nodiscard]] std::string letter_to_string(const Dfa& dfa, Letter letter);

/// A human-readable listing: header, then one line per (from, to) with its letters.
[[nodiscard]] std::string to_text(const Dfa& dfa);

}  // namespace twtlkit::automata
