#include "monitor.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "twtlkit/automata/construct.hpp"

namespace twtlkit::automata::detail {

namespace {

std::uint32_t sat_add(std::uint32_t a, std::uint32_t b) {
  if (a == kInf || b == kInf) return kInf;
  const std::uint64_t s = std::uint64_t{a} + b;
  return s >= kInf ? kInf : static_cast<std::uint32_t>(s);
}

void merge_bits(std::vector<std::uint8_t>& into, const std::vector<std::uint8_t>& from) {
  std::vector<std::uint8_t> out;
  std::set_union(into.begin(), into.end(), from.begin(), from.end(), std::back_inserter(out));
  into = std::move(out);
}

}  // namespace

OnlineMonitor::OnlineMonitor(const logic::Formula& f, const std::vector<std::string>& propositions,
                             WindowMode mode, std::size_t max_states,
                             std::size_t max_memo_entries, std::size_t max_work)
    : mode_(mode),
      max_states_(max_states),
      max_memo_entries_(max_memo_entries),
      max_work_(max_work) {
  root_ = build(f, propositions, 1);
}

std::uint32_t OnlineMonitor::build(const logic::Formula& f,
                                   const std::vector<std::string>& propositions,
                                   std::size_t depth) {
  if (const auto it = formula_nodes_.find(&f); it != formula_nodes_.end()) return it->second;
  if (depth > kMaxDepth)
    throw std::invalid_argument("to_dfa: the formula is nested deeper than " +
                                std::to_string(kMaxDepth) + " levels");
  Node nd;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, logic::Hold>) {
          nd.kind = Kind::Hold;
          nd.duration = x.duration;
          nd.negated = x.negated;
          if (x.proposition) {
            const auto bit = logic::proposition_bit(propositions, *x.proposition);
            if (!bit)
              throw std::invalid_argument("to_dfa: proposition '" + *x.proposition +
                                          "' is not in the proposition list");
            nd.bit = static_cast<int>(*bit);
            nd.bits = {static_cast<std::uint8_t>(*bit)};
          }
          // H^d ¬true never completes; everything else needs d+1 letters.
          nd.min_letters = (!x.proposition && x.negated) ? kInf : sat_add(x.duration, 1);
        } else if constexpr (std::is_same_v<T, logic::Negation>) {
          throw std::invalid_argument(
              "to_dfa: negation of a non-atomic subformula is not supported (only H^d !p); "
              "rewrite the formula without it");
        } else if constexpr (std::is_same_v<T, logic::Within>) {
          nd.kind = Kind::Within;
          nd.lhs = build(*x.operand, propositions, depth + 1);
          nd.lo = x.lo;
          nd.hi = x.hi;
          if (x.lo > x.hi)
            throw std::invalid_argument("to_dfa: window [" + std::to_string(x.lo) + "," +
                                        std::to_string(x.hi) + "] has a > b");
          const Node& c = nodes_[nd.lhs];
          nd.bits = c.bits;
          const std::uint32_t m = sat_add(x.lo, c.min_letters);
          // A fresh attempt started at a needs min_letters letters: it fits iff a + m - 1 ≤ b.
          nd.min_letters = (mode_ == WindowMode::Unbounded || m == kInf || m - 1 <= x.hi) ? m : kInf;
        } else if constexpr (std::is_same_v<T, logic::Concatenation>) {
          // Concatenation is associative, so a chain φ1 · φ2 · … · φk becomes one node with k
          // phases; nested binary nodes would carry every earlier phase's states at each level
          // (quadratic in k).
          nd.kind = Kind::Concat;
          std::vector<const logic::Formula*> pending{&f};
          while (!pending.empty()) {
            const logic::Formula* g = pending.back();
            pending.pop_back();
            if (const auto* cat = std::get_if<logic::Concatenation>(&g->node)) {
              pending.push_back(cat->second.get());
              pending.push_back(cat->first.get());
            } else {
              nd.parts.push_back(build(*g, propositions, depth + 1));
            }
          }
          nd.rest_min.assign(nd.parts.size(), 0);
          for (std::size_t i = nd.parts.size() - 1; i > 0; --i)
            nd.rest_min[i - 1] = sat_add(nd.rest_min[i], nodes_[nd.parts[i]].min_letters);
          nd.min_letters = sat_add(nodes_[nd.parts[0]].min_letters, nd.rest_min[0]);
          for (const std::uint32_t p : nd.parts) merge_bits(nd.bits, nodes_[p].bits);
        } else {
          nd.kind = std::is_same_v<T, logic::Conjunction> ? Kind::And : Kind::Or;
          nd.lhs = build(*x.lhs, propositions, depth + 1);
          nd.rhs = build(*x.rhs, propositions, depth + 1);
          const Node& a = nodes_[nd.lhs];
          const Node& b = nodes_[nd.rhs];
          nd.bits = a.bits;
          merge_bits(nd.bits, b.bits);
          if (nd.kind == Kind::And)
            nd.min_letters = std::max(a.min_letters, b.min_letters);
          else
            nd.min_letters = std::min(a.min_letters, b.min_letters);
        }
      },
      f.node);
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(std::move(nd));
  formula_nodes_.emplace(&f, id);
  // The not-yet-started state.
  Node& me = nodes_[id];
  std::vector<std::uint32_t> key;
  switch (me.kind) {
    case Kind::Hold: key = {sat_add(me.duration, 1)}; break;
    case Kind::Concat: key = {0, nodes_[me.parts[0]].fresh}; break;
    case Kind::And:
    case Kind::Or: key = {nodes_[me.lhs].fresh, nodes_[me.rhs].fresh}; break;
    case Kind::Within:
      // Elapsed 0, no single attempts (the empty list, cell 0), no other attempts.
      me.cells.intern(std::vector<std::uint32_t>{kUnknown});
      me.cell_min_lb.push_back(kInf);
      me.cell_max_lb.push_back(0);
      me.cell_memo.assign(std::size_t{1} << me.bits.size(), ~std::uint64_t{0});
      key = {0, 0};
      break;
  }
  me.fresh = intern(id, key, /*fresh=*/true);
  return id;
}

