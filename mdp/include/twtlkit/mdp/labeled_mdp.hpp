#pragma once
// LabeledMdp: the robot's own knowledge of a labeled MDP M = (S, A, Δ, R, l) (paper Def. 2.2) under
// Assumption 1: for every state its enabled actions; for every enabled (state, action) pair — a
// "choice" — the SUPPORT of Δ(s, a, ·) and which of those successors are the INTENDED ones
// (Δ(s, a, s') ≥ 1 − ε_i; non-empty), the reward R(s, a), and per state the set of atomic
// propositions l(s) over an ordered proposition list. The transition probabilities themselves are
// NOT here: they live in TrueDynamics, which only the simulator reads, so no robot-side computation
// can use them by accident. The reward R(s, a) is kept here because Def. 2.2 puts it in the MDP;
// in the paper the robots do not know it (the grey areas are "unknown to the robots") and learn it
// by Q-learning, so robot-side learners should take rewards only from the simulator's observations.
//
// Storage is CSR: states → [choice_begin, choice_end), choices sorted by action within a state;
// choices → [succ_begin, succ_end) with the intended successors FIRST, then the other support states.
// Built through MdpBuilder, which validates; immutable afterwards. All queries O(1) (find_choice
// O(log actions)). Memory O(states + choices + transitions + labels).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "twtlkit/logic/letter.hpp"
#include "twtlkit/logic/strong_id.hpp"

namespace twtlkit::mdp {

struct MdpStateTag;
struct ActionTag;
struct ChoiceTag;
/// A state of a LabeledMdp, 0 … num_states()−1.
using MdpState = logic::StrongId<MdpStateTag>;
/// An action label: an index into LabeledMdp::action_names() (for grids: Move as integer).
using Action = logic::StrongId<ActionTag>;
/// An enabled (state, action) pair: a global index 0 … num_choices()−1 into the CSR rows.
using Choice = logic::StrongId<ChoiceTag>;

/// Index into LabeledMdp::propositions().
using PropositionIndex = std::uint32_t;

class MdpBuilder;

class LabeledMdp {
 public:
  [[nodiscard]] std::uint32_t num_states() const { return static_cast<std::uint32_t>(choice_begin_.size() - 1); }
  [[nodiscard]] std::uint32_t num_choices() const { return static_cast<std::uint32_t>(choice_action_.size()); }
  [[nodiscard]] std::size_t num_transitions() const { return successors_.size(); }

  [[nodiscard]] const std::vector<std::string>& action_names() const { return action_names_; }
  [[nodiscard]] const std::vector<std::string>& propositions() const { return propositions_; }
  /// ε_i: the robot's known upper bound on transition uncertainty (Assumption 1).
  [[nodiscard]] double epsilon_estimate() const { return epsilon_estimate_; }

  /// The choices of state s: Choice(first) … Choice(last − 1), sorted by action.
  [[nodiscard]] Choice first_choice(MdpState s) const { return Choice(choice_begin_[s.index()]); }
  [[nodiscard]] Choice end_choice(MdpState s) const { return Choice(choice_begin_[s.index() + 1]); }
  [[nodiscard]] std::uint32_t num_choices(MdpState s) const {
    return choice_begin_[s.index() + 1] - choice_begin_[s.index()];
  }
  /// The choice of action a at s, or Choice::invalid() when a is not enabled at s.
  [[nodiscard]] Choice find_choice(MdpState s, Action a) const;

  [[nodiscard]] MdpState state_of(Choice c) const { return choice_state_[c.index()]; }
  [[nodiscard]] Action action(Choice c) const { return choice_action_[c.index()]; }
  [[nodiscard]] double reward(Choice c) const { return reward_[c.index()]; }

  /// The support of Δ(s, a, ·), intended successors first; no duplicates.
  [[nodiscard]] std::span<const MdpState> successors(Choice c) const {
    return {successors_.data() + succ_begin_[c.index()], successors_.data() + succ_begin_[c.index() + 1]};
  }
  /// The intended successors (Δ ≥ 1 − ε_i): a non-empty prefix of successors(c).
  [[nodiscard]] std::span<const MdpState> intended(Choice c) const {
    return {successors_.data() + succ_begin_[c.index()], successors_.data() + intended_end_[c.index()]};
  }
  /// Offset of successors(c)[0] in the flat transition array (aligns TrueDynamics with this CSR).
  [[nodiscard]] std::size_t transition_begin(Choice c) const { return succ_begin_[c.index()]; }

