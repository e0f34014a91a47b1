#include "twtlkit/automata/algorithms.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>
#include <unordered_set>

namespace twtlkit::automata {

namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

/// The sub-automaton on the states with keep[q], numbered breadth-first from the initial state;
/// transitions into dropped states become missing. The initial state must be kept.
Dfa restrict_bfs(const Dfa& dfa, const std::vector<char>& keep) {
  const std::uint32_t k = dfa.num_letters();
  std::vector<std::uint32_t> id(dfa.num_states(), kNone);
  std::vector<std::uint32_t> order;
  order.reserve(dfa.num_states());
  id[dfa.initial().index()] = 0;
  order.push_back(dfa.initial().value());
  for (std::size_t head = 0; head < order.size(); ++head) {
    const DfaState q(order[head]);
    for (Letter l = 0; l < k; ++l) {
      const DfaState r = dfa.next(q, l);
      if (!r.valid() || !keep[r.index()] || id[r.index()] != kNone) continue;
      id[r.index()] = static_cast<std::uint32_t>(order.size());
      order.push_back(r.value());
    }
  }
  const auto n = static_cast<std::uint32_t>(order.size());
  std::vector<DfaState> next(static_cast<std::size_t>(n) * k, DfaState::invalid());
  std::vector<bool> accepting(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const DfaState q(order[i]);
    accepting[i] = dfa.accepting(q);
    for (Letter l = 0; l < k; ++l) {
      const DfaState r = dfa.next(q, l);
      if (r.valid() && keep[r.index()]) next[std::size_t{i} * k + l] = DfaState(id[r.index()]);
    }
  }
  return Dfa(dfa.kind(), dfa.formula(), dfa.propositions(), n, DfaState(0), std::move(accepting),
             std::move(next));
}

/// Co-reachability: the states from which an accepting state can be reached.
std::vector<char> coreachable(const Dfa& dfa) {
  const std::uint32_t n = dfa.num_states();
  const std::uint32_t k = dfa.num_letters();
  // Reverse edges in CSR form.
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::uint32_t q = 0; q < n; ++q)
    for (Letter l = 0; l < k; ++l)
      if (const DfaState r = dfa.next(DfaState(q), l); r.valid()) ++start[r.index() + 1];
  for (std::uint32_t q = 0; q < n; ++q) start[q + 1] += start[q];
  std::vector<std::uint32_t> pred(start[n]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t q = 0; q < n; ++q)
    for (Letter l = 0; l < k; ++l)
      if (const DfaState r = dfa.next(DfaState(q), l); r.valid()) pred[fill[r.index()]++] = q;
  std::vector<char> live(n, 0);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t q = 0; q < n; ++q)
    if (dfa.accepting(DfaState(q))) {
      live[q] = 1;
      stack.push_back(q);
    }
  while (!stack.empty()) {
    const std::uint32_t q = stack.back();
    stack.pop_back();
    for (std::uint32_t i = start[q]; i < start[q + 1]; ++i)
      if (!live[pred[i]]) {
        live[pred[i]] = 1;
        stack.push_back(pred[i]);
      }
  }
  return live;
}

}  // namespace

Dfa trim(const Dfa& dfa) {
  std::vector<char> keep = coreachable(dfa);
  if (!keep[dfa.initial().index()]) {
    // Empty language: one rejecting state without transitions.
    return Dfa(dfa.kind(), dfa.formula(), dfa.propositions(), 1, DfaState(0), {false},
               std::vector<DfaState>(dfa.num_letters(), DfaState::invalid()));
  }
  return restrict_bfs(dfa, keep);
}

Dfa complete(const Dfa& dfa) {
  const std::uint32_t n = dfa.num_states();
  const std::uint32_t k = dfa.num_letters();
  const auto& table = dfa.table();
  if (std::all_of(table.begin(), table.end(), [](DfaState s) { return s.valid(); })) return dfa;
  std::vector<DfaState> next(table);
  const DfaState trap(n);
  for (auto& s : next)
    if (!s.valid()) s = trap;
  next.insert(next.end(), k, trap);
  std::vector<bool> accepting = dfa.accepting_states();
  accepting.push_back(false);
  return Dfa(dfa.kind(), dfa.formula(), dfa.propositions(), n + 1, dfa.initial(),
             std::move(accepting), std::move(next));
}

