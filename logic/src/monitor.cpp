#include "twtlkit/logic/monitor.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>
#include <variant>

namespace twtlkit::logic {

namespace {

/// Relaxations beyond ±2^32 read every word (shorter than 2^32 letters) like ±2^32 do — all
/// windows reach past the end, or all are empty — so clamping keeps the 64-bit bound arithmetic
/// (at most 10^5 nodes) free of overflow.
MonitorOptions clamped(MonitorOptions o) {
  constexpr std::int64_t kLimit = std::int64_t{1} << 32;
  o.relaxation = std::clamp(o.relaxation, -kLimit, kLimit);
  return o;
}

/// Memoized evaluation of "earliest completion of node started at t" over a word of `length`
/// positions, of which the first `known` are the given letters and the rest are unknown
/// (every literal true there: the optimistic reading monitor() uses to decide violations).
class Evaluator {
 public:
  Evaluator(const std::vector<std::string>& props, std::span<const Letter> word, std::size_t known,
            std::size_t length, MonitorOptions options)
      : word_(word), known_(known), length_(length), options_(clamped(options)) {
    for (std::size_t i = 0; i < props.size(); ++i) bits_.emplace(props[i], i);
  }

  static constexpr std::int64_t kNone = -1;
  static constexpr std::int64_t kUnset = -2;

  /// Earliest completion step of `f` started at `t`, or kNone.
  std::int64_t completion(const Formula& f, std::size_t t) {
    if (t >= length_) return kNone;
    auto& row = memo_[&f];
    if (row.empty()) row.assign(length_, kUnset);
    if (row[t] != kUnset) return row[t];
    const std::int64_t result = compute(f, t);
    // `row` may have been invalidated by insertions during compute(); look it up again.
    memo_[&f][t] = result;
    return result;
  }

  /// Inclusive deadline of window `w` started at t (kNone: the window is empty).
  std::int64_t deadline(const Within& w, std::size_t t) const {
    if (options_.unbounded) return static_cast<std::int64_t>(length_) - 1;
    const std::int64_t hi = static_cast<std::int64_t>(w.hi) + options_.relaxation;
    if (hi < static_cast<std::int64_t>(w.lo)) return kNone;
    return static_cast<std::int64_t>(t) + hi;
  }

  /// The smallest start s of window `w` (started at t) whose attempt completes at `c`.
  std::size_t witness_start(const Within& w, std::size_t t, std::int64_t c) {
    for (std::size_t s = t + w.lo; static_cast<std::int64_t>(s) <= c; ++s)
      if (completion(*w.operand, s) == c) return s;
    throw std::logic_error("monitor: no witness start for a completed window");
  }

 private:
  /// Bit of the hold's proposition (looked up once per hold evaluation, not per letter).
  std::size_t bit_of(const Hold& h) const {
    const auto it = bits_.find(*h.proposition);
    if (it == bits_.end())
      throw std::invalid_argument("monitor: proposition '" + *h.proposition +
                                  "' of the formula is missing from the proposition list");
    if (it->second >= 32)
      throw std::invalid_argument("monitor: proposition '" + *h.proposition +
                                  "' has bit index >= 32, beyond a Letter");
    return it->second;
  }

  /// Whether the hold's literal holds at position i; `bit` = bit_of(h) for a proposition.
  bool literal(const Hold& h, std::size_t bit, std::size_t i) const {
    if (!h.proposition) return !h.negated;  // the constant true (or, negated, false)
    if (i >= known_) return true;           // unknown letter: optimistic
    return holds(word_[i], bit) != h.negated;
  }

