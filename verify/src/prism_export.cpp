// PRISM export of interval models (see prism_export.hpp).
#include "twtlkit/verify/prism_export.hpp"

#include <sstream>

namespace twtlkit::verify {

namespace {

std::string identifier(const std::string& action, std::uint32_t id) {
  std::string out;
  for (char c : action)
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_') out += c;
  if (out.empty() || (out[0] >= '0' && out[0] <= '9')) {
    std::string prefixed = "a";
    prefixed += std::to_string(id);
    prefixed += '_';
    prefixed += out;
    out = prefixed;
  }
  return out;
}

std::string property(Quantifier q) {
  switch (q) {
    case Quantifier::Min: return "Pmin=?";
    case Quantifier::Max: return "Pmax=?";
    case Quantifier::MaxMin: return "Pmaxmin=?";
    case Quantifier::MaxMax: return "Pmaxmax=?";
    case Quantifier::MinMin: return "Pminmin=?";
    case Quantifier::MinMax: return "Pminmax=?";
  }
  return "P=?";
}

}  // namespace

std::string to_prism(const IntervalModel& m, const std::vector<bool>& goal, ModelState initial,
                     std::uint32_t horizon, Quantifier quantifier, const std::string& origin) {
  std::ostringstream out;
  const bool imdp = m.type() == ModelType::Imdp;
  out << "// Interval " << (imdp ? "MDP" : "DTMC") << " exported by twtlkit from " << origin << "\n"
      << "// " << m.num_states() << " states, " << m.num_choices() << " choices, "
      << m.num_transitions() << " transitions; interval endpoints are exact rationals.\n"
      << "// States without a choice are deadlocks (twtlkit keeps their value; PRISM adds a self-loop,\n"
      << "// which gives the same step-bounded reachability).\n"
      << "// Property: " << property(quantifier) << " [ F<=" << horizon << " \"goal\" ]\n\n"
      << (imdp ? "mdp" : "dtmc") << "\n\nmodule M\n  s : [0.." << (m.num_states() ? m.num_states() - 1 : 0)
      << "] init " << (initial.valid() ? initial.value() : 0) << ";\n";
  for (std::uint32_t s = 0; s < m.num_states(); ++s) {
    out << "  // " << s << " = " << m.state_name(ModelState(s)) << "\n";
    for (std::uint32_t c = m.choice_begin(ModelState(s)); c < m.choice_end(ModelState(s)); ++c) {
      out << "  [" << (imdp ? identifier(m.action_name(c), m.action_id(c)) : "") << "] s=" << s << " -> ";
      for (std::uint32_t t = m.row_begin(c); t < m.row_end(c); ++t) {
        out << (t > m.row_begin(c) ? " + " : "") << "[" << m.lower(t).text << "," << m.upper(t).text
            << "] : (s'=" << m.target(t).value() << ")";
      }
      out << ";\n";
    }
  }
  out << "endmodule\n\nlabel \"goal\" = ";
  bool first = true;
  for (std::uint32_t s = 0; s < m.num_states(); ++s) {
    if (!goal[s]) continue;
    out << (first ? "" : " | ") << "s=" << s;
    first = false;
  }
  if (first) out << "false";
  out << ";\n";
  return out.str();
}

}  // namespace twtlkit::verify
