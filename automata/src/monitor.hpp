#pragma once
// OnlineMonitor: the hash-consed online monitor of a TWTL formula's completion semantics, from
// which to_dfa / to_relaxed_dfa take their reachable part (see construct.hpp for the state
// shapes). Internal to the automata module.
//
// Every subformula node owns an InternTable of its states (encoded as short vectors of 32-bit
// words), a lower bound on the letters each state still needs to complete, and a memo of its
// transition function over *local* letters (the letter projected onto the propositions of the
// subformula), so a transition of a composite state costs O(number of its parts) once its parts'
// transitions are known.
//
// A window's attempt set is split in two (issue 14: [H^n a · H^n a]^[0,4n] has (2n+1)² states
// whose sets hold O(n) attempts each, so storing and hashing them flat cost n³ time and memory):
//   * attempts whose state can be compared with no other state ("single", e.g. a phase of a
//     chain that is not the last one, inside a hold): no antichain work is ever needed for them,
//     so they live in one hash-consed sorted list — cons cells (head, tail) shared by every window
//     state that has the same tail — and the window's key holds only the list's cell id. Stepping
//     a list on a letter is memoised per cell, so each cell is stepped once per letter, however
//     many window states share it;
//   * the other attempts, held flat in the key as before and reduced to an antichain.

#include <cstdint>
#include <stdexcept>
#include <deque>
#include <string>
#include <utility>
#include <unordered_map>
#include <vector>

#include "intern_table.hpp"
#include "twtlkit/logic/formula.hpp"
#include "twtlkit/logic/letter.hpp"

namespace twtlkit::automata::detail {

/// Results of a step besides a (running) state id.
inline constexpr std::uint32_t kDone = 0xFFFFFFFEu;    ///< completed at this step
inline constexpr std::uint32_t kFailed = 0xFFFFFFFDu;  ///< can no longer complete
inline constexpr std::uint32_t kUnknown = 0xFFFFFFFFu;
inline constexpr std::uint32_t kInf = 0xFFFFFFFFu;  ///< "never" as a letter count

/// Bounded: windows [a,b] as written (normal DFA). Unbounded: every window read as [a,∞).
enum class WindowMode { Bounded, Unbounded };

class OnlineMonitor {
 public:
  enum class Kind : std::uint8_t { Hold, Concat, And, Or, Within };

  struct Node {
    Kind kind = Kind::Hold;
    // Hold
    std::uint32_t duration = 0;
    int bit = -1;  ///< proposition bit, -1 for the constant true
    bool negated = false;
    // children: And/Or lhs, rhs; Within lhs; Concat the parts of a flattened chain
    std::uint32_t lhs = 0, rhs = 0;
    std::vector<std::uint32_t> parts;
    std::vector<std::uint32_t> rest_min;  ///< Concat: Σ min_letters of the parts after i
    std::uint32_t lo = 0, hi = 0;
    std::uint32_t min_letters = 0;  ///< least letters a fresh attempt needs (kInf: never)
    std::vector<std::uint8_t> bits;  ///< global proposition bits used by the subformula
    std::uint32_t fresh = 0;         ///< id of the not-yet-started state
    InternTable states;
    std::vector<std::uint32_t> lb;    ///< per state: least letters still needed (≥ 1)
    std::vector<std::uint32_t> memo;  ///< state × local letter → result
    /// Per state: kExact (same_when_completes with another state is impossible) and kSingle
    /// (no_later with another state, in either direction, is impossible).
    std::vector<std::uint8_t> flags;
    // Within: the hash-consed lists of single attempts (child states, increasing), cell 0 = empty.
    InternTable cells;                     ///< key (head, tail); the empty list is key {kUnknown}
    std::vector<std::uint32_t> cell_min_lb;  ///< per cell: min of the child's lb over the list
    std::vector<std::uint32_t> cell_max_lb;  ///< per cell: max of the same (0 for the empty list)
    std::vector<std::uint64_t> cell_memo;  ///< cell × local letter → CellStep (packed), or ~0
  };

  static constexpr std::uint8_t kExact = 1, kSingle = 2;

  /// Builds the node graph of `f` (identical subformula objects share a node). Throws
  /// std::invalid_argument on a Negation node or a proposition missing from `propositions`.
  /// `max_work` bounds the words hashed and attempt comparisons made (SizeLimitExceeded past it).
  OnlineMonitor(const logic::Formula& f, const std::vector<std::string>& propositions,
                WindowMode mode, std::size_t max_states, std::size_t max_memo_entries,
                std::size_t max_work);

  [[nodiscard]] std::uint32_t root() const { return root_; }
  [[nodiscard]] const Node& node(std::uint32_t n) const { return nodes_[n]; }
  [[nodiscard]] std::size_t num_nodes() const { return nodes_.size(); }
  [[nodiscard]] std::size_t total_states() const { return total_states_; }
  [[nodiscard]] std::size_t memory_bytes() const;
  [[nodiscard]] WindowMode mode() const { return mode_; }
  /// The node of a subformula object of the formula the monitor was built from.
  [[nodiscard]] std::uint32_t node_of(const logic::Formula& f) const {
    const auto it = formula_nodes_.find(&f);
    if (it == formula_nodes_.end())
      throw std::invalid_argument("OnlineMonitor: not a subformula of the monitored formula");
    return it->second;
  }