  std::int64_t compute(const Formula& f, std::size_t t) {
    if (const auto* h = std::get_if<Hold>(&f.node)) {
      if (t + h->duration >= length_) return kNone;
      const std::size_t bit = h->proposition ? bit_of(*h) : 0;
      for (std::size_t i = t; i <= t + h->duration; ++i)
        if (!literal(*h, bit, i)) return kNone;
      return static_cast<std::int64_t>(t + h->duration);
    }
    if (const auto* c = std::get_if<Conjunction>(&f.node)) {
      const std::int64_t l = completion(*c->lhs, t);
      if (l == kNone) return kNone;
      const std::int64_t r = completion(*c->rhs, t);
      if (r == kNone) return kNone;
      return std::max(l, r);
    }
    if (const auto* d = std::get_if<Disjunction>(&f.node)) {
      const std::int64_t l = completion(*d->lhs, t);
      const std::int64_t r = completion(*d->rhs, t);
      if (l == kNone) return r;
      if (r == kNone) return l;
      return std::min(l, r);
    }
    if (const auto* k = std::get_if<Concatenation>(&f.node)) {
      const std::int64_t first = completion(*k->first, t);
      if (first == kNone) return kNone;
      return completion(*k->second, static_cast<std::size_t>(first) + 1);
    }
    if (const auto* w = std::get_if<Within>(&f.node)) {
      const std::int64_t last = deadline(*w, t);
      if (last == kNone) return kNone;
      std::int64_t best = kNone;
      // Every start s in [t+a, deadline] is an attempt; an attempt completes no earlier than s,
      // so once s passes the best completion found no later start can improve it.
      for (std::size_t s = t + w->lo; static_cast<std::int64_t>(s) <= last && s < length_; ++s) {
        if (best != kNone && static_cast<std::int64_t>(s) > best) break;
        const std::int64_t c = completion(*w->operand, s);
        if (c != kNone && c <= last && (best == kNone || c < best)) best = c;
      }
      return best;
    }
    throw std::invalid_argument(
        "monitor: general negation of a non-atomic formula is not supported (only negated "
        "atoms H^d !p)");
  }