std::size_t OnlineMonitor::memory_bytes() const {
  std::size_t bytes = nodes_.capacity() * sizeof(Node);
  for (const Node& nd : nodes_)
    bytes += nd.states.memory_bytes() + (nd.lb.capacity() + nd.memo.capacity()) * 4 +
             nd.flags.capacity() + nd.cells.memory_bytes() +
             (nd.cell_min_lb.capacity() + nd.cell_max_lb.capacity()) * 4 +
             nd.cell_memo.capacity() * 8;
  return bytes;
}

std::uint32_t OnlineMonitor::local_letter(const Node& nd, logic::Letter letter) const {
  std::uint32_t local = 0;
  for (std::size_t i = 0; i < nd.bits.size(); ++i) local |= ((letter >> nd.bits[i]) & 1u) << i;
  return local;
}

std::uint32_t OnlineMonitor::lower_bound(std::uint32_t n,
                                         std::span<const std::uint32_t> key) const {
  const Node& nd = nodes_[n];
  switch (nd.kind) {
    case Kind::Hold: return nd.min_letters == kInf ? kInf : key[0];
    case Kind::Concat: return sat_add(nodes_[nd.parts[key[0]]].lb[key[1]], nd.rest_min[key[0]]);
    case Kind::And: {
      std::uint32_t r = 0;
      if (key[0] != kDone) r = std::max(r, nodes_[nd.lhs].lb[key[0]]);
      if (key[1] != kDone) r = std::max(r, nodes_[nd.rhs].lb[key[1]]);
      return r;
    }
    case Kind::Or: {
      std::uint32_t r = kInf;
      if (key[0] != kFailed) r = std::min(r, nodes_[nd.lhs].lb[key[0]]);
      if (key[1] != kFailed) r = std::min(r, nodes_[nd.rhs].lb[key[1]]);
      return r;
    }
    case Kind::Within: {
      const Node& c = nodes_[nd.lhs];
      const std::uint32_t e = key[0];
      std::uint32_t r = nd.cell_min_lb[key[1]];
      for (std::size_t i = 2; i < key.size(); ++i) r = std::min(r, c.lb[key[i]]);
      if (c.min_letters != kInf) {
        const std::uint32_t start = std::max(nd.lo, e);
        const std::uint32_t need = sat_add(start - e, c.min_letters);
        // The attempt started at relative step `start` uses letters start … start+min-1 ≤ b.
        if (mode_ == WindowMode::Unbounded ||
            (need != kInf && std::uint64_t{start} + c.min_letters - 1 <= nd.hi))
          r = std::min(r, need);
      }
      return r;
    }
  }
  return kInf;
}

