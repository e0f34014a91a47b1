#pragma once
// Helpers shared by the automata tests: parse a formula or fail the test, letters by name.

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "twtlkit/logic/formula.hpp"
#include "twtlkit/logic/letter.hpp"
#include "twtlkit/logic/parse.hpp"
#include "twtlkit/logic/print.hpp"

namespace twtlkit::test {

inline logic::FormulaRef parse_or_die(const std::string& text) {
  auto r = logic::parse_formula(text);
  if (!r.formula) {
    ADD_FAILURE() << "could not parse " << text;
    throw std::runtime_error("parse failed: " + text);
  }
  return r.formula;
}

/// A word given as proposition sets, e.g. word(props, {{"P"}, {"P"}, {"D"}}).
inline logic::Word word(const std::vector<std::string>& props,
                        std::initializer_list<std::initializer_list<const char*>> steps) {
  logic::Word w;
  for (const auto& step : steps) {
    logic::Letter l = 0;
    for (const char* name : step) {
      const auto bit = logic::proposition_bit(props, name);
      if (!bit) throw std::runtime_error(std::string("unknown proposition ") + name);
      l |= logic::Letter{1} << *bit;
    }
    w.push_back(l);
  }
  return w;
}

}  // namespace twtlkit::test
