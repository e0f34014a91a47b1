#include "twtlkit/automata/export.hpp"

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "transitions.hpp"

namespace twtlkit::automata {

std::string to_json(const Dfa& dfa) {
  nlohmann::ordered_json j;
  j["formula"] = dfa.formula();
  j["kind"] = dfa.kind() == DfaKind::Normal ? "normal" : "relaxed";
  j["propositions"] = dfa.propositions();
  j["num_states"] = dfa.num_states();
  j["initial"] = dfa.initial().value();
  auto accepting = nlohmann::ordered_json::array();
  for (std::uint32_t q = 0; q < dfa.num_states(); ++q)
    if (dfa.accepting(DfaState(q))) accepting.push_back(q);
  j["accepting"] = std::move(accepting);
  auto transitions = nlohmann::ordered_json::array();
  for (const detail::EdgeGroup& g : detail::edge_groups(dfa))
    transitions.push_back({{"from", g.from}, {"to", g.to}, {"letters", g.letters}});
  j["transitions"] = std::move(transitions);
  return j.dump(2) + "\n";
}

Dfa from_json(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("DFA JSON: ") + e.what());
  }
  const std::set<std::string> keys = {"formula",   "kind",      "propositions", "num_states",
                                      "initial",   "accepting", "transitions"};
  if (!j.is_object()) throw std::invalid_argument("DFA JSON: not an object");
  for (const auto& [key, value] : j.items())
    if (!keys.count(key)) throw std::invalid_argument("DFA JSON: unknown key '" + key + "'");
  for (const auto& key : keys)
    if (!j.contains(key)) throw std::invalid_argument("DFA JSON: missing key '" + key + "'");
  try {
    const std::string kind = j.at("kind").get<std::string>();
    if (kind != "normal" && kind != "relaxed")
      throw std::invalid_argument("DFA JSON: kind must be \"normal\" or \"relaxed\"");
    auto props = j.at("propositions").get<std::vector<std::string>>();
    if (props.size() > logic::kMaxPropositions)
      throw std::invalid_argument("DFA JSON: too many propositions");
    const auto n = j.at("num_states").get<std::uint32_t>();
    if (n == 0) throw std::invalid_argument("DFA JSON: num_states must be positive");
    const auto k = std::uint32_t{1} << props.size();
    const auto initial = j.at("initial").get<std::uint32_t>();
    if (initial >= n) throw std::invalid_argument("DFA JSON: initial state out of range");
    std::vector<bool> accepting(n, false);
    for (const auto q : j.at("accepting").get<std::vector<std::uint32_t>>()) {
      if (q >= n) throw std::invalid_argument("DFA JSON: accepting state out of range");
      accepting[q] = true;
    }
    std::vector<DfaState> next(std::size_t{n} * k, DfaState::invalid());
    for (const auto& t : j.at("transitions")) {
      const auto from = t.at("from").get<std::uint32_t>();
      const auto to = t.at("to").get<std::uint32_t>();
      if (from >= n || to >= n) throw std::invalid_argument("DFA JSON: transition state out of range");
      for (const auto l : t.at("letters").get<std::vector<std::uint32_t>>()) {
        if (l >= k) throw std::invalid_argument("DFA JSON: letter out of range");
        DfaState& slot = next[std::size_t{from} * k + l];
        if (slot.valid())
          throw std::invalid_argument("DFA JSON: state " + std::to_string(from) +
                                      " has two transitions on letter " + std::to_string(l));
        slot = DfaState(to);
      }
    }
    return Dfa(kind == "normal" ? DfaKind::Normal : DfaKind::Relaxed,
               j.at("formula").get<std::string>(), std::move(props), n, DfaState(initial),
               std::move(accepting), std::move(next));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("DFA JSON: ") + e.what());
  }
}

std::string letter_to_string(const Dfa& dfa, Letter letter) {
  std::string s = "{";
  bool first = true;
  for (std::size_t i = 0; i < dfa.propositions().size(); ++i)
    if (logic::holds(letter, i)) {
      if (!first) s += ",";
      s += dfa.propositions()[i];
      first = false;
    }
  return s + "}";
}

std::string to_text(const Dfa& dfa) {
  std::string s = dfa.kind() == DfaKind::Normal ? "normal" : "relaxed";
  s += " DFA of ";
  s += dfa.formula().empty() ? std::string("(no formula)") : dfa.formula();
  s += "\npropositions:";
  for (const auto& p : dfa.propositions()) {
    s += ' ';
    s += p;
  }
  s += "\nstates: ";
  s += std::to_string(dfa.num_states());
  s += ", transitions: ";
  s += std::to_string(dfa.num_transitions());
  s += ", initial: ";
  s += std::to_string(dfa.initial().value());
  s += "\naccepting:";
  for (std::uint32_t q = 0; q < dfa.num_states(); ++q)
    if (dfa.accepting(DfaState(q))) {
      s += ' ';
      s += std::to_string(q);
    }
  s += '\n';
  for (const detail::EdgeGroup& g : detail::edge_groups(dfa)) {
    s += "  ";
    s += std::to_string(g.from);
    s += " -> ";
    s += std::to_string(g.to);
    s += " :";
    for (const Letter l : g.letters) {
      s += ' ';
      s += letter_to_string(dfa, l);
    }
    s += '\n';
  }
  return s;
}

}  // namespace twtlkit::automata