  /// Formulas nested deeper than this are rejected (the construction recurses over the tree;
  /// the parser's own limit is far lower).
  static constexpr std::size_t kMaxDepth = 5000;

  /// δ of subformula `n` from `state` on the (global) letter: a state id, kDone or kFailed.
  std::uint32_t step(std::uint32_t n, std::uint32_t state, logic::Letter letter);
  /// The same without memoising the result: for the root, whose transitions the DFA construction
  /// asks for exactly once each.
  std::uint32_t step_once(std::uint32_t n, std::uint32_t state, logic::Letter letter) {
    return compute(n, state, letter);
  }

  /// C_x ≤ C_y on every continuation (completion times, failure = ∞), by structure.
  [[nodiscard]] bool no_later(std::uint32_t n, std::uint32_t x, std::uint32_t y) const;
  /// C_y < ∞ ⇒ C_x = C_y on every continuation, by structure (implies no_later).
  [[nodiscard]] bool same_when_completes(std::uint32_t n, std::uint32_t x, std::uint32_t y) const;

  /// Human-readable rendering of a state (tests, debugging).
  [[nodiscard]] std::string describe(std::uint32_t n, std::uint32_t state) const;

 private:
  std::uint32_t build(const logic::Formula& f, const std::vector<std::string>& propositions,
                      std::size_t depth);
  std::uint32_t compute(std::uint32_t n, std::uint32_t state, logic::Letter letter);
  /// Interns a running state; kFailed when it can never complete (lower bound ∞).
  std::uint32_t intern(std::uint32_t n, std::span<const std::uint32_t> key, bool fresh = false);
  [[nodiscard]] std::uint32_t lower_bound(std::uint32_t n, std::span<const std::uint32_t> key) const;
  [[nodiscard]] std::uint32_t local_letter(const Node& nd, logic::Letter letter) const;
  /// Reduces the attempts next[first..] of a window over `child` to an antichain under no_later.
  void antichain(std::uint32_t child, std::vector<std::uint32_t>& next, std::size_t first);
  [[nodiscard]] std::uint8_t state_flags(std::uint32_t n, std::span<const std::uint32_t> key) const;
  [[nodiscard]] bool single(std::uint32_t n, std::uint32_t state) const {
    return (nodes_[n].flags[state] & kSingle) != 0;
  }

  // Lists of single attempts of Within node `n` (see the file comment).
  struct CellStep {
    bool done = false;         ///< some attempt of the list completes on the letter
    std::uint32_t singles = 0;  ///< the stepped single attempts (a list)
    std::uint32_t others = 0;   ///< stepped attempts that are no longer single (a list, any order)
  };
  [[nodiscard]] std::uint32_t head(std::uint32_t n, std::uint32_t cell) const {
    return nodes_[n].cells.get(cell)[0];
  }
  [[nodiscard]] std::uint32_t tail(std::uint32_t n, std::uint32_t cell) const {
    return nodes_[n].cells.get(cell)[1];
  }
  std::uint32_t cons(std::uint32_t n, std::uint32_t head, std::uint32_t tail);
  /// The sorted list `list` with `x` added (unchanged if present). O(position of x).
  std::uint32_t insert(std::uint32_t n, std::uint32_t list, std::uint32_t x);
  /// `list` without the attempts needing more than `left` letters. O(position of the last one).
  std::uint32_t filter(std::uint32_t n, std::uint32_t list, std::uint32_t left);
  /// Every attempt of `list` stepped on `letter`, memoised per cell.
  CellStep step_cells(std::uint32_t n, std::uint32_t list, logic::Letter letter);
  /// Every element of sorted list `b` is in sorted list `a`.
  [[nodiscard]] bool cells_subset(std::uint32_t n, std::uint32_t a, std::uint32_t b) const;
  void render_cells(std::uint32_t n, std::uint32_t list, std::string& s, bool& first) const;
  [[nodiscard]] std::uint64_t domination_class(std::uint32_t n, std::uint32_t x) const;
  [[nodiscard]] std::uint64_t same_class(std::uint32_t n, std::uint32_t x) const;
  /// Counts work toward max_work_.
  void work(std::size_t units);
  /// Counts the memo entries of a new state or cell of node `n` toward max_memo_entries_.
  void count_memo(std::uint32_t n);

  std::vector<Node> nodes_;
  std::uint32_t root_ = 0;
  WindowMode mode_;
  std::size_t max_states_;
  std::size_t total_states_ = 0;
  std::size_t max_memo_entries_;
  std::size_t memo_entries_ = 0;
  std::unordered_map<const logic::Formula*, std::uint32_t> formula_nodes_;
  struct Scratch {
    std::vector<std::uint32_t> next, path;
  };
  std::deque<Scratch> scratch_;  ///< per Within depth (deque: stable refs)
  std::size_t depth_ = 0;
  std::size_t max_work_;
  std::size_t work_ = 0;
  std::vector<char> drop_;  ///< used only after all child steps of a Within
  std::vector<std::pair<std::uint64_t, std::size_t>> order_;  ///< antichain: (class, index)
  std::vector<std::size_t> alive_;                            ///< antichain: survivors of a class
};

}  // namespace twtlkit::automata::detail
