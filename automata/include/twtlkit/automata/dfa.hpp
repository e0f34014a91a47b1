#pragma once
// Dfa: a deterministic finite automaton over the alphabet 2^AP (paper Def. 2.1), stored as a dense
// next[state × letter] table. A missing transition (DfaState::invalid()) means rejection; complete()
// makes every transition explicit with a trap state. Values of this type are immutable once built;
// the algorithms (to_dfa, to_relaxed_dfa, minimize, …) are free functions in other headers.
// next() is O(1); memory is O(states · 2^|AP|) 32-bit entries.

#include <cstdint>
#include <string>
#include <vector>

#include "twtlkit/logic/letter.hpp"
#include "twtlkit/logic/strong_id.hpp"

namespace twtlkit::automata {

using logic::Letter;
struct DfaStateTag;
using DfaState = logic::StrongId<DfaStateTag>;

/// normal: accepts the words that have a prefix satisfying φ;
/// relaxed: accepts the words that satisfy some temporal relaxation φ(τ) (TCS 2017 §5).
enum class DfaKind { Normal, Relaxed };

class Dfa {
 public:
  /// Builds a DFA from its parts; throws std::invalid_argument if sizes disagree, the initial state
  /// or a target is out of range, or there are more than logic::kMaxPropositions propositions.
  Dfa(DfaKind kind, std::string formula, std::vector<std::string> propositions,
      std::uint32_t num_states, DfaState initial, std::vector<bool> accepting,
      std::vector<DfaState> next);

  [[nodiscard]] DfaKind kind() const { return kind_; }
  /// The normalized formula text this automaton was built from (may be empty).
  [[nodiscard]] const std::string& formula() const { return formula_; }
  [[nodiscard]] const std::vector<std::string>& propositions() const { return propositions_; }
  [[nodiscard]] std::uint32_t num_states() const { return num_states_; }
  [[nodiscard]] std::uint32_t num_letters() const { return 1u << propositions_.size(); }
  [[nodiscard]] DfaState initial() const { return initial_; }
  [[nodiscard]] bool accepting(DfaState q) const { return accepting_[q.index()]; }
  /// δ(q, σ); DfaState::invalid() when the word is rejected.
  [[nodiscard]] DfaState next(DfaState q, Letter letter) const {
    return next_[q.index() * num_letters() + letter];
  }
  /// Number of explicit (non-rejecting) transitions, counting one per letter.
  [[nodiscard]] std::size_t num_transitions() const;
  /// Runs the word from the initial state; invalid() if it falls off.
  [[nodiscard]] DfaState run(const logic::Word& word) const;
  /// True when run(word) ends in an accepting state.
  [[nodiscard]] bool accepts(const logic::Word& word) const;

  [[nodiscard]] const std::vector<DfaState>& table() const { return next_; }
  [[nodiscard]] const std::vector<bool>& accepting_states() const { return accepting_; }

 private:
  DfaKind kind_;
  std::string formula_;
  std::vector<std::string> propositions_;
  std::uint32_t num_states_;
  DfaState initial_;
  std::vector<bool> accepting_;
  std::vector<DfaState> next_;
};

}  // namespace twtlkit::automata
