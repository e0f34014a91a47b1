#include "twtlkit/logic/parse.hpp"

#include <algorithm>
#include <optional>
#include <set>
#include <utility>

#include "twtlkit/logic/letter.hpp"

namespace twtlkit::logic {

namespace {

enum class Tok {
  Name,
  Number,
  True,
  False,
  HoldOp,  // an `H` whose next non-blank character is '^'
  Bang,
  Amp,
  Pipe,
  Star,
  LBracket,
  RBracket,
  LParen,
  RParen,
  Caret,
  Comma,
  Invalid,
  End,
};

struct Token {
  Tok kind = Tok::End;
  std::uint32_t begin = 0;  // byte offsets into the text
  std::uint32_t end = 0;
  std::uint64_t value = 0;  // Number: the value, saturated just above kMaxDuration
};

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
bool is_name_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_char(char c) { return is_name_start(c) || is_digit(c); }

std::vector<Token> lex(std::string_view text) {
  std::vector<Token> tokens;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (true) {
    // Comments: `#` (twtlkit) and `//` (PyTWTL) run to the end of the line.
    while (i < n && (is_blank(text[i]) || text[i] == '#' ||
                     (text[i] == '/' && i + 1 < n && text[i + 1] == '/'))) {
      if (!is_blank(text[i])) {
        while (i < n && text[i] != '\n') ++i;
      } else {
        ++i;
      }
    }
    Token t;
    t.begin = static_cast<std::uint32_t>(i);
    if (i >= n) {
      t.kind = Tok::End;
      t.end = t.begin;
      tokens.push_back(t);
      return tokens;
    }
    const char c = text[i];
    if (is_name_start(c)) {
      std::size_t j = i;
      while (j < n && is_name_char(text[j])) ++j;
      const std::string_view word = text.substr(i, j - i);
      // PyTWTL also spells the constants True and False.
      if (word == "true" || word == "True") {
        t.kind = Tok::True;
      } else if (word == "false" || word == "False") {
        t.kind = Tok::False;
      } else if (word == "H") {
        std::size_t k = j;
        while (k < n && is_blank(text[k])) ++k;
        t.kind = (k < n && text[k] == '^') ? Tok::HoldOp : Tok::Name;
      } else {
        t.kind = Tok::Name;
      }
      i = j;
    } else if (is_digit(c)) {
      std::uint64_t value = 0;
      std::size_t j = i;
      while (j < n && is_digit(text[j])) {
        // Saturate instead of overflowing: anything above kMaxDuration is rejected anyway.
        if (value <= kMaxDuration) value = value * 10 + static_cast<std::uint64_t>(text[j] - '0');
        ++j;
      }
      t.kind = Tok::Number;
      t.value = std::min<std::uint64_t>(value, std::uint64_t{kMaxDuration} + 1);
      i = j;
    } else {
      switch (c) {
        case '!':
          t.kind = Tok::Bang;
          break;
        case '&':
          t.kind = Tok::Amp;
          break;
        case '|':
          t.kind = Tok::Pipe;
          break;
        case '*':
          t.kind = Tok::Star;
          break;
        case '[':
          t.kind = Tok::LBracket;
          break;
        case ']':
          t.kind = Tok::RBracket;
          break;
        case '(':
          t.kind = Tok::LParen;
          break;
        case ')':
          t.kind = Tok::RParen;
          break;
        case '^':
          t.kind = Tok::Caret;
          break;
        case ',':
          t.kind = Tok::Comma;
          break;
        default:
          t.kind = Tok::Invalid;
          break;
      }
      ++i;
      if (t.kind == Tok::Invalid) {
        // Keep a multi-byte UTF-8 character together so the message shows it whole.
        while (i < n && (static_cast<unsigned char>(text[i]) & 0xC0u) == 0x80u) ++i;
      }
    }
    t.end = static_cast<std::uint32_t>(i);
    tokens.push_back(t);
  }
}

/// Concatenates string pieces (also sidesteps a GCC 12 -Wrestrict false positive on
/// `"literal" + std::string`).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out.append(std::string_view(parts)), ...);
  return out;
}

/// A parsed subformula with the facts the checks need, computed bottom-up while parsing.
struct Parsed {
  FormulaRef formula;
  std::size_t depth = 1;
  std::uint64_t bound = 0;  // ‖φ‖
};

/// Thrown (and caught inside parse_formula only) to abandon a parse after a fatal error.
struct Abort {};

class Parser {
 public:
  Parser(std::string_view text, std::string_view file, std::uint32_t line, ParseLimits limits)
      : text_(text), file_(file), first_line_(line), limits_(limits), tokens_(lex(text)) {
    line_starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') line_starts_.push_back(static_cast<std::uint32_t>(i + 1));
  }

