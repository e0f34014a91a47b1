#pragma once
// ProductMdp: P = M × A (paper Def. 4.2) over the states REACHABLE from the initial states, for any
// automata::Dfa (normal or relaxed), optionally tracking a second DFA alongside (M × A1 × A2), with
// acceptance and rejection decided by the first ("primary") DFA only.
//
// Transition reading. Def. 4.2 writes the condition as q' = δ(q, l(s)); with initial states
// (s, δ(q0, l(s))) the consistent reading — the one PyTWTL/lomap implement — is that the DFA reads
// the label of the state being ENTERED: (s, q) —a→ (s', δ(q, l(s'))). So the DFA state of (s, q)
// has read the labels of the whole path up to and including s, and the initial product state for MDP
// state s is (s, δ(q0, l(s))). We implement exactly that.
//
// Special states, kept explicit so that probability mass is never silently dropped:
//  - accepting states F⊗ = S × F: absorbing (one self-loop choice, see below);
//  - ONE shared "rejected" state: every transition whose DFA successor is undefined (the word is
//    rejected) goes there, and so does an initial state whose first letter is rejected; absorbing.
//    It exists only when some transition (or initial state) is rejected.
// An absorbing state has exactly one choice: a self-loop whose mdp_choice() and action() are
// invalid() and whose single successor is itself (intended).
//
// Non-absorbing choices mirror the MDP: the choices of (s, q) are those of s in the same order, and
// successors(pc)[k] is the product image of mdp.successors(mdp_choice(pc))[k] — same length, same
// order, intended prefix of the same length — so TrueDynamics probabilities index product successors
// directly (the simulator samples k, then moves to successors(pc)[k]).
//
// Complexity: O(reachable product transitions) time. Memory: 4 bytes per transition, 8 per choice,
// ~13 per state, plus a visited table of |S|·|Q1|·|Q2| 32-bit entries (checked against
// ProductOptions::max_index_entries), kept as find_state's index when it is not much larger than
// the product (else replaced by a sorted index of 16 bytes per state).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "twtlkit/automata/dfa.hpp"
#include "twtlkit/logic/strong_id.hpp"
#include "twtlkit/mdp/detail/large_allocator.hpp"
#include "twtlkit/mdp/labeled_mdp.hpp"

namespace twtlkit::mdp {

struct ProductStateTag;
struct ProductChoiceTag;
using ProductState = logic::StrongId<ProductStateTag>;
using ProductChoice = logic::StrongId<ProductChoiceTag>;
using automata::DfaState;

struct ProductOptions {
  /// MDP states whose initial product states (s, δ(q0, l(s))) seed the reachability search; empty
  /// means every MDP state (Def. 4.2's S⊗_0).
  std::vector<MdpState> initial_states;
  /// Limits; exceeding one throws std::length_error with a clear message.
  std::size_t max_states = std::size_t{1} << 28;
  std::size_t max_index_entries = std::size_t{1} << 30;  ///< |S|·|Q1|·|Q2|
  /// Always use the sorted find_state index (normally chosen by size); lets tests cover both.
  bool force_sorted_index = false;
};

class ProductMdp {
 public:
  [[nodiscard]] std::uint32_t num_states() const { return static_cast<std::uint32_t>(state_mdp_.size()); }
  [[nodiscard]] std::uint32_t num_choices() const { return static_cast<std::uint32_t>(choice_mdp_.size()); }
  [[nodiscard]] std::size_t num_transitions() const { return successors_.size(); }
  [[nodiscard]] std::uint32_t num_accepting() const { return num_accepting_; }
  /// True when a second DFA is tracked (built with build_product(mdp, primary, secondary)).
  [[nodiscard]] bool has_secondary() const { return has_secondary_; }
  [[nodiscard]] automata::DfaKind primary_kind() const { return primary_kind_; }

  /// The MDP state of p (invalid() for the rejected state).
  [[nodiscard]] MdpState mdp_state(ProductState p) const { return state_mdp_[p.index()]; }
  /// The primary DFA state of p (invalid() for the rejected state).
  [[nodiscard]] DfaState dfa_state(ProductState p) const { return state_q1_[p.index()]; }
  /// The secondary DFA state of p; invalid() when there is none or the secondary DFA has rejected.
  [[nodiscard]] DfaState secondary_dfa_state(ProductState p) const {
    return has_secondary_ ? state_q2_[p.index()] : DfaState::invalid();
  }
  [[nodiscard]] bool accepting(ProductState p) const { return accepting_[p.index()] != 0; }
  [[nodiscard]] bool rejected(ProductState p) const { return p == rejected_; }
  [[nodiscard]] bool absorbing(ProductState p) const { return accepting(p) || rejected(p); }
  /// The shared rejected state, or invalid() when no transition is rejected.
  [[nodiscard]] ProductState rejected_state() const { return rejected_; }

  /// The initial product state of MDP state s, (s, δ(q0, l(s))) (or the rejected state);
  /// invalid() when s was not among ProductOptions::initial_states.
  [[nodiscard]] ProductState initial_state(MdpState s) const { return initial_of_[s.index()]; }
  /// The product state (s, q1[, q2]) if reachable, else invalid(). O(log states).
  [[nodiscard]] ProductState find_state(MdpState s, DfaState q1,
                                        DfaState q2 = DfaState::invalid()) const;

