// The one Boost.Graph adaptor of the automata module: DOT export through write_graphviz.
// GCC 12 reports a false -Wmaybe-uninitialized inside Boost's adjacency_list edge iterator (a
// boost::optional it reads only when engaged); silence it for this translation unit only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/graphviz.hpp>
#include <sstream>

#include "transitions.hpp"
#include "twtlkit/automata/export.hpp"

namespace twtlkit::automata {

namespace {

struct VertexProps {
  std::string label;
  bool accepting = false;
  bool initial = false;
};
struct EdgeProps {
  std::string label;
};
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, VertexProps, EdgeProps>;

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string to_dot(const Dfa& dfa) {
  Graph g(dfa.num_states());
  for (std::uint32_t q = 0; q < dfa.num_states(); ++q) {
    g[q].label = std::to_string(q);
    g[q].accepting = dfa.accepting(DfaState(q));
    g[q].initial = q == dfa.initial().value();
  }
  for (const detail::EdgeGroup& e : detail::edge_groups(dfa)) {
    std::string label;
    if (e.letters.size() == dfa.num_letters()) {
      label = "*";  // every letter
    } else {
      for (const Letter l : e.letters) label += (label.empty() ? "" : " ") + letter_to_string(dfa, l);
    }
    boost::add_edge(e.from, e.to, EdgeProps{label}, g);
  }
  std::ostringstream out;
  boost::write_graphviz(
      out, g,
      [&](std::ostream& os, Graph::vertex_descriptor v) {
        os << "[label=\"" << g[v].label << "\", shape=" << (g[v].accepting ? "doublecircle" : "circle")
           << (g[v].initial ? ", style=bold" : "") << "]";
      },
      [&](std::ostream& os, Graph::edge_descriptor e) {
        os << "[label=\"" << escape(g[e].label) << "\"]";
      },
      [&](std::ostream& os) {
        os << "rankdir=LR;\nlabel=\""
           << escape((dfa.kind() == DfaKind::Normal ? "normal DFA: " : "relaxed DFA: ") + dfa.formula())
           << "\";\n";
      });
  return out.str();
}

}  // namespace twtlkit::automata
