#pragma once
// The TWTL printer: normalized text that parse_formula reads back to an equal AST.
//
// Normal form: `H^d p` / `H^d !p` for every hold (also d = 0, as in the paper and PyTWTL, so the
// output is PyTWTL-readable), `true` and `false` for H^0 true and H^0 !true, `H^d true` /
// `H^d !true` for longer holds of the constant, `[φ]^[a,b]`, binary operators ` | `, ` & `, ` * `
// with single spaces, and only the parentheses precedence and left-associativity require
// (`|` < `&` < `*` < unary). A Negation node (only buildable in code; the parser rejects it)
// prints as `!(φ)`, which does not parse back. O(size of the formula).

#include <string>

#include "twtlkit/logic/formula.hpp"

namespace twtlkit::logic {

/// The normalized text of φ; parse_formula(to_string(φ)) == φ for every parsable φ.
[[nodiscard]] std::string to_string(const Formula& f);

}  // namespace twtlkit::logic