std::uint32_t OnlineMonitor::intern(std::uint32_t n, std::span<const std::uint32_t> key,
                                    bool fresh) {
  const std::uint32_t lb = lower_bound(n, key);
  if (lb == kInf && !fresh) return kFailed;
  Node& nd = nodes_[n];
  const auto [id, inserted] = nd.states.intern(key);
  work(key.size());
  if (inserted) {
    if (++total_states_ > max_states_)
      throw SizeLimitExceeded("to_dfa: more than " + std::to_string(max_states_) +
                                  " subformula monitor states (DfaOptions::max_monitor_states)",
                              total_states_, SizeLimit::MonitorStates);
    count_memo(n);
    nd.lb.push_back(lb);
    nd.flags.push_back(state_flags(n, key));
    nd.memo.resize(nd.memo.size() + (std::size_t{1} << nd.bits.size()), kUnknown);
  }
  return id;
}

std::uint32_t OnlineMonitor::step(std::uint32_t n, std::uint32_t state, logic::Letter letter) {
  const Node& nd = nodes_[n];
  const std::size_t idx = (std::size_t{state} << nd.bits.size()) + local_letter(nd, letter);
  if (const std::uint32_t r = nd.memo[idx]; r != kUnknown) return r;
  const std::uint32_t r = compute(n, state, letter);
  nodes_[n].memo[idx] = r;  // memo may have grown while computing: index afresh
  return r;
}

std::uint32_t OnlineMonitor::compute(std::uint32_t n, std::uint32_t state, logic::Letter letter) {
  Node& nd = nodes_[n];
  const auto key = nd.states.get(state);
  switch (nd.kind) {
    case Kind::Hold: {
      bool ok = nd.bit < 0 || logic::holds(letter, static_cast<std::size_t>(nd.bit));
      if (nd.negated) ok = !ok;
      if (!ok) return kFailed;
      if (key[0] == 1) return kDone;
      const std::uint32_t k[1] = {key[0] - 1};
      return intern(n, k);
    }
    case Kind::Concat: {
      const std::uint32_t phase = key[0];
      const std::uint32_t r = step(nd.parts[phase], key[1], letter);
      if (r == kFailed) return kFailed;
      if (r != kDone) {
        const std::uint32_t k[2] = {phase, r};
        return intern(n, k);
      }
      if (phase + 1 == nd.parts.size()) return kDone;
      // The next part starts with the next letter, right after this one's earliest completion.
      const std::uint32_t k[2] = {phase + 1, nodes_[nd.parts[phase + 1]].fresh};
      return intern(n, k);
    }
    case Kind::And: {
      const std::uint32_t a = key[0] == kDone ? kDone : step(nd.lhs, key[0], letter);
      if (a == kFailed) return kFailed;
      const std::uint32_t b = key[1] == kDone ? kDone : step(nd.rhs, key[1], letter);
      if (b == kFailed) return kFailed;
      if (a == kDone && b == kDone) return kDone;
      const std::uint32_t k[2] = {a, b};
      return intern(n, k);
    }
    case Kind::Or: {
      const std::uint32_t a = key[0] == kFailed ? kFailed : step(nd.lhs, key[0], letter);
      if (a == kDone) return kDone;
      const std::uint32_t b = key[1] == kFailed ? kFailed : step(nd.rhs, key[1], letter);
      if (b == kDone) return kDone;
      if (a == kFailed && b == kFailed) return kFailed;
      const std::uint32_t k[2] = {a, b};
      return intern(n, k);
    }
    case Kind::Within: {
      // key: elapsed e, the list of single attempts, the other attempts (increasing).
      const std::uint32_t e = key[0];
      const std::uint32_t child = nd.lhs;
      const bool bounded = mode_ == WindowMode::Bounded;
      // Scratch buffers per recursion depth (no allocation per transition once warmed up).
      if (depth_ == scratch_.size()) scratch_.emplace_back();
      std::vector<std::uint32_t>& next = scratch_[depth_].next;
      ++depth_;
      struct Leave {
        std::size_t& depth;
        ~Leave() { --depth; }
      } leave{depth_};
      const CellStep stepped = step_cells(n, key[1], letter);
      if (stepped.done) return kDone;
      std::uint32_t singles = stepped.singles;
      next.clear();
      next.push_back(0);  // elapsed, set below
      next.push_back(0);  // singles, set below
      for (std::uint32_t u = stepped.others; u != 0; u = tail(n, u)) next.push_back(head(n, u));
      // An attempt that is not single may become single (a chain moving on to a phase whose
      // states compare with no other), and so may the fresh attempt.
      const auto add = [&](std::uint32_t r) {
        if (single(child, r))
          singles = insert(n, singles, r);
        else
          next.push_back(r);
      };
      for (std::size_t i = 2; i < key.size(); ++i) {
        const std::uint32_t r = step(child, key[i], letter);
        if (r == kDone) return kDone;
        if (r != kFailed) add(r);
      }
      // Every step with e ≥ a starts a new attempt (if it can still fit before b).
      const std::uint32_t m = nodes_[child].min_letters;
      if (e >= nd.lo && m != kInf && (!bounded || std::uint64_t{e} + m - 1 <= nd.hi)) {
        const std::uint32_t r = step(child, nodes_[child].fresh, letter);
        if (r == kDone) return kDone;
        if (r != kFailed) add(r);
      }
      std::uint32_t e2 = e + 1;
      if (bounded) {
        if (e2 > nd.hi) return kFailed;
        // Drop attempts that need more letters than the window has left.
        const std::uint32_t left = nd.hi - e2 + 1;
        singles = filter(n, singles, left);
        const auto& lb = nodes_[child].lb;
        next.erase(std::remove_if(next.begin() + 2, next.end(),
                                  [&](std::uint32_t s) { return lb[s] > left; }),
                   next.end());
      } else {
        e2 = std::min(e2, nd.lo);
      }
      next[0] = e2;
      next[1] = singles;
      std::sort(next.begin() + 2, next.end());
      next.erase(std::unique(next.begin() + 2, next.end()), next.end());
      // Keep an antichain: only the earliest completion of an attempt matters to the window.
      // Single attempts are related to no other attempt, so only the others take part.
      if (next.size() > 3) antichain(child, next, 2);
      return intern(n, next);
    }
  }
  return kFailed;
}