  ParseResult run() {
    ParseResult result;
    try {
      Parsed p = parse_disjunction();
      const Token& t = peek();
      if (t.kind != Tok::End) {
        if (t.kind == Tok::RParen) {
          error_at(t, "unmatched ')'", "an operator ('&', '|', '*') or the end of the formula");
        } else if (t.kind == Tok::RBracket) {
          error_at(t, "unmatched ']'", "an operator ('&', '|', '*') or the end of the formula");
        } else {
          error_at(t, cat("unexpected ", describe(t), " after a complete formula"),
                   "an operator ('&', '|', '*') or the end of the formula");
        }
        throw Abort{};
      }
      if (diagnostics_.empty()) result.formula = std::move(p.formula);
    } catch (const Abort&) {
    }
    result.diagnostics = std::move(diagnostics_);
    return result;
  }

 private:
  // ---- token access
  const Token& peek() const { return tokens_[pos_]; }
  const Token& advance() {
    const Token& t = tokens_[pos_];
    if (t.kind != Tok::End) ++pos_;
    return t;
  }

  std::string_view text_of(const Token& t) const { return text_.substr(t.begin, t.end - t.begin); }

  std::string describe(const Token& t) const {
    switch (t.kind) {
      case Tok::End:
        return "end of formula";
      case Tok::Number: {
        std::string s(text_of(t));
        if (s.size() > 24) s = cat(s.substr(0, 24), "...");
        return cat("number ", s);
      }
      case Tok::Invalid:
        return cat("character '", text_of(t), "'");
      default:
        return cat("'", text_of(t), "'");
    }
  }

