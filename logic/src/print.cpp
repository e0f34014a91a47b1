#include "twtlkit/logic/print.hpp"

#include <variant>

namespace twtlkit::logic {

namespace {

// Binding strength; a child binding less tightly than its parent's operator needs parentheses.
enum Level : int { kOr = 1, kAnd = 2, kConcat = 3, kUnary = 4 };

int level_of(const Formula& f) {
  if (std::holds_alternative<Disjunction>(f.node)) return kOr;
  if (std::holds_alternative<Conjunction>(f.node)) return kAnd;
  if (std::holds_alternative<Concatenation>(f.node)) return kConcat;
  return kUnary;
}

void print(const Formula& f, std::string& out);

void print_child(const Formula& child, int min_level, std::string& out) {
  const bool parens = level_of(child) < min_level;
  if (parens) out += '(';
  print(child, out);
  if (parens) out += ')';
}

void print_binary(const Formula& lhs, const Formula& rhs, int level, const char* op,
                  std::string& out) {
  // Left-associative: a same-level operator on the left needs no parentheses, on the right it does.
  print_child(lhs, level, out);
  out += op;
  print_child(rhs, level + 1, out);
}

void print(const Formula& f, std::string& out) {
  if (const auto* h = std::get_if<Hold>(&f.node)) {
    if (!h->proposition && h->duration == 0) {
      out += h->negated ? "false" : "true";
      return;
    }
    out += "H^" + std::to_string(h->duration) + ' ';
    if (h->negated) out += '!';
    out += h->proposition ? *h->proposition : std::string("true");
  } else if (const auto* n = std::get_if<Negation>(&f.node)) {
    out += "!(";
    print(*n->operand, out);
    out += ')';
  } else if (const auto* c = std::get_if<Conjunction>(&f.node)) {
    print_binary(*c->lhs, *c->rhs, kAnd, " & ", out);
  } else if (const auto* d = std::get_if<Disjunction>(&f.node)) {
    print_binary(*d->lhs, *d->rhs, kOr, " | ", out);
  } else if (const auto* k = std::get_if<Concatenation>(&f.node)) {
    print_binary(*k->first, *k->second, kConcat, " * ", out);
  } else if (const auto* w = std::get_if<Within>(&f.node)) {
    out += '[';
    print(*w->operand, out);
    out += "]^[" + std::to_string(w->lo) + ',' + std::to_string(w->hi) + ']';
  }
}

}  // namespace

std::string to_string(const Formula& f) {
  std::string out;
  print(f, out);
  return out;
}

}  // namespace twtlkit::logic