std::uint8_t OnlineMonitor::state_flags(std::uint32_t n, std::span<const std::uint32_t> key) const {
  // By the structure of no_later / same_when_completes below: a hold or a disjunction is the
  // same-when-completes of itself only, a chain before its last phase is no later than another
  // state only if its part is the same-when-completes of the other's part.
  const Node& nd = nodes_[n];
  switch (nd.kind) {
    case Kind::Hold:
    case Kind::Or: return kExact;
    case Kind::Concat: {
      const std::uint8_t part = nodes_[nd.parts[key[0]]].flags[key[1]];
      const bool exact = (part & kExact) != 0;
      const bool last = key[0] + 1 == nd.parts.size();
      return static_cast<std::uint8_t>((exact ? kExact : 0) |
                                       ((last ? (part & kSingle) != 0 : exact) ? kSingle : 0));
    }
    case Kind::And:
    case Kind::Within: return 0;
  }
  return 0;
}

std::uint32_t OnlineMonitor::cons(std::uint32_t n, std::uint32_t head, std::uint32_t tail) {
  Node& nd = nodes_[n];
  const std::uint32_t key[2] = {head, tail};
  const auto [id, inserted] = nd.cells.intern(key);
  work(2);
  if (inserted) {
    const std::uint32_t lb = nodes_[nd.lhs].lb[head];
    nd.cell_min_lb.push_back(std::min(lb, nd.cell_min_lb[tail]));
    nd.cell_max_lb.push_back(std::max(lb, nd.cell_max_lb[tail]));
    count_memo(n);
    nd.cell_memo.resize(nd.cell_memo.size() + (std::size_t{1} << nd.bits.size()),
                        ~std::uint64_t{0});
  }
  return id;
}

std::uint32_t OnlineMonitor::insert(std::uint32_t n, std::uint32_t list, std::uint32_t x) {
  std::vector<std::uint32_t>& before = scratch_[depth_ - 1].path;
  const std::size_t base = before.size();
  std::uint32_t u = list;
  for (; u != 0 && head(n, u) < x; u = tail(n, u)) before.push_back(head(n, u));
  work(before.size() - base);
  if (u != 0 && head(n, u) == x) {
    before.resize(base);
    return list;
  }
  u = cons(n, x, u);
  while (before.size() > base) {
    u = cons(n, before.back(), u);
    before.pop_back();
  }
  return u;
}

