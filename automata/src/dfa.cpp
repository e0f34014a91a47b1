#include "twtlkit/automata/dfa.hpp"

#include <stdexcept>

namespace twtlkit::automata {

Dfa::Dfa(DfaKind kind, std::string formula, std::vector<std::string> propositions,
         std::uint32_t num_states, DfaState initial, std::vector<bool> accepting,
         std::vector<DfaState> next)
    : kind_(kind),
      formula_(std::move(formula)),
      propositions_(std::move(propositions)),
      num_states_(num_states),
      initial_(initial),
      accepting_(std::move(accepting)),
      next_(std::move(next)) {
  if (propositions_.size() > logic::kMaxPropositions)
    throw std::invalid_argument("Dfa: " + std::to_string(propositions_.size()) +
                                " propositions, at most " +
                                std::to_string(logic::kMaxPropositions) + " are supported");
  if (num_states_ == 0) throw std::invalid_argument("Dfa: no states");
  if (initial_.value() >= num_states_) throw std::invalid_argument("Dfa: initial state out of range");
  if (accepting_.size() != num_states_)
    throw std::invalid_argument("Dfa: accepting flags do not match the number of states");
  if (next_.size() != static_cast<std::size_t>(num_states_) * num_letters())
    throw std::invalid_argument("Dfa: transition table is not states x letters");
  for (std::size_t i = 0; i < next_.size(); ++i)
    if (next_[i].valid() && next_[i].value() >= num_states_)
      throw std::invalid_argument("Dfa: transition from state " +
                                  std::to_string(i / num_letters()) + " on letter " +
                                  std::to_string(i % num_letters()) + " leads out of range");
}

std::size_t Dfa::num_transitions() const {
  std::size_t n = 0;
  for (const auto& t : next_) n += t.valid() ? 1 : 0;
  return n;
}

DfaState Dfa::run(const logic::Word& word) const {
  DfaState q = initial_;
  for (const Letter letter : word) {
    if (letter >= num_letters()) return DfaState::invalid();
    q = next(q, letter);
    if (!q.valid()) return q;
  }
  return q;
}

bool Dfa::accepts(const logic::Word& word) const {
  const DfaState q = run(word);
  return q.valid() && accepting(q);
}

}  // namespace twtlkit::automata