  // ---- diagnostics
  void error_span(std::uint32_t begin, std::uint32_t end, std::string message,
                  std::string expected = {}) {
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), begin);
    const auto line_index = static_cast<std::uint32_t>(it - line_starts_.begin() - 1);
    const std::uint32_t line_begin = line_starts_[line_index];
    Diagnostic d;
    d.severity = Severity::Error;
    d.where.file = std::string(file_);
    d.where.line = first_line_ + line_index;
    d.where.column = begin - line_begin + 1;
    d.message = std::move(message);
    d.expected = std::move(expected);
    d.source_line = line_of(text_, line_index + 1);
    // Underline at most to the end of the line the error starts on.
    const std::uint32_t line_end = line_begin + static_cast<std::uint32_t>(d.source_line.size());
    const std::uint32_t stop = std::min(end, std::max(line_end, begin + 1));
    d.length = std::max<std::uint32_t>(1, stop - begin);
    diagnostics_.push_back(std::move(d));
  }
  void error_at(const Token& t, std::string message, std::string expected = {}) {
    error_span(t.begin, t.end, std::move(message), std::move(expected));
  }
  [[noreturn]] void fail_at(const Token& t, std::string message, std::string expected = {}) {
    error_at(t, std::move(message), std::move(expected));
    throw Abort{};
  }
  [[noreturn]] void unexpected(const Token& t, std::string expected) {
    fail_at(t, cat("unexpected ", describe(t)), std::move(expected));
  }

  // ---- limits
  void count_node(std::uint32_t begin, std::uint32_t end) {
    if (++nodes_ > limits_.max_nodes) {
      error_span(begin, end,
                 cat("formula too large (limit ", std::to_string(limits_.max_nodes), " nodes)"));
      throw Abort{};
    }
  }
  void check_depth(std::size_t depth, std::uint32_t begin, std::uint32_t end) {
    if (depth > limits_.max_depth) {
      error_span(
          begin, end,
          cat("formula nested too deeply (limit ", std::to_string(limits_.max_depth), " levels)"));
      throw Abort{};
    }
  }
  void check_bound(std::uint64_t bound, std::uint32_t begin, std::uint32_t end) {
    if (bound > kMaxDuration) {
      error_span(begin, end,
                 cat("time bound ", std::to_string(bound), " exceeds the maximum ",
                     std::to_string(kMaxDuration)));
      throw Abort{};
    }
  }
  /// RAII guard on the parser's own recursion (parentheses and '!' nest without adding nodes).
  struct Nesting {
    Parser& p;
    Nesting(Parser& parser, const Token& at) : p(parser) {
      if (++p.recursion_ > p.limits_.max_depth) {
        p.error_at(at, cat("formula nested too deeply (limit ", std::to_string(p.limits_.max_depth),
                           " levels)"));
        throw Abort{};
      }
    }
    ~Nesting() { --p.recursion_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;
  };

  void note_proposition(const Token& t) {
    const std::string name(text_of(t));
    if (propositions_.count(name)) return;
    if (propositions_.size() == kMaxPropositions) {
      fail_at(t, cat("too many propositions: '", name, "' would be number ",
                     std::to_string(kMaxPropositions + 1), "; at most ",
                     std::to_string(kMaxPropositions),
                     " distinct propositions are supported (automata are dense over 2^AP)"));
    }
    propositions_.insert(name);
  }

  static constexpr const char* kOperandExpected =
      "a proposition, 'true', 'false', '!', 'H^d', '[' or '('";
  static constexpr const char* kOperatorExpected = "an operator ('&', '|', '*')";

  // ---- grammar
  template <class Next, class Make>
  Parsed parse_left_assoc(Tok op, Next next, Make make) {
    const std::uint32_t begin = peek().begin;
    Parsed lhs = (this->*next)();
    while (peek().kind == op) {
      const Token& op_token = advance();
      Parsed rhs = (this->*next)();
      const SourceSpan span{begin, rhs.formula->span.end};
      count_node(op_token.begin, op_token.end);
      Parsed node;
      node.depth = 1 + std::max(lhs.depth, rhs.depth);
      check_depth(node.depth, op_token.begin, op_token.end);
      node.bound = op == Tok::Star ? lhs.bound + rhs.bound + 1 : std::max(lhs.bound, rhs.bound);
      check_bound(node.bound, op_token.begin, op_token.end);
      node.formula = make(std::move(lhs.formula), std::move(rhs.formula), span);
      lhs = std::move(node);
    }
    return lhs;
  }

  Parsed parse_disjunction() {
    return parse_left_assoc(Tok::Pipe, &Parser::parse_conjunction,
                            [](FormulaRef a, FormulaRef b, SourceSpan s) {
                              return make_or(std::move(a), std::move(b), s);
                            });
  }
  Parsed parse_conjunction() {
    return parse_left_assoc(Tok::Amp, &Parser::parse_concatenation,
                            [](FormulaRef a, FormulaRef b, SourceSpan s) {
                              return make_and(std::move(a), std::move(b), s);
                            });
  }
  Parsed parse_concatenation() {
    return parse_left_assoc(Tok::Star, &Parser::parse_unary,
                            [](FormulaRef a, FormulaRef b, SourceSpan s) {
                              return make_concat(std::move(a), std::move(b), s);
                            });
  }

  Parsed parse_unary() {
    const Token& t = peek();
    Nesting guard(*this, t);
    switch (t.kind) {
      case Tok::Bang: {
        const Token& bang = advance();
        Parsed operand = parse_unary();
        const auto* hold = std::get_if<Hold>(&operand.formula->node);
        // The previous token closes the operand, including any ')' around it.
        const SourceSpan span{bang.begin, tokens_[pos_ - 1].end};
        if (hold == nullptr || hold->duration != 0) {
          // Not fatal: the rest of the formula is still checked.
          error_span(span.begin, span.end,
                     "'!' applies only to atoms ('!p', '!true', 'H^d !p'); negation of a "
                     "non-atomic formula is not supported");
          return operand;
        }
        operand.formula = make_hold(0, hold->proposition, !hold->negated, span);
        return operand;
      }
      case Tok::HoldOp:
        return parse_hold();
      case Tok::LBracket:
        return parse_window();
      case Tok::LParen: {
        const Token& open = advance();
        Parsed inner = parse_disjunction();
        if (peek().kind != Tok::RParen)
          unexpected(peek(), cat(kOperatorExpected, " or ')' to close the '(' at column ",
                                 std::to_string(column_of(open))));
        advance();
        return inner;
      }
      case Tok::Name:
      case Tok::True:
      case Tok::False: {
        Parsed p = parse_literal(0, t.begin);
        return p;
      }
      case Tok::Invalid:
        fail_at(t, cat("unexpected ", describe(t)), kOperandExpected);
      default:
        unexpected(t, kOperandExpected);
    }
  }

  std::uint32_t column_of(const Token& t) const {
    const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), t.begin);
    return t.begin - *(it - 1) + 1;
  }

  /// literal ::= '!'* (NAME | true | false), as H^duration of it; `begin` is where the node's
  /// text starts (the 'H' of H^d, or the literal itself).
  Parsed parse_literal(Duration duration, std::uint32_t begin) {
    bool negated = false;
    while (peek().kind == Tok::Bang) {
      advance();
      negated = !negated;
    }
    const Token& t = peek();
    std::optional<std::string> proposition;
    switch (t.kind) {
      case Tok::Name:
        note_proposition(t);
        proposition = std::string(text_of(t));
        break;
      case Tok::True:
        break;
      case Tok::False:
        negated = !negated;
        break;
      default:
        unexpected(t, duration == 0 && begin == t.begin ? kOperandExpected
                                                        : "a proposition, 'true', 'false' or '!'");
    }
    advance();
    count_node(begin, t.end);
    Parsed p;
    p.depth = 1;
    p.bound = duration;
    p.formula = make_hold(duration, std::move(proposition), negated, SourceSpan{begin, t.end});
    return p;
  }

  /// Reads a NUMBER token checked against kMaxDuration.
  Duration parse_number(const char* what) {
    const Token& t = peek();
    if (t.kind != Tok::Number) unexpected(t, what);
    advance();
    if (t.value > kMaxDuration) {
      error_at(t, cat(describe(t), " is too large (the largest duration or window bound is ",
                      std::to_string(kMaxDuration), ")"));
      return kMaxDuration;  // keep going to find further errors; the formula is discarded
    }
    return static_cast<Duration>(t.value);
  }

  Parsed parse_hold() {
    const Token& h = advance();                                // 'H'
    if (peek().kind != Tok::Caret) unexpected(peek(), "'^'");  // unreachable: HoldOp implies '^'
    advance();
    const Duration d = parse_number("a duration (a non-negative integer) after 'H^'");
    return parse_literal(d, h.begin);
  }

  Parsed parse_window() {
    const Token& open = advance();  // '['
    Parsed inner = parse_disjunction();
    if (peek().kind != Tok::RBracket)
      unexpected(peek(), cat(kOperatorExpected, " or ']' to close the '[' at column ",
                             std::to_string(column_of(open))));
    advance();
    if (peek().kind != Tok::Caret) unexpected(peek(), "'^' and a time window '[a,b]' after ']'");
    advance();
    if (peek().kind != Tok::LBracket) unexpected(peek(), "'[' starting a time window '[a,b]'");
    const Token& window_open = advance();
    const Duration lo = parse_number("the window's lower bound (a non-negative integer)");
    if (peek().kind != Tok::Comma) unexpected(peek(), "',' between the window's bounds");
    advance();
    const Duration hi = parse_number("the window's upper bound (a non-negative integer)");
    if (peek().kind != Tok::RBracket) unexpected(peek(), "']' closing the time window");
    const Token& window_close = advance();
    const std::string window = cat("[", std::to_string(lo), ",", std::to_string(hi), "]");
    if (lo > hi) {
      error_span(window_open.begin, window_close.end,
                 cat("window ", window, " is empty: its lower bound exceeds its upper bound"));
    } else if (hi - lo < inner.bound) {
      error_span(
          window_open.begin, window_close.end,
          cat("window ", window, " is shorter than the time bound ", std::to_string(inner.bound),
              " of its operand, so it can never be satisfied (need b - a >= ",
              std::to_string(inner.bound), ")"));
    }
    count_node(open.begin, window_close.end);
    Parsed p;
    p.depth = inner.depth + 1;
    check_depth(p.depth, open.begin, window_close.end);
    p.bound = hi;
    p.formula =
        make_within(std::move(inner.formula), lo, hi, SourceSpan{open.begin, window_close.end});
    return p;
  }

  std::string_view text_;
  std::string_view file_;
  std::uint32_t first_line_;
  ParseLimits limits_;
  std::vector<Token> tokens_;
  std::vector<std::uint32_t> line_starts_;
  std::size_t pos_ = 0;
  std::size_t nodes_ = 0;
  std::size_t recursion_ = 0;
  std::set<std::string> propositions_;
  Diagnostics diagnostics_;
};

}  // namespace