std::uint32_t OnlineMonitor::filter(std::uint32_t n, std::uint32_t list, std::uint32_t left) {
  std::vector<std::uint32_t>& kept = scratch_[depth_ - 1].path;
  const std::size_t base = kept.size();
  const auto& lb = nodes_[nodes_[n].lhs].lb;
  std::uint32_t u = list;
  std::size_t walked = 0;
  // cell_max_lb of the empty list is 0 ≤ left, so this stops there at the latest.
  for (; nodes_[n].cell_max_lb[u] > left; u = tail(n, u), ++walked)
    if (lb[head(n, u)] <= left) kept.push_back(head(n, u));
  work(walked);
  while (kept.size() > base) {
    u = cons(n, kept.back(), u);
    kept.pop_back();
  }
  return u;
}

OnlineMonitor::CellStep OnlineMonitor::step_cells(std::uint32_t n, std::uint32_t list,
                                                  logic::Letter letter) {
  const auto pack = [](const CellStep& c) {
    return c.done ? (std::uint64_t{1} << 63)
                  : (std::uint64_t{c.singles} << 32) | std::uint64_t{c.others};
  };
  const auto unpack = [](std::uint64_t v) {
    return (v >> 63) != 0 ? CellStep{true, 0, 0}
                          : CellStep{false, static_cast<std::uint32_t>(v >> 32),
                                     static_cast<std::uint32_t>(v)};
  };
  const std::uint32_t child = nodes_[n].lhs;
  const std::uint32_t local = local_letter(nodes_[n], letter);
  const std::size_t shift = nodes_[n].bits.size();
  const auto memo = [&](std::uint32_t cell) -> std::uint64_t& {
    return nodes_[n].cell_memo[(std::size_t{cell} << shift) + local];
  };
  // The cells from `list` down to the first one already stepped on this letter (the empty list
  // counts as stepped), then back up: each cell is stepped once per letter.
  std::vector<std::uint32_t>& path = scratch_[depth_ - 1].path;
  const std::size_t base = path.size();
  std::uint32_t u = list;
  for (; u != 0 && memo(u) == ~std::uint64_t{0}; u = tail(n, u)) path.push_back(u);
  CellStep result = u == 0 ? CellStep{} : unpack(memo(u));
  work(path.size() - base + 1);
  // insert() below uses the same scratch vector above `base`: take the cells off first.
  while (path.size() > base) {
    const std::uint32_t cell = path.back();
    path.pop_back();
    if (!result.done) {
      const std::uint32_t r = step(child, head(n, cell), letter);
      if (r == kDone)
        result = CellStep{true, 0, 0};
      else if (r != kFailed && single(child, r))
        result.singles = insert(n, result.singles, r);
      else if (r != kFailed)
        result.others = cons(n, r, result.others);
    }
    memo(cell) = pack(result);
  }
  return result;
}

bool OnlineMonitor::cells_subset(std::uint32_t n, std::uint32_t a, std::uint32_t b) const {
  for (; b != 0; b = tail(n, b)) {
    if (a == b) return true;
    const std::uint32_t x = head(n, b);
    while (a != 0 && head(n, a) < x) a = tail(n, a);
    if (a == 0 || head(n, a) != x) return false;
    a = tail(n, a);
  }
  return true;
}

void OnlineMonitor::render_cells(std::uint32_t n, std::uint32_t list, std::string& s,
                                 bool& first) const {
  for (; list != 0; list = tail(n, list)) {
    if (!first) s += ',';
    first = false;
    s += describe(nodes_[n].lhs, head(n, list));
  }
}

