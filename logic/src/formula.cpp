#include "twtlkit/logic/formula.hpp"

#include <algorithm>
#include <type_traits>

namespace twtlkit::logic {

namespace {
FormulaRef make(Node node, SourceSpan span) {
  return std::make_shared<const Formula>(Formula{std::move(node), span});
}

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;
}  // namespace

FormulaRef make_hold(Duration d, std::optional<std::string> proposition, bool negated,
                     SourceSpan span) {
  return make(Hold{d, std::move(proposition), negated}, span);
}
FormulaRef make_true(SourceSpan span) { return make_hold(0, std::nullopt, false, span); }
FormulaRef make_false(SourceSpan span) { return make_hold(0, std::nullopt, true, span); }
FormulaRef make_not(FormulaRef operand, SourceSpan span) {
  return make(Negation{std::move(operand)}, span);
}
FormulaRef make_and(FormulaRef lhs, FormulaRef rhs, SourceSpan span) {
  return make(Conjunction{std::move(lhs), std::move(rhs)}, span);
}
FormulaRef make_or(FormulaRef lhs, FormulaRef rhs, SourceSpan span) {
  return make(Disjunction{std::move(lhs), std::move(rhs)}, span);
}
FormulaRef make_concat(FormulaRef first, FormulaRef second, SourceSpan span) {
  return make(Concatenation{std::move(first), std::move(second)}, span);
}
FormulaRef make_within(FormulaRef operand, Duration lo, Duration hi, SourceSpan span) {
  return make(Within{std::move(operand), lo, hi}, span);
}

bool operator==(const Formula& a, const Formula& b) {
  if (a.node.index() != b.node.index()) return false;
  return std::visit(
      Overloaded{
          [&](const Hold& x) {
            const auto& y = std::get<Hold>(b.node);
            return x.duration == y.duration && x.proposition == y.proposition &&
                   x.negated == y.negated;
          },
          [&](const Negation& x) { return *x.operand == *std::get<Negation>(b.node).operand; },
          [&](const Conjunction& x) {
            const auto& y = std::get<Conjunction>(b.node);
            return *x.lhs == *y.lhs && *x.rhs == *y.rhs;
          },
          [&](const Disjunction& x) {
            const auto& y = std::get<Disjunction>(b.node);
            return *x.lhs == *y.lhs && *x.rhs == *y.rhs;
          },
          [&](const Concatenation& x) {
            const auto& y = std::get<Concatenation>(b.node);
            return *x.first == *y.first && *x.second == *y.second;
          },
          [&](const Within& x) {
            const auto& y = std::get<Within>(b.node);
            return x.lo == y.lo && x.hi == y.hi && *x.operand == *y.operand;
          },
      },
      a.node);
}

std::uint64_t time_bound(const Formula& f) {
  return std::visit(
      Overloaded{
          [](const Hold& x) -> std::uint64_t { return x.duration; },
          [](const Negation& x) { return time_bound(*x.operand); },
          [](const Conjunction& x) { return std::max(time_bound(*x.lhs), time_bound(*x.rhs)); },
          [](const Disjunction& x) { return std::max(time_bound(*x.lhs), time_bound(*x.rhs)); },
          [](const Concatenation& x) { return time_bound(*x.first) + time_bound(*x.second) + 1; },
          [](const Within& x) -> std::uint64_t { return x.hi; },
      },
      f.node);
}

namespace {
void collect_propositions(const Formula& f, std::vector<std::string>& out) {
  std::visit(Overloaded{
                 [&](const Hold& x) {
                   if (x.proposition) out.push_back(*x.proposition);
                 },
                 [&](const Negation& x) { collect_propositions(*x.operand, out); },
                 [&](const Conjunction& x) {
                   collect_propositions(*x.lhs, out);
                   collect_propositions(*x.rhs, out);
                 },
                 [&](const Disjunction& x) {
                   collect_propositions(*x.lhs, out);
                   collect_propositions(*x.rhs, out);
                 },
                 [&](const Concatenation& x) {
                   collect_propositions(*x.first, out);
                   collect_propositions(*x.second, out);
                 },
                 [&](const Within& x) { collect_propositions(*x.operand, out); },
             },
             f.node);
}

void collect_windows(const Formula& f, std::vector<const Within*>& out) {
  std::visit(Overloaded{
                 [&](const Hold&) {},
                 [&](const Negation& x) { collect_windows(*x.operand, out); },
                 [&](const Conjunction& x) {
                   collect_windows(*x.lhs, out);
                   collect_windows(*x.rhs, out);
                 },
                 [&](const Disjunction& x) {
                   collect_windows(*x.lhs, out);
                   collect_windows(*x.rhs, out);
                 },
                 [&](const Concatenation& x) {
                   collect_windows(*x.first, out);
                   collect_windows(*x.second, out);
                 },
                 [&](const Within& x) {
                   out.push_back(&x);
                   collect_windows(*x.operand, out);
                 },
             },
             f.node);
}
}  // namespace

std::vector<std::string> propositions(const Formula& f) {
  std::vector<std::string> out;
  collect_propositions(f, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::size_t size(const Formula& f) {
  return std::visit(Overloaded{
                        [](const Hold&) -> std::size_t { return 1; },
                        [](const Negation& x) { return 1 + size(*x.operand); },
                        [](const Conjunction& x) { return 1 + size(*x.lhs) + size(*x.rhs); },
                        [](const Disjunction& x) { return 1 + size(*x.lhs) + size(*x.rhs); },
                        [](const Concatenation& x) { return 1 + size(*x.first) + size(*x.second); },
                        [](const Within& x) { return 1 + size(*x.operand); },
                    },
                    f.node);
}

std::vector<const Within*> windows(const Formula& f) {
  std::vector<const Within*> out;
  collect_windows(f, out);
  return out;
}

}  // namespace twtlkit::logic