Dfa minimize(const Dfa& input) {
  const Dfa trimmed = trim(input);
  const Dfa dfa = complete(trimmed);
  const std::uint32_t n = dfa.num_states();
  const std::uint32_t k = dfa.num_letters();
  const bool has_trap = n > trimmed.num_states();

  // Predecessors per (state, letter) in CSR form: pred[start[r*k+l] .. start[r*k+l+1]).
  std::vector<std::uint32_t> start(std::size_t{n} * k + 1, 0);
  for (std::uint32_t q = 0; q < n; ++q)
    for (Letter l = 0; l < k; ++l) ++start[std::size_t{dfa.next(DfaState(q), l).value()} * k + l + 1];
  for (std::size_t i = 0; i + 1 < start.size(); ++i) start[i + 1] += start[i];
  std::vector<std::uint32_t> pred(start.back());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t q = 0; q < n; ++q)
      for (Letter l = 0; l < k; ++l)
        pred[fill[std::size_t{dfa.next(DfaState(q), l).value()} * k + l]++] = q;
  }

  // Partition: elems is grouped by class, class c occupies [first[c], end[c]); the marked
  // elements of a class are kept at its front.
  std::vector<std::uint32_t> elems(n), pos(n), cls(n);
  std::vector<std::uint32_t> first, end, marked;
  {
    std::uint32_t w = 0;
    for (int acc = 1; acc >= 0; --acc) {
      const std::uint32_t b = w;
      for (std::uint32_t q = 0; q < n; ++q)
        if (dfa.accepting(DfaState(q)) == (acc == 1)) {
          elems[w] = q;
          pos[q] = w++;
          cls[q] = static_cast<std::uint32_t>(first.size());
        }
      if (w > b) {
        first.push_back(b);
        end.push_back(w);
        marked.push_back(0);
      }
    }
  }
  std::vector<std::pair<std::uint32_t, Letter>> work;
  {
    // Hopcroft: with two classes it suffices to start from the smaller one.
    std::uint32_t c = 0;
    if (first.size() == 2 && end[1] - first[1] < end[0] - first[0]) c = 1;
    for (Letter l = 0; l < k; ++l) work.emplace_back(c, l);
  }
  std::vector<std::uint32_t> splitter, touched;
  while (!work.empty()) {
    const auto [c, l] = work.back();
    work.pop_back();
    splitter.assign(elems.begin() + first[c], elems.begin() + end[c]);
    touched.clear();
    for (const std::uint32_t q : splitter) {
      const std::size_t row = std::size_t{q} * k + l;
      for (std::uint32_t i = start[row]; i < start[row + 1]; ++i) {
        const std::uint32_t p = pred[i];
        const std::uint32_t b = cls[p];
        const std::uint32_t j = first[b] + marked[b];
        if (pos[p] < j) continue;  // already marked
        if (marked[b] == 0) touched.push_back(b);
        const std::uint32_t other = elems[j];
        std::swap(elems[pos[p]], elems[j]);
        pos[other] = pos[p];
        pos[p] = j;
        ++marked[b];
      }
    }
    for (const std::uint32_t b : touched) {
      const std::uint32_t m = marked[b];
      marked[b] = 0;
      const std::uint32_t size = end[b] - first[b];
      if (m == size) continue;
      // The smaller part becomes the new class; it goes on the worklist for every letter (if b
      // was on it, b stays and covers the larger part; if not, the smaller part suffices).
      const auto nc = static_cast<std::uint32_t>(first.size());
      if (m <= size - m) {
        first.push_back(first[b]);
        end.push_back(first[b] + m);
        first[b] += m;
      } else {
        first.push_back(first[b] + m);
        end.push_back(end[b]);
        end[b] = first[b] + m;
      }
      marked.push_back(0);
      for (std::uint32_t i = first[nc]; i < end[nc]; ++i) cls[elems[i]] = nc;
      for (Letter a = 0; a < k; ++a) work.emplace_back(nc, a);
    }
  }

  // Quotient automaton; the trap's class (the states that cannot reach acceptance) is dropped.
  const auto classes = static_cast<std::uint32_t>(first.size());
  const std::uint32_t trap_class = has_trap ? cls[n - 1] : kNone;
  const std::uint32_t init_class = cls[dfa.initial().index()];
  if (init_class == trap_class) {
    // Empty language: a single rejecting state.
    return Dfa(dfa.kind(), dfa.formula(), dfa.propositions(), 1, DfaState(0), {false},
               std::vector<DfaState>(k, DfaState::invalid()));
  }
  std::vector<DfaState> next(std::size_t{classes} * k, DfaState::invalid());
  std::vector<bool> accepting(classes, false);
  for (std::uint32_t c = 0; c < classes; ++c) {
    const DfaState rep(elems[first[c]]);
    accepting[c] = dfa.accepting(rep);
    for (Letter l = 0; l < k; ++l) {
      const std::uint32_t t = cls[dfa.next(rep, l).index()];
      if (t != trap_class) next[std::size_t{c} * k + l] = DfaState(t);
    }
  }
  const Dfa quotient(dfa.kind(), dfa.formula(), dfa.propositions(), classes, DfaState(init_class),
                     std::move(accepting), std::move(next));
  std::vector<char> keep(classes, 1);
  if (trap_class != kNone) keep[trap_class] = 0;
  return restrict_bfs(quotient, keep);
}

bool equivalent(const Dfa& a, const Dfa& b) {
  if (a.propositions() != b.propositions())
    throw std::invalid_argument("equivalent: the DFAs have different proposition lists");
  const std::uint32_t k = a.num_letters();
  auto key = [](DfaState x, DfaState y) {
    return (std::uint64_t{x.value()} << 32) | y.value();
  };
  std::unordered_set<std::uint64_t> seen;
  std::deque<std::pair<DfaState, DfaState>> queue;
  queue.emplace_back(a.initial(), b.initial());
  seen.insert(key(a.initial(), b.initial()));
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    const bool ax = x.valid() && a.accepting(x);
    const bool by = y.valid() && b.accepting(y);
    if (ax != by) return false;
    for (Letter l = 0; l < k; ++l) {
      const DfaState nx = x.valid() ? a.next(x, l) : DfaState::invalid();
      const DfaState ny = y.valid() ? b.next(y, l) : DfaState::invalid();
      if (!nx.valid() && !ny.valid()) continue;  // both rejected from here on
      if (seen.insert(key(nx, ny)).second) queue.emplace_back(nx, ny);
    }
  }
  return true;
}

}  // namespace twtlkit::automata