void OnlineMonitor::antichain(std::uint32_t child, std::vector<std::uint32_t>& next,
                              std::size_t first) {
  // Attempts (next[first..], sorted by id) are only compared within a domination class
  // (no_later(x, y) ⇒ same class), and each one only against the survivors of its class so far:
  // O(k log k + k · survivors) instead of k² comparisons (issue 14: [H^n a · H^n a]^[0,4n] has
  // O(n) attempts per state and cost n⁴). An attempt is dropped when an earlier survivor is no
  // later, and drops the survivors it is strictly no later than; for the transitive relation
  // no_later this keeps the minimal attempts, the smallest id of equivalent ones.
  const std::size_t k = next.size() - first;
  work(k);
  auto& order = order_;
  order.clear();
  for (std::size_t i = first; i < next.size(); ++i) order.emplace_back(domination_class(child, next[i]), i);
  std::sort(order.begin(), order.end());
  std::vector<char>& drop = drop_;
  drop.assign(next.size(), 0);
  std::vector<std::size_t>& alive = alive_;
  for (std::size_t b = 0; b < order.size();) {
    std::size_t e = b;
    while (e < order.size() && order[e].first == order[b].first) ++e;
    alive.clear();
    for (std::size_t r = b; r < e; ++r) {
      const std::size_t i = order[r].second;
      work(alive.size());
      bool dominated = false;
      for (const std::size_t j : alive)
        if (no_later(child, next[j], next[i])) {
          dominated = true;
          break;
        }
      if (dominated) {
        drop[i] = 1;
        continue;
      }
      std::size_t w = 0;
      for (const std::size_t j : alive) {
        if (no_later(child, next[i], next[j]))
          drop[j] = 1;
        else
          alive[w++] = j;
      }
      alive.resize(w);
      alive.push_back(i);
    }
    b = e;
  }
  std::size_t w = first;
  for (std::size_t i = first; i < next.size(); ++i)
    if (!drop[i]) next[w++] = next[i];
  next.resize(w);
}

void OnlineMonitor::count_memo(std::uint32_t n) {
  memo_entries_ += std::size_t{1} << nodes_[n].bits.size();
  if (memo_entries_ > max_memo_entries_)
    throw SizeLimitExceeded("to_dfa: more than " + std::to_string(max_memo_entries_) +
                                " memoised subformula transitions (DfaOptions::max_table_entries)",
                            memo_entries_, SizeLimit::TableEntries);
}

void OnlineMonitor::work(std::size_t units) {
  work_ += units;
  if (work_ > max_work_)
    throw SizeLimitExceeded(
        "to_dfa: the construction did more than " + std::to_string(max_work_) +
            " steps of work (DfaOptions::max_work) with " + std::to_string(total_states_) +
            " subformula states so far, of which " + std::to_string(nodes_[root_].states.size()) +
            " DFA states: the DFA is at least that large and its windows keep many attempts "
            "that must be compared; rewrite the formula (narrower windows) or raise the limit",
        work_, SizeLimit::Work);
}

std::uint64_t OnlineMonitor::domination_class(std::uint32_t n, std::uint32_t x) const {
  // A class such that no_later(n, x, y) implies equal classes (0 = no information).
  const Node& nd = nodes_[n];
  if (nd.kind != Kind::Concat) return 0;
  const auto k = nd.states.get(x);
  const std::uint64_t phase = k[0];
  // Before the last phase no_later needs same_when_completes of the part.
  const std::uint64_t part = k[0] + 1 < nd.parts.size() ? same_class(nd.parts[k[0]], k[1])
                                                        : domination_class(nd.parts[k[0]], k[1]);
  return (phase + 1) * 0x9E3779B97F4A7C15ull ^ part;
}

std::uint64_t OnlineMonitor::same_class(std::uint32_t n, std::uint32_t x) const {
  // A class such that same_when_completes(n, x, y) implies equal classes.
  const Node& nd = nodes_[n];
  switch (nd.kind) {
    case Kind::Hold:
    case Kind::Or: return std::uint64_t{x} + 1;  // only x == y
    case Kind::Concat: {
      const auto k = nd.states.get(x);
      return (std::uint64_t{k[0]} + 1) * 0x9E3779B97F4A7C15ull ^ same_class(nd.parts[k[0]], k[1]);
    }
    case Kind::And:
    case Kind::Within: return 0;
  }
  return 0;
}