  /// l(s) as sorted proposition indices.
  [[nodiscard]] std::span<const PropositionIndex> label(MdpState s) const {
    return {labels_.data() + label_begin_[s.index()], labels_.data() + label_begin_[s.index() + 1]};
  }
  /// Optional human-readable state name (e.g. "(3,4)"); may be empty.
  [[nodiscard]] const std::string& state_name(MdpState s) const { return state_names_[s.index()]; }

 private:
  friend class MdpBuilder;
  LabeledMdp() = default;

  std::vector<std::string> action_names_;
  std::vector<std::string> propositions_;
  double epsilon_estimate_ = 0.0;
  std::vector<std::uint32_t> choice_begin_{0};  // num_states + 1
  std::vector<MdpState> choice_state_;          // num_choices
  std::vector<Action> choice_action_;           // num_choices
  std::vector<double> reward_;                  // num_choices
  std::vector<std::uint32_t> succ_begin_{0};    // num_choices + 1
  std::vector<std::uint32_t> intended_end_;     // num_choices
  std::vector<MdpState> successors_;            // num_transitions
  std::vector<std::uint32_t> label_begin_{0};   // num_states + 1
  std::vector<PropositionIndex> labels_;
  std::vector<std::string> state_names_;
};

/// Validating builder. Add every state first (add_state), then choices in any order (add_choice);
/// build() checks and sorts. Throws std::invalid_argument naming the state/action on: an unknown
/// state, action or proposition index; an action enabled twice at a state; an empty support; an
/// empty intended set or an intended state outside the support; a duplicate successor; a state with
/// no enabled action (every state must be able to move — use a self-loop); ε_i outside [0, 1);
/// a non-finite reward; more than 2^32−2 states, choices or transitions.
class MdpBuilder {
 public:
  MdpBuilder(std::vector<std::string> action_names, std::vector<std::string> propositions,
             double epsilon_estimate);

  /// Adds a state labeled with the given proposition indices (any order, duplicates removed).
  MdpState add_state(std::vector<PropositionIndex> label, std::string name = {});

  /// Enables action `a` at `s` with support `support` (order kept) of which `intended` (a subset)
  /// have probability ≥ 1 − ε_i.
  void add_choice(MdpState s, Action a, double reward, const std::vector<MdpState>& support,
                  const std::vector<MdpState>& intended);

  [[nodiscard]] LabeledMdp build() &&;

 private:
  struct PendingChoice {
    MdpState state;
    Action action;
    double reward;
    std::vector<MdpState> intended;
    std::vector<MdpState> others;
  };
  std::vector<std::string> action_names_;
  std::vector<std::string> propositions_;
  double epsilon_estimate_;
  std::vector<std::vector<PropositionIndex>> labels_;
  std::vector<std::string> names_;
  std::vector<PendingChoice> choices_;
};

/// Per MDP state, its label as a letter over `propositions` (bit i ⇔ propositions[i] ∈ l(s)), e.g.
/// a DFA's proposition order. Throws std::invalid_argument when `propositions` names a proposition
/// the MDP does not know (a silent "never holds" would hide a misspelt region). O(states · |AP|).
[[nodiscard]] std::vector<logic::Letter> letters_for(const LabeledMdp& mdp,
                                                     const std::vector<std::string>& propositions);

/// The true transition probabilities of a LabeledMdp, aligned with its CSR: probability(c, k) is
/// Δ(s, a, successors(c)[k]). Only the simulator reads this. Validated on construction.
class TrueDynamics {
 public:
  /// `probabilities` is flat, one per transition (LabeledMdp::num_transitions()). Throws
  /// std::invalid_argument naming the state and action when a probability is not in (0, 1], a row does
  /// not sum to 1 (within 1e-9), or the intended set disagrees with Assumption 1 for the MDP's ε_i:
  /// intended successors must have probability ≥ 1 − ε_i and the others < 1 − ε_i.
  TrueDynamics(const LabeledMdp& mdp, std::vector<double> probabilities);

  [[nodiscard]] std::span<const double> probabilities(const LabeledMdp& mdp, Choice c) const {
    return {probabilities_.data() + mdp.transition_begin(c), mdp.successors(c).size()};
  }
  /// Index k into successors(c) for a uniform sample u ∈ [0, 1) (inverse CDF; O(support)).
  [[nodiscard]] std::size_t sample(const LabeledMdp& mdp, Choice c, double u) const;
  [[nodiscard]] const std::vector<double>& flat() const { return probabilities_; }

 private:
  std::vector<double> probabilities_;
};

}  // namespace twtlkit::mdp
