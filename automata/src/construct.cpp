#include "twtlkit/automata/construct.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "monitor.hpp"
#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/logic/print.hpp"

namespace twtlkit::automata {

namespace {

Dfa build(const logic::Formula& f, DfaKind kind, const DfaOptions& options) {
  const std::vector<std::string> props = logic::propositions(f);
  if (props.size() > logic::kMaxPropositions)
    throw std::invalid_argument("to_dfa: the formula has " + std::to_string(props.size()) +
                                " propositions, at most " +
                                std::to_string(logic::kMaxPropositions) + " are supported");
  detail::OnlineMonitor monitor(
      f, props,
      kind == DfaKind::Normal ? detail::WindowMode::Bounded : detail::WindowMode::Unbounded,
      options.max_monitor_states, options.max_table_entries, options.max_work);
  const std::uint32_t root = monitor.root();
  const std::uint32_t letters = 1u << props.size();
  // DFA state i is monitor state i of the root (all of them are reachable: root states arise only
  // by stepping root states, starting from the fresh one, id 0); the accepting sink comes last.
  // Expanding them in id order is a breadth-first search, so the states of one word length are a
  // block of ids: `layer_end` ends the block of length `length`. Both limits are checked as soon as
  // a state is discovered, before any work is spent on it.
  constexpr std::uint32_t kAccept = 0xFFFFFFF0u;
  std::vector<std::uint32_t> raw;
  std::size_t length = 0, layer_end = 1, layer_size = 1;
  const auto refuse = [&](const std::string& limit, std::size_t count, SizeLimit which) {
    const std::size_t found = monitor.node(root).states.size();
    std::string what = "to_dfa: " + limit + "; " + std::to_string(found) +
                       " DFA states were found by the words of 0 to " + std::to_string(length + 1) +
                       " letters (" + std::to_string(layer_size) + " of them first reached by " +
                       std::to_string(length) + " letters)";
    // Normal DFA: a word of ‖φ‖ + 1 letters has been decided (TCS 2017 Def. 3.3), so a state is
    // first reached by at most ‖φ‖ letters; extrapolate the states found per word length.
    const std::uint64_t lengths = logic::time_bound(f) + 1;
    if (kind == DfaKind::Normal && length + 2 < lengths) {
      const double estimate = static_cast<double>(found) * static_cast<double>(lengths) /
                              static_cast<double>(length + 2);
      what += "; states are first reached by words of up to " +
              std::to_string(lengths - 1) + " letters, so at this rate the DFA has roughly " +
              std::to_string(static_cast<std::uint64_t>(estimate)) + " states";
    }
    throw SizeLimitExceeded(what, count, which);
  };
  for (std::uint32_t q = 0; q < monitor.node(root).states.size(); ++q) {
    if (q == layer_end) {
      ++length;
      layer_size = monitor.node(root).states.size() - layer_end;
      layer_end = monitor.node(root).states.size();
    }
    if ((std::size_t{q} + 2) * letters > options.max_table_entries)
      refuse("the transition table would exceed " + std::to_string(options.max_table_entries) +
                 " entries (DfaOptions::max_table_entries)",
             (std::size_t{q} + 2) * letters, SizeLimit::TableEntries);
    for (Letter l = 0; l < letters; ++l) {
      const std::uint32_t r = monitor.step_once(root, q, l);
      raw.push_back(r == detail::kDone ? kAccept : r);
      if (monitor.node(root).states.size() > options.max_states)
        refuse("more than " + std::to_string(options.max_states) +
                   " DFA states (DfaOptions::max_states)",
               monitor.node(root).states.size(), SizeLimit::States);
    }
  }
  const auto n = static_cast<std::uint32_t>(monitor.node(root).states.size());
  std::vector<DfaState> next(static_cast<std::size_t>(n + 1) * letters);
  for (std::size_t i = 0; i < raw.size(); ++i)
    next[i] = raw[i] == kAccept           ? DfaState(n)
              : raw[i] == detail::kFailed ? DfaState::invalid()
                                          : DfaState(raw[i]);
  for (Letter l = 0; l < letters; ++l) next[std::size_t{n} * letters + l] = DfaState(n);
  std::vector<bool> accepting(n + 1, false);
  accepting[n] = true;
  Dfa dfa(kind, logic::to_string(f), props, n + 1, DfaState(monitor.node(root).fresh),
          std::move(accepting), std::move(next));
  return trim(dfa);
}

}  // namespace

Dfa to_dfa(const logic::Formula& f, const DfaOptions& options) {
  return build(f, DfaKind::Normal, options);
}

Dfa to_relaxed_dfa(const logic::Formula& f, const DfaOptions& options) {
  return build(f, DfaKind::Relaxed, options);
}

Dfa to_dfa(const logic::Formula& f, DfaKind kind, const DfaOptions& options) {
  return build(f, kind, options);
}

}  // namespace twtlkit::automata
