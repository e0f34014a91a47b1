#pragma once
// The TWTL reader: a hand-written recursive-descent parser from text to an immutable Formula,
// plus the `.twtl` spec-file reader (one formula per line, `#` comments). Errors are values
// (located Diagnostics with the source line, a caret and what was expected), never exceptions.
//
// Grammar (PyTWTL's operators and precedence, TCS 2017 §3, plus bare propositions):
//   formula  ::= conj ('|' conj)*                          lowest precedence, left-associative
//   conj     ::= concat ('&' concat)*
//   concat   ::= unary ('*' unary)*                        `*` is concatenation φ1 · φ2
//   unary    ::= '!' unary
//              | 'H' '^' NUMBER literal                    H^d s, H^d !s
//              | '[' formula ']' '^' '[' NUMBER ',' NUMBER ']'
//              | '(' formula ')'
//              | literal                                   a bare literal s means H^0 s
//   literal  ::= '!'* ( NAME | 'true' | 'false' )          (also `True`, `False`, as in PyTWTL)
//   NAME     ::= [A-Za-z_][A-Za-z0-9_]*  except the keywords true/True/false/False; a name `H`
//                is the hold operator only when the next non-blank character is '^' (so `H2o`,
//                `Hx`, `H` alone are propositions)
// Whitespace (including newlines) may appear between any two tokens; `#` and `//` (PyTWTL's
// comment) start a comment that runs to the end of the line.
//
// Negation: only atoms may be negated (`!p` = H^0 ¬p, `!true` = false, `!!p` = p, `!H^0 p` =
// H^0 ¬p). `!φ` of any other φ (`!(a & b)`, `!H^1 a`, `![a]^[0,2]`) is rejected with a message:
// the completion-time semantics the monitor and the automata implement has no reading for it.
//
// Semantic checks (each with its own message): a ≤ b in every window; b − a ≥ ‖φ‖ for a window
// [φ]^[a,b] (a shorter window can never be satisfied); every number ≤ kMaxDuration (digits are
// accumulated with an overflow check); ‖φ‖ ≤ kMaxDuration for every subformula; at most
// kMaxPropositions distinct propositions; nesting depth and node count within ParseLimits.
//
// Complexity: O(length of the text); the AST depth is bounded by ParseLimits::max_depth, so every
// recursive algorithm over a parsed formula has bounded stack use.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "twtlkit/logic/diagnostic.hpp"
#include "twtlkit/logic/formula.hpp"

namespace twtlkit::logic {

/// Size limits on a parsed formula, checked while parsing (so a hostile input cannot exhaust the
/// stack or memory of later algorithms).
struct ParseLimits {
  /// Largest AST depth (a single literal has depth 1), also the limit on nested parentheses and
  /// '!'. A chain `a & b & …` is left-nested, so it counts one level per operator.
  std::size_t max_depth = 1000;
  std::size_t max_nodes = 100000;  ///< largest number of AST nodes
};

struct ParseResult {
  FormulaRef formula;       ///< null when `diagnostics` has an error
  Diagnostics diagnostics;  ///< empty on success
};

/// Parses one TWTL formula. `file_name` and `line` locate diagnostics (`line` is the line of the
/// text's first character, so a formula taken from line 7 of a file reports line 7); spans in the
/// AST are byte offsets into `text`. Trailing tokens after a complete formula are an error.
/// O(|text|).
[[nodiscard]] ParseResult parse_formula(std::string_view text,
                                        std::string_view file_name = "<formula>",
                                        std::uint32_t line = 1, ParseLimits limits = {});

/// One formula of a spec file.
struct SpecEntry {
  FormulaRef formula;
  std::uint32_t line = 0;  ///< 1-based line of the file
  std::string text;        ///< the formula's text: the line without its comment, trimmed
};

struct SpecFile {
  std::vector<SpecEntry> entries;  ///< the lines that parsed, in file order
  Diagnostics diagnostics;         ///< errors of the lines that did not, with their line numbers
};

/// Reads a `.twtl` file: one formula per line; `#` or `//` starts a comment (whole-line or
/// trailing); blank and comment-only lines are skipped. Every line is parsed independently, so one
/// bad line does not hide the errors of the others. O(|text|).
[[nodiscard]] SpecFile parse_spec_file(std::string_view text, std::string_view file_name,
                                       ParseLimits limits = {});

}  // namespace twtlkit::logic
