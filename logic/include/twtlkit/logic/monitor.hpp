#pragma once
// The direct semantics monitor of TWTL over finite words — the oracle for the automata.
//
// Reading of the TCS 2017 semantics (Vasile, Aksaray, Belta, Def. 3.2) used throughout twtlkit:
// a formula started at step t *completes* at the earliest step at which it is satisfied,
//   H^d s        at t+d, if s holds at every step t … t+d (¬s: s holds at none of them);
//   [φ]^[a,b]    at the earliest completion c ≤ t+b of an attempt of φ started at ANY step
//                s ∈ [t+a, t+b] (every start counts: an attempt failing at u does not stop a
//                new one from starting at u);
//   φ1 · φ2      at the completion of φ2 started the step after φ1's earliest completion;
//   φ1 ∧ φ2      at the later, φ1 ∨ φ2 at the earlier of the two completions;
//   true = H^0 true completes at t; false never completes.
// A word w satisfies φ when φ started at 0 completes within w. Completion at c depends only on
// w[0..c] (causality), and at relaxation 0 a formula started at t completes by t + ‖φ‖ or never.
//
// The monitor is a plain memoized recursion over (node, start step), written for obvious
// correctness, not speed: O(|φ| · |w| · W) time and O(|φ| · |w|) memory, W the widest window.
// A Negation node (only buildable in code; the parser rejects it) makes these functions throw
// std::invalid_argument, as does a proposition of φ missing from `props` or at bit ≥ 32.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "twtlkit/logic/formula.hpp"
#include "twtlkit/logic/letter.hpp"

namespace twtlkit::logic {

/// How windows are read. Every window [a,b] of φ is read as [a, b + relaxation] (the uniform
/// temporal relaxation φ(τ) with τ_w = relaxation for all w; a negative value tightens, and a
/// window with b + relaxation < a is empty: it never completes), or as [a, ∞) when `unbounded`
/// (then `relaxation` is ignored).
struct MonitorOptions {
  std::int64_t relaxation = 0;
  bool unbounded = false;
};

/// The earliest step at which φ started at `start` completes in `word` (letters over `props`:
/// bit i of a letter = props[i] holds), or nullopt when it does not complete within the word.
[[nodiscard]] std::optional<std::size_t> earliest_completion(const Formula& f,
                                                             const std::vector<std::string>& props,
                                                             std::span<const Letter> word,
                                                             std::size_t start = 0,
                                                             const MonitorOptions& options = {});

/// word ⊨ φ: φ started at 0 completes within the word (so a longer word with this prefix also
/// satisfies φ). Same cost as earliest_completion.
[[nodiscard]] bool satisfies(const Formula& f, const std::vector<std::string>& props,
                             std::span<const Letter> word);

enum class Verdict { Satisfied, Violated, Undecided };

struct MonitorResult {
  Verdict verdict = Verdict::Undecided;
  /// Satisfied: the completion step. Violated: the index of the letter after which no
  /// continuation can satisfy φ any more, or nullopt when φ is unsatisfiable before any letter is
  /// read (e.g. `false`). Undecided: nullopt.
  std::optional<std::size_t> decided_at;
};

/// Online verdict of φ started at 0 on a finite prefix.
/// Satisfied is exact (at the earliest completion). Violated is sound: it is reported at step k
/// only if no continuation of word[0..k] satisfies φ. It is decided by a 3-valued evaluation that
/// treats every letter after k as "unknown, every literal true" (optimistic) — valid because
/// making literals true never delays a completion that a real continuation achieves — and is
/// exact (k is the first such step) when no proposition occurs both negated and non-negated in
/// φ, since the optimistic letter is then a real letter. Otherwise the reported step may come
/// later than the first one, but never later than ‖φ‖ (all relevant letters known).
/// Only the first ‖φ‖ + 1 letters are read. Cost: O(log ‖φ‖) evaluations (bisection over the
/// decision step), each O(|φ| · ‖φ‖ · W).
[[nodiscard]] MonitorResult monitor(const Formula& f, const std::vector<std::string>& props,
                                    std::span<const Letter> word);

/// True when no proposition occurs both negated and non-negated in φ: then monitor() reports a
/// violation at exactly the first step after which no continuation satisfies φ. O(|φ|).
[[nodiscard]] bool monitor_violation_is_exact(const Formula& f);

/// The smallest uniform relaxation at which every window is non-empty: max over windows of
/// (a − b), which is ≤ 0; 0 for a formula without windows.
[[nodiscard]] std::int64_t min_relaxation(const Formula& f);

/// Temporal relaxation of a word (TCS 2017 §5, PyTWTL's temporal_relaxation).
struct Relaxation {
  /// τ*: the least t ≥ min_relaxation(φ) such that the word satisfies φ(t), the uniformly
  /// relaxed formula (MonitorOptions{.relaxation = t}).
  std::int64_t max = 0;
  /// Indexed like logic::windows(φ) (pre-order): the largest lateness c − (t + b_w) over the
  /// instances of window w (started at t, completed at c) that the earliest-completion witness of
  /// φ(τ*) uses; nullopt when the witness uses no instance of w (e.g. the other side of a `|`).
  /// Each value is ≤ max. The witness picks, at a `|`, the earlier side (the left on a tie), and
  /// in a window the smallest start whose attempt completes earliest.
  std::vector<std::optional<std::int64_t>> per_window;
};

/// True when satisfaction of φ(t) is upward closed in t for every word (φ(t) holds ⇒ φ(t')
/// holds for all t' ≥ t): a syntactic sufficient condition — the first operand of every
/// concatenation is built from holds, ∧, · and windows over window-free operands, without ∨.
/// All paper formulas (Table 2, Fig. 2) qualify. O(|φ|²) worst case.
[[nodiscard]] bool relaxation_monotone(const Formula& f);

/// The temporal relaxation of `word` for φ, or nullopt when no φ(t) is satisfied.
/// Satisfaction is NOT monotone in t in general: a relaxed window can make a subformula complete
/// earlier and so start the next part of a concatenation too early, e.g.
///   ([H^0 a]^[0,0] | H^3 b) * H^0 c  on {b},{a,b},{b},{b},{c}: holds at t = 0, at no t ≥ 1;
///   [H^0 b & [H^0 !a]^[2,2]]^[3,7] * H^0 a also has words that hold at t = 0 and not at 1.
/// So τ* is found by bisection over [min_relaxation(φ), |w|] when relaxation_monotone(φ), and by
/// a linear scan otherwise (from t = |w| on, φ(t) reads the word exactly like the unbounded
/// relaxation [a, ∞)). When relaxation_monotone(φ) (checked by property test):
/// "satisfies(φ) ⇔ max ≤ 0", "φ(t) holds for every t ≥ max", "a relaxation exists ⇔ the
/// unbounded relaxation holds", and max = the largest per-window lateness whenever
/// max > min_relaxation(φ). For every φ: satisfies(φ) ⇒ max ≤ 0, and the unbounded relaxation
/// holding ⇒ a relaxation exists. Each evaluation reads only the first ‖φ(t)‖ + 1 letters.
/// Cost: O(log |w|) evaluations when monotone, O(|w|) otherwise.
[[nodiscard]] std::optional<Relaxation> temporal_relaxation(const Formula& f,
                                                            const std::vector<std::string>& props,
                                                            std::span<const Letter> word);

}  // namespace twtlkit::logic