  [[nodiscard]] ProductChoice first_choice(ProductState p) const { return ProductChoice(choice_begin_[p.index()]); }
  [[nodiscard]] ProductChoice end_choice(ProductState p) const { return ProductChoice(choice_begin_[p.index() + 1]); }
  /// The state a choice belongs to. O(log states) (not stored, to keep choices at 8 bytes);
  /// loops should iterate states and their choices instead.
  [[nodiscard]] ProductState state_of(ProductChoice c) const;
  /// The MDP choice this product choice copies; invalid() for an absorbing self-loop.
  [[nodiscard]] Choice mdp_choice(ProductChoice c) const { return choice_mdp_[c.index()]; }
  /// The action label (invalid() for an absorbing self-loop).
  [[nodiscard]] Action action(ProductChoice c) const {
    const Choice m = choice_mdp_[c.index()];
    return m.valid() ? mdp_action_[m.index()] : Action::invalid();
  }
  /// R⊗(p, a) = R(s, a); 0 for absorbing self-loops.
  [[nodiscard]] double reward(ProductChoice c) const {
    const Choice m = choice_mdp_[c.index()];
    return m.valid() ? mdp_reward_[m.index()] : 0.0;
  }
  [[nodiscard]] std::span<const ProductState> successors(ProductChoice c) const {
    return {successors_.data() + succ_begin_[c.index()], successors_.data() + succ_begin_[c.index() + 1]};
  }
  /// Intended (ε_i-stochastic, Def. 4.3) successors: a non-empty prefix of successors(c).
  [[nodiscard]] std::span<const ProductState> intended(ProductChoice c) const {
    const Choice m = choice_mdp_[c.index()];
    return {successors_.data() + succ_begin_[c.index()], m.valid() ? mdp_intended_[m.index()] : std::size_t{1}};
  }
  [[nodiscard]] std::size_t transition_begin(ProductChoice c) const { return succ_begin_[c.index()]; }
  /// ε_i of the underlying MDP.
  [[nodiscard]] double epsilon_estimate() const { return epsilon_estimate_; }
  [[nodiscard]] std::uint32_t num_mdp_states() const { return static_cast<std::uint32_t>(initial_of_.size()); }

 private:
  friend struct ProductAccess;
  ProductMdp() = default;
  // The large arrays use huge-page-advised blocks (see detail/large_allocator.hpp).
  template <class T>
  using Big = std::vector<T, detail::LargeAllocator<T>>;

  bool has_secondary_ = false;
  automata::DfaKind primary_kind_ = automata::DfaKind::Normal;
  double epsilon_estimate_ = 0.0;
  std::uint32_t num_accepting_ = 0;
  ProductState rejected_ = ProductState::invalid();
  Big<MdpState> state_mdp_;
  Big<DfaState> state_q1_;
  Big<DfaState> state_q2_;
  Big<std::uint8_t> accepting_;
  std::vector<ProductState> initial_of_;              // per MDP state
  // find_state's index: the dense visited table (key -> state) when small enough, else the
  // sorted (key, state) pairs.
  Big<std::uint32_t> dense_index_;
  std::vector<std::pair<std::uint64_t, ProductState>> sorted_index_;
  std::uint64_t q1_count_ = 0, q2_count_ = 1;
  Big<std::uint32_t> choice_begin_{0};  // per product state + 1
  Big<Choice> choice_mdp_;              // per product choice
  Big<std::uint32_t> succ_begin_{0};    // per product choice + 1
  Big<ProductState> successors_;        // per product transition
  std::vector<Action> mdp_action_;              // per MDP choice
  std::vector<double> mdp_reward_;              // per MDP choice
  std::vector<std::uint32_t> mdp_intended_;     // per MDP choice: number of intended successors
};

/// P = M × A (Def. 4.2) over reachable states. Throws std::invalid_argument when the DFA uses a
/// proposition the MDP does not know, std::length_error above the options' limits.
[[nodiscard]] ProductMdp build_product(const LabeledMdp& mdp, const automata::Dfa& dfa,
                                       const ProductOptions& options = {});

/// M × A1 × A2: states (s, q1, q2), acceptance/rejection by A1 only; A2 is carried along (its
/// rejection only makes secondary_dfa_state() invalid). Use: A1 = normal DFA (exact semantics),
/// A2 = relaxed DFA, so a policy computed on M × A2 can be run and evaluated exactly on M × A1
/// (see policy_from_secondary in pi_eps.hpp). Same complexity as build_product with |Q1|·|Q2|.
[[nodiscard]] ProductMdp build_product(const LabeledMdp& mdp, const automata::Dfa& primary,
                                       const automata::Dfa& secondary,
                                       const ProductOptions& options = {});

struct DotOptions {
  std::size_t max_states = 2000;  ///< refuse (std::length_error) above this
  bool intended_only = false;     ///< draw only intended transitions
};

/// Graphviz DOT text of a (small) product: states labeled "s,q", accepting double circles, the
/// rejected state a box, intended edges solid, others dashed, edges labeled by action names.
[[nodiscard]] std::string to_dot(const ProductMdp& product, const LabeledMdp& mdp,
                                 const DotOptions& options = {});

}  // namespace twtlkit::mdp