bool OnlineMonitor::no_later(std::uint32_t n, std::uint32_t x, std::uint32_t y) const {
  if (x == y) return true;
  const Node& nd = nodes_[n];
  const auto kx = nd.states.get(x);
  const auto ky = nd.states.get(y);
  switch (nd.kind) {
    case Kind::Hold: return kx[0] <= ky[0];
    case Kind::Concat:
      if (kx[0] != ky[0]) return false;
      // Before the last phase: the next part starts right after this one completes, and an
      // earlier start of it is not always better, so this part must complete at the same step.
      return kx[0] + 1 < nd.parts.size() ? same_when_completes(nd.parts[kx[0]], kx[1], ky[1])
                                         : no_later(nd.parts[kx[0]], kx[1], ky[1]);
    case Kind::And:
      for (int i = 0; i < 2; ++i) {
        const std::uint32_t c = i == 0 ? nd.lhs : nd.rhs;
        if (kx[i] == kDone) continue;
        if (ky[i] == kDone || !no_later(c, kx[i], ky[i])) return false;
      }
      return true;
    case Kind::Or:
      for (int i = 0; i < 2; ++i) {
        const std::uint32_t c = i == 0 ? nd.lhs : nd.rhs;
        if (ky[i] == kFailed) continue;
        if (kx[i] == kFailed || !no_later(c, kx[i], ky[i])) return false;
      }
      return true;
    case Kind::Within: {
      const std::uint32_t ex = kx[0], ey = ky[0];
      // x must get a fresh attempt whenever y does and (bounded) not close earlier.
      const bool ok = mode_ == WindowMode::Bounded ? (ex <= ey && (ex == ey || ex >= nd.lo))
                                                   : ex >= ey;
      if (!ok) return false;
      // A single attempt is no later than itself only; the others cover the others.
      if (!cells_subset(n, kx[1], ky[1])) return false;
      for (std::size_t j = 2; j < ky.size(); ++j) {
        bool covered = false;
        for (std::size_t i = 2; i < kx.size() && !covered; ++i)
          covered = no_later(nd.lhs, kx[i], ky[j]);
        if (!covered) return false;
      }
      return true;
    }
  }
  return false;
}

bool OnlineMonitor::same_when_completes(std::uint32_t n, std::uint32_t x, std::uint32_t y) const {
  if (x == y) return true;
  const Node& nd = nodes_[n];
  const auto kx = nd.states.get(x);
  const auto ky = nd.states.get(y);
  switch (nd.kind) {
    case Kind::Hold: return false;  // different counts complete at different steps
    case Kind::Concat:
      return kx[0] == ky[0] && same_when_completes(nd.parts[kx[0]], kx[1], ky[1]);
    case Kind::And:
      for (int i = 0; i < 2; ++i) {
        if (kx[i] == ky[i]) continue;
        if (kx[i] == kDone || ky[i] == kDone ||
            !same_when_completes(i == 0 ? nd.lhs : nd.rhs, kx[i], ky[i]))
          return false;
      }
      return true;
    case Kind::Or: return false;
    case Kind::Within: {
      // Same live attempts and the same future fresh attempts; x may close later than y.
      if (kx.size() != ky.size() || !std::equal(kx.begin() + 1, kx.end(), ky.begin() + 1))
        return false;
      const std::uint32_t ex = kx[0], ey = ky[0];
      return mode_ == WindowMode::Bounded && ex <= ey && ex >= nd.lo;
    }
  }
  return false;
}

std::string OnlineMonitor::describe(std::uint32_t n, std::uint32_t state) const {
  const Node& nd = nodes_[n];
  const auto k = nd.states.get(state);
  std::string s;
  auto part = [&](std::uint32_t c, std::uint32_t x) {
    if (x == kDone)
      s += "done";
    else if (x == kFailed)
      s += "failed";
    else
      s += describe(c, x);
  };
  switch (nd.kind) {
    case Kind::Hold:
      s += 'H';
      s += std::to_string(k[0]);
      break;
    case Kind::Concat:
      s += '(';
      s += std::to_string(k[0]);
      s += ':';
      part(nd.parts[k[0]], k[1]);
      s += ')';
      break;
    case Kind::And:
    case Kind::Or:
      s += '(';
      part(nd.lhs, k[0]);
      s += nd.kind == Kind::And ? '&' : '|';
      part(nd.rhs, k[1]);
      s += ')';
      break;
    case Kind::Within: {
      s += "[e=";
      s += std::to_string(k[0]);
      s += ':';
      bool first = true;
      render_cells(n, k[1], s, first);
      for (std::size_t i = 2; i < k.size(); ++i) {
        if (!first) s += ',';
        first = false;
        s += describe(nd.lhs, k[i]);
      }
      s += ']';
      break;
    }
  }
  return s;
}

}  // namespace twtlkit::automata::detail