ParseResult parse_formula(std::string_view text, std::string_view file_name, std::uint32_t line,
                          ParseLimits limits) {
  if (text.size() > std::size_t{0xFFFFFFF0u}) {
    ParseResult r;
    Diagnostic d;
    d.where.file = std::string(file_name);
    d.where.line = line;
    d.message = "formula text too long (more than 4 GiB)";
    r.diagnostics.push_back(std::move(d));
    return r;
  }
  return Parser(text, file_name, line, limits).run();
}

SpecFile parse_spec_file(std::string_view text, std::string_view file_name, ParseLimits limits) {
  SpecFile out;
  std::size_t begin = 0;
  std::uint32_t line = 0;
  while (begin <= text.size()) {
    ++line;
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view content = text.substr(begin, end - begin);
    if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
    // The formula is the part before the comment ('#' or '//'); parse it with its columns as in
    // the file.
    const std::size_t comment = std::min(content.find('#'), content.find("//"));
    std::string_view formula_text = content.substr(0, comment);
    const auto first = formula_text.find_first_not_of(" \t\f\v\r");
    if (first != std::string_view::npos) {
      ParseResult r = parse_formula(formula_text, file_name, line, limits);
      if (r.formula) {
        const auto last = formula_text.find_last_not_of(" \t\f\v\r");
        out.entries.push_back(SpecEntry{std::move(r.formula), line,
                                        std::string(formula_text.substr(first, last - first + 1))});
      }
      for (auto& d : r.diagnostics) {
        // Show the whole file line (with its comment) under the caret.
        d.source_line = std::string(content);
        out.diagnostics.push_back(std::move(d));
      }
    }
    if (end == text.size()) break;
    begin = end + 1;
  }
  return out;
}

}  // namespace twtlkit::logic