  std::span<const Letter> word_;
  std::size_t known_;
  std::size_t length_;
  MonitorOptions options_;
  std::unordered_map<std::string, std::size_t> bits_;
  std::unordered_map<const Formula*, std::vector<std::int64_t>> memo_;
};

/// Time bound of φ(t): every window's b read as b + t (at least a), so φ(t) started at 0
/// completes by this step or never.
std::int64_t relaxed_time_bound(const Formula& f, std::int64_t t) {
  if (const auto* h = std::get_if<Hold>(&f.node)) return h->duration;
  if (const auto* x = std::get_if<Conjunction>(&f.node))
    return std::max(relaxed_time_bound(*x->lhs, t), relaxed_time_bound(*x->rhs, t));
  if (const auto* x = std::get_if<Disjunction>(&f.node))
    return std::max(relaxed_time_bound(*x->lhs, t), relaxed_time_bound(*x->rhs, t));
  if (const auto* x = std::get_if<Concatenation>(&f.node))
    return relaxed_time_bound(*x->first, t) + relaxed_time_bound(*x->second, t) + 1;
  if (const auto* x = std::get_if<Within>(&f.node))
    return std::max<std::int64_t>(x->lo, static_cast<std::int64_t>(x->hi) + t);
  return relaxed_time_bound(*std::get<Negation>(f.node).operand, t);
}

std::optional<std::size_t> to_optional(std::int64_t c) {
  if (c < 0) return std::nullopt;
  return static_cast<std::size_t>(c);
}

/// Number of Within nodes in each subtree (pre-order indexing of windows without relying on
/// node identity, so shared subtrees are indexed like logic::windows does).
std::size_t window_count(const Formula& f) { return windows(f).size(); }

/// Walks the earliest-completion witness of `f` started at t (which completes), recording the
/// lateness of each window instance at its pre-order index `first_window`.
void walk_witness(Evaluator& ev, const Formula& f, std::size_t t, std::size_t first_window,
                  std::vector<std::optional<std::int64_t>>& lateness) {
  const std::int64_t c = ev.completion(f, t);
  if (c < 0) throw std::logic_error("monitor: witness walk reached a non-completing subformula");
  if (std::holds_alternative<Hold>(f.node)) return;
  if (const auto* x = std::get_if<Conjunction>(&f.node)) {
    walk_witness(ev, *x->lhs, t, first_window, lateness);
    walk_witness(ev, *x->rhs, t, first_window + window_count(*x->lhs), lateness);
    return;
  }
  if (const auto* x = std::get_if<Disjunction>(&f.node)) {
    if (ev.completion(*x->lhs, t) == c)
      walk_witness(ev, *x->lhs, t, first_window, lateness);
    else
      walk_witness(ev, *x->rhs, t, first_window + window_count(*x->lhs), lateness);
    return;
  }
  if (const auto* x = std::get_if<Concatenation>(&f.node)) {
    const std::int64_t c1 = ev.completion(*x->first, t);
    walk_witness(ev, *x->first, t, first_window, lateness);
    walk_witness(ev, *x->second, static_cast<std::size_t>(c1) + 1,
                 first_window + window_count(*x->first), lateness);
    return;
  }
  if (const auto* x = std::get_if<Within>(&f.node)) {
    const std::int64_t late = c - (static_cast<std::int64_t>(t) + static_cast<std::int64_t>(x->hi));
    auto& slot = lateness[first_window];
    slot = slot ? std::max(*slot, late) : late;
    walk_witness(ev, *x->operand, ev.witness_start(*x, t, c), first_window + 1, lateness);
    return;
  }
  throw std::invalid_argument("monitor: general negation is not supported");
}

}  // namespace

bool monitor_violation_is_exact(const Formula& f) {
  std::unordered_map<std::string, int> polarity;  // bit 0: positive, bit 1: negative
  bool mixed = false;
  auto visit = [&](auto&& self, const Formula& g) -> void {
    if (const auto* h = std::get_if<Hold>(&g.node)) {
      if (h->proposition) {
        int& p = polarity[*h->proposition];
        p |= h->negated ? 2 : 1;
        if (p == 3) mixed = true;
      }
    } else if (const auto* n = std::get_if<Negation>(&g.node)) {
      self(self, *n->operand);
    } else if (const auto* c = std::get_if<Conjunction>(&g.node)) {
      self(self, *c->lhs);
      self(self, *c->rhs);
    } else if (const auto* d = std::get_if<Disjunction>(&g.node)) {
      self(self, *d->lhs);
      self(self, *d->rhs);
    } else if (const auto* k = std::get_if<Concatenation>(&g.node)) {
      self(self, *k->first);
      self(self, *k->second);
    } else if (const auto* w = std::get_if<Within>(&g.node)) {
      self(self, *w->operand);
    }
  };
  visit(visit, f);
  return !mixed;
}

std::optional<std::size_t> earliest_completion(const Formula& f,
                                               const std::vector<std::string>& props,
                                               std::span<const Letter> word, std::size_t start,
                                               const MonitorOptions& options) {
  // φ(t) started at `start` completes by start + ‖φ(t)‖ or never: later letters are irrelevant.
  std::size_t length = word.size();
  if (!options.unbounded) {
    const auto bound =
        static_cast<std::uint64_t>(relaxed_time_bound(f, clamped(options).relaxation));
    if (start < length && bound < length - start)
      length = start + static_cast<std::size_t>(bound) + 1;
  }
  const auto relevant = word.first(length);
  Evaluator ev(props, relevant, relevant.size(), relevant.size(), options);
  return to_optional(ev.completion(f, start));
}

bool satisfies(const Formula& f, const std::vector<std::string>& props,
               std::span<const Letter> word) {
  return earliest_completion(f, props, word).has_value();
}

MonitorResult monitor(const Formula& f, const std::vector<std::string>& props,
                      std::span<const Letter> word) {
  // Started at 0 with relaxation 0, φ completes by ‖φ‖ or never, so only the first ‖φ‖ + 1
  // letters matter (this keeps long traces cheap).
  const std::size_t horizon = static_cast<std::size_t>(time_bound(f)) + 1;
  const auto relevant = word.first(std::min(word.size(), horizon));
  if (const auto c = earliest_completion(f, props, relevant))
    return MonitorResult{Verdict::Satisfied, c};
  {
    Evaluator ev(props, relevant, 0, horizon, {});
    if (ev.completion(f, 0) < 0) return MonitorResult{Verdict::Violated, std::nullopt};
  }
  // dead(k): the optimistic evaluation with letters 0..k known finds no completion (sound: no
  // continuation of word[0..k] satisfies φ). Without mixed polarity dead is exact, hence monotone
  // in k, and bisection finds the first dead step; otherwise bisection still returns a dead step
  // (sound, possibly not the first). Once all ‖φ‖ + 1 relevant letters are known the evaluation
  // is exact, so a word that long is decided by k = ‖φ‖ at the latest. O(log ‖φ‖) evaluations.
  auto dead = [&](std::size_t k) {
    Evaluator ev(props, relevant, k + 1, horizon, {});
    return ev.completion(f, 0) < 0;
  };
  if (relevant.empty() || !dead(relevant.size() - 1))
    return MonitorResult{Verdict::Undecided, std::nullopt};
  std::size_t lo = 0, hi = relevant.size() - 1;  // invariant: dead(hi)
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (dead(mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  return MonitorResult{Verdict::Violated, hi};
}

std::int64_t min_relaxation(const Formula& f) {
  const auto ws = windows(f);
  if (ws.empty()) return 0;
  std::int64_t t =
      static_cast<std::int64_t>(ws.front()->lo) - static_cast<std::int64_t>(ws.front()->hi);
  for (const Within* w : ws)
    t = std::max(t, static_cast<std::int64_t>(w->lo) - static_cast<std::int64_t>(w->hi));
  return t;
}

namespace {

bool has_window(const Formula& f) { return !windows(f).empty(); }

/// "Value-stable": if φ(r) started at t completes at c, φ(r') completes at c too for every
/// r' ≥ r. Holds for holds, ∧ and · of value-stable formulas, and windows over window-free
/// operands (a larger window only adds later starts and later completions).
bool value_stable(const Formula& f) {
  if (std::holds_alternative<Hold>(f.node)) return true;
  if (const auto* x = std::get_if<Conjunction>(&f.node))
    return value_stable(*x->lhs) && value_stable(*x->rhs);
  if (const auto* x = std::get_if<Concatenation>(&f.node))
    return value_stable(*x->first) && value_stable(*x->second);
  if (const auto* x = std::get_if<Within>(&f.node)) return !has_window(*x->operand);
  return false;  // ∨: a side that did not complete may complete earlier; ¬: unsupported
}

}  // namespace

bool relaxation_monotone(const Formula& f) {
  // Completing at r implies completing no later at r' ≥ r: holds for holds, and is kept by ∧, ∨
  // and windows; a concatenation keeps it when its first part is value-stable (otherwise an
  // earlier first completion may start the second part where it fails).
  if (std::holds_alternative<Hold>(f.node)) return true;
  if (const auto* x = std::get_if<Conjunction>(&f.node))
    return relaxation_monotone(*x->lhs) && relaxation_monotone(*x->rhs);
  if (const auto* x = std::get_if<Disjunction>(&f.node))
    return relaxation_monotone(*x->lhs) && relaxation_monotone(*x->rhs);
  if (const auto* x = std::get_if<Concatenation>(&f.node))
    return value_stable(*x->first) && relaxation_monotone(*x->second);
  if (const auto* x = std::get_if<Within>(&f.node)) return relaxation_monotone(*x->operand);
  return false;
}

std::optional<Relaxation> temporal_relaxation(const Formula& f,
                                              const std::vector<std::string>& props,
                                              std::span<const Letter> word) {
  const std::int64_t lowest = min_relaxation(f);
  // At t ≥ |w| every window started inside the word reaches past its end: φ(t) reads the word
  // exactly as the unbounded relaxation, so larger t need not be tried.
  const std::int64_t highest = std::max(lowest, static_cast<std::int64_t>(word.size()));
  auto evaluate_at = [&](std::int64_t t, auto&& use) {
    MonitorOptions options;
    options.relaxation = t;
    const auto bound = static_cast<std::size_t>(relaxed_time_bound(f, t));
    const auto relevant = word.first(bound < word.size() ? bound + 1 : word.size());
    Evaluator ev(props, relevant, relevant.size(), relevant.size(), options);
    return use(ev);
  };
  auto holds_at = [&](std::int64_t t) {
    return evaluate_at(t, [&](Evaluator& ev) { return ev.completion(f, 0) >= 0; });
  };
  std::optional<std::int64_t> least;
  if (relaxation_monotone(f)) {
    // Upward closed in t: bisect for the least t in [lowest, highest].
    if (holds_at(highest)) {
      std::int64_t lo = lowest, hi = highest;  // invariant: holds_at(hi)
      while (lo < hi) {
        const std::int64_t mid = lo + (hi - lo) / 2;
        if (holds_at(mid))
          hi = mid;
        else
          lo = mid + 1;
      }
      least = hi;
    }
  } else {
    for (std::int64_t t = lowest; t <= highest && !least; ++t)
      if (holds_at(t)) least = t;
  }
  if (!least) return std::nullopt;
  return evaluate_at(*least, [&](Evaluator& ev) {
    Relaxation r;
    r.max = *least;
    r.per_window.assign(window_count(f), std::nullopt);
    walk_witness(ev, f, 0, 0, r.per_window);
    return std::optional<Relaxation>(std::move(r));
  });
}

}  // namespace twtlkit::logic
