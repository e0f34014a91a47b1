// Formulas (parse, normalized text, propositions, ‖φ‖), DFAs (normal / relaxed, JSON, DOT, HOA)
// and the semantics monitor on a trace.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/automata/export.hpp"
#include "twtlkit/automata/hoa.hpp"
#include "twtlkit/logic/monitor.hpp"
#include "twtlkit/logic/parse.hpp"
#include "twtlkit/logic/print.hpp"
#include "twtlkit/logic/trace.hpp"

namespace twtlkit::python {

namespace {

/// A parsed formula (immutable; shared with the DFAs and monitors built from it).
struct PyFormula {
  logic::FormulaRef formula;
  std::string text;  ///< as written
  std::string file;
  std::uint32_t line = 1;
};

using DfaRef = std::shared_ptr<const automata::Dfa>;

PyFormula parse(const std::string& text, const std::string& file, std::uint32_t line) {
  logic::ParseResult r = logic::parse_formula(text, file, line);
  if (!r.formula) raise_spec_error(r.diagnostics);
  return PyFormula{r.formula, text, file, line};
}

/// A formula argument: a Formula, or its text (parsed, errors raise SpecError).
PyFormula formula_of(const py::object& value) {
  if (py::isinstance<PyFormula>(value)) return value.cast<PyFormula>();
  if (py::isinstance<py::str>(value)) return parse(value.cast<std::string>(), "<formula>", 1);
  throw py::type_error("expected a twtlkit.Formula or a formula text");
}

std::vector<std::string> window_texts(const logic::Formula& f) {
  std::vector<std::string> out;
  for (const logic::Within* w : logic::windows(f)) out.push_back(logic::to_string(logic::Formula{*w, {}}));
  return out;
}

logic::Letter letter_of(const std::vector<std::string>& props, const py::handle& step, std::size_t index,
                        bool ignore_unknown) {
  if (py::isinstance<py::str>(step))
    throw py::type_error("trace step " + std::to_string(index) +
                         " is a string; give each step as a set (or list) of proposition names");
  logic::Letter letter = 0;
  for (const py::handle name_obj : step) {
    const std::string name = py::str(name_obj);
    const auto bit = logic::proposition_bit(props, name);
    if (bit) {
      letter |= logic::Letter{1} << *bit;
    } else if (!ignore_unknown) {
      std::string known;
      for (const auto& p : props) known += (known.empty() ? "" : ", ") + p;
      throw py::value_error("trace step " + std::to_string(index) + ": unknown proposition '" + name +
                            "' (the formula uses " + (known.empty() ? "none" : known) +
                            "; pass ignore_unknown=True to skip other names)");
    }
  }
  return letter;
}

/// The trace as letters over `props`: a list of sets of names, or the text format of traces.
logic::Word word_of(const std::vector<std::string>& props, const py::object& trace, bool ignore_unknown) {
  if (py::isinstance<py::str>(trace)) {
    const logic::TraceResult r = logic::parse_trace(trace.cast<std::string>(), "<trace>", props);
    if (!r.diagnostics.empty()) raise_spec_error(r.diagnostics);
    return r.word;
  }
  logic::Word word;
  std::size_t i = 0;
  for (const py::handle step : trace) word.push_back(letter_of(props, step, i++, ignore_unknown));
  return word;
}

const char* verdict_word(logic::Verdict v) {
  switch (v) {
    case logic::Verdict::Satisfied: return "satisfied";
    case logic::Verdict::Violated: return "violated";
    case logic::Verdict::Undecided: return "undecided";
  }
  return "undecided";
}

py::dict monitor(const py::object& formula_obj, const py::object& trace, bool ignore_unknown) {
  const PyFormula pf = formula_of(formula_obj);
  const logic::Formula& f = *pf.formula;
  const std::vector<std::string> props = logic::propositions(f);
  const logic::Word word = word_of(props, trace, ignore_unknown);
  logic::MonitorResult m;
  std::optional<logic::Relaxation> relaxation;
  {
    py::gil_scoped_release release;
    m = logic::monitor(f, props, word);
    relaxation = logic::temporal_relaxation(f, props, word);
  }
  py::dict out;
  out["formula"] = logic::to_string(f);
  out["steps"] = word.size();
  out["verdict"] = verdict_word(m.verdict);
  out["step"] = m.decided_at ? py::object(py::int_(*m.decided_at)) : py::object(py::none());
  out["tau"] = relaxation ? py::object(py::int_(relaxation->max)) : py::object(py::none());
  py::list per;
  if (relaxation) {
    const auto windows = window_texts(f);
    for (std::size_t w = 0; w < windows.size(); ++w) {
      py::dict one;
      one["window"] = windows[w];
      one["lateness"] = relaxation->per_window[w] ? py::object(py::int_(*relaxation->per_window[w]))
                                                  : py::object(py::none());
      per.append(one);
    }
  }
  out["per_window"] = per;
  return out;
}

DfaRef build_dfa(const py::object& formula_obj, bool relaxed, bool minimal, std::optional<std::size_t> max_states) {
  const PyFormula pf = formula_of(formula_obj);
  automata::DfaOptions options;
  if (max_states) options.max_states = *max_states;
  py::gil_scoped_release release;
  automata::Dfa dfa = relaxed ? automata::to_relaxed_dfa(*pf.formula, options) : automata::to_dfa(*pf.formula, options);
  if (minimal) dfa = automata::minimize(dfa);
  return std::make_shared<const automata::Dfa>(std::move(dfa));
}

logic::Letter dfa_letter(const automata::Dfa& dfa, const py::handle& step, std::size_t index) {
  return letter_of(dfa.propositions(), step, index, false);
}

}  // namespace

void bind_logic(py::module_& m) {
  py::class_<PyFormula>(m, "Formula",
                        "A parsed TWTL formula (immutable). Build it with twtlkit.parse(text).")
      .def_property_readonly("text", [](const PyFormula& f) { return f.text; }, "the formula as written")
      .def_property_readonly("normalized", [](const PyFormula& f) { return logic::to_string(*f.formula); },
                             "the normalized text (what `twtlkit check` prints; parses back to the same formula)")
      .def_property_readonly("propositions", [](const PyFormula& f) { return logic::propositions(*f.formula); },
                             "the propositions, sorted (bit i of a DFA letter is propositions[i])")
      .def_property_readonly("time_bound", [](const PyFormula& f) { return logic::time_bound(*f.formula); },
                             "the time bound ‖φ‖ (TCS 2017 Def. 3.2)")
      .def_property_readonly("windows", [](const PyFormula& f) { return window_texts(*f.formula); },
                             "the windows [φ]^[a,b] in pre-order, normalized")
      .def_property_readonly("size", [](const PyFormula& f) { return logic::size(*f.formula); }, "AST nodes")
      .def_property_readonly("line", [](const PyFormula& f) { return f.line; }, "line in its file (1 for a text)")
      .def_property_readonly("relaxation_monotone",
                             [](const PyFormula& f) { return logic::relaxation_monotone(*f.formula); },
                             "satisfaction of φ(τ) is upward closed in τ (logic::relaxation_monotone)")
      .def("__str__", [](const PyFormula& f) { return logic::to_string(*f.formula); })
      .def("__repr__", [](const PyFormula& f) { return "twtlkit.Formula('" + logic::to_string(*f.formula) + "')"; })
      .def("__eq__", [](const PyFormula& a, const PyFormula& b) { return *a.formula == *b.formula; })
      .def("__hash__", [](const PyFormula& f) { return std::hash<std::string>{}(logic::to_string(*f.formula)); });

  m.def("parse", &parse, py::arg("text"), py::arg("file") = "<formula>", py::arg("line") = 1,
        "Parses one TWTL formula. Raises twtlkit.SpecError (with .line, .column, .message) on a "
        "syntax or semantic error.");
  m.def(
      "parse_spec_file",
      [](const std::string& text, const std::string& file) {
        const logic::SpecFile spec = logic::parse_spec_file(text, file);
        if (!spec.diagnostics.empty()) raise_spec_error(spec.diagnostics);
        std::vector<PyFormula> out;
        for (const auto& e : spec.entries) out.push_back(PyFormula{e.formula, e.text, file, e.line});
        return out;
      },
      py::arg("text"), py::arg("file") = "<spec>",
      "Parses the text of a .twtl file (one formula per line, '#' comments) into its formulas; any bad "
      "line raises twtlkit.SpecError (e.diagnostics lists every bad line).");

  py::class_<automata::Dfa, std::shared_ptr<automata::Dfa>>(m, "Dfa",
      "A DFA over 2^AP (immutable). Letters are bitmasks: bit i means propositions[i] holds; a "
      "missing transition rejects. Built by twtlkit.dfa(); Dfa.from_json reads the JSON schema back.")
      .def_property_readonly("kind", [](const automata::Dfa& d) { return d.kind() == automata::DfaKind::Normal ? "normal" : "relaxed"; })
      .def_property_readonly("formula", &automata::Dfa::formula)
      .def_property_readonly("propositions", &automata::Dfa::propositions)
      .def_property_readonly("num_states", &automata::Dfa::num_states)
      .def_property_readonly("num_transitions", &automata::Dfa::num_transitions)
      .def_property_readonly("initial", [](const automata::Dfa& d) { return d.initial().value(); })
      .def_property_readonly("accepting",
                             [](const automata::Dfa& d) {
                               std::vector<std::uint32_t> out;
                               for (std::uint32_t q = 0; q < d.num_states(); ++q)
                                 if (d.accepting(automata::DfaState(q))) out.push_back(q);
                               return out;
                             },
                             "the accepting states, increasing")
      .def("letter", [](const automata::Dfa& d, const py::object& props) { return dfa_letter(d, props, 0); },
           py::arg("propositions"), "the letter (bitmask) of a set of proposition names")
      .def(
          "next",
          [](const automata::Dfa& d, std::uint32_t state, const py::object& props) -> std::optional<std::uint32_t> {
            if (state >= d.num_states()) throw py::index_error("no state " + std::to_string(state));
            const auto t = d.next(automata::DfaState(state), dfa_letter(d, props, 0));
            return t.valid() ? std::optional<std::uint32_t>(t.value()) : std::nullopt;
          },
          py::arg("state"), py::arg("propositions"), "δ(state, letter), None when the word is rejected")
      .def(
          "accepts",
          [](const automata::Dfa& d, const py::object& word) {
            logic::Word w;
            std::size_t i = 0;
            for (const py::handle step : word) w.push_back(dfa_letter(d, step, i++));
            return d.accepts(w);
          },
          py::arg("word"), "True when the word (a list of sets of proposition names) ends in an accepting state")
      .def("to_json", [](const automata::Dfa& d) { return automata::to_json(d); },
           "the documented DFA JSON schema (README, 'DFA JSON')")
      .def("to_dot", [](const automata::Dfa& d) { return automata::to_dot(d); }, "Graphviz DOT")
      .def("to_hoa", [](const automata::Dfa& d) { return automata::to_hoa(d); }, "HOA v1, read on finite words")
      .def("to_text", [](const automata::Dfa& d) { return automata::to_text(d); })
      .def("minimize", [](const automata::Dfa& d) {
             py::gil_scoped_release release;
             return std::make_shared<automata::Dfa>(automata::minimize(d));
           }, "the minimal DFA (Hopcroft)")
      .def("equivalent", [](const automata::Dfa& a, const automata::Dfa& b) {
             py::gil_scoped_release release;
             return automata::equivalent(a, b);
           }, py::arg("other"), "same language (over the same propositions)")
      .def("__eq__", [](const automata::Dfa& a, const automata::Dfa& b) {
             return a.kind() == b.kind() && a.formula() == b.formula() && a.propositions() == b.propositions() &&
                    a.num_states() == b.num_states() && a.initial() == b.initial() &&
                    a.accepting_states() == b.accepting_states() && a.table() == b.table();
           }, "the same automaton, state for state")
      .def("__repr__", [](const automata::Dfa& d) {
             return "twtlkit.Dfa(" + std::string(d.kind() == automata::DfaKind::Normal ? "normal" : "relaxed") + ", " +
                    std::to_string(d.num_states()) + " states, '" + d.formula() + "')";
           })
      .def_static("from_json", [](const std::string& text) {
             try {
               return std::make_shared<automata::Dfa>(automata::from_json(text));
             } catch (const std::invalid_argument& e) {
               raise_spec_error("<dfa json>", e.what());
             }
           }, py::arg("text"), "reads the JSON of to_json() back (bad input raises twtlkit.SpecError)");

  m.def(
      "dfa",
      [](const py::object& formula, bool relaxed, bool minimize, std::optional<std::size_t> max_states) {
        return std::const_pointer_cast<automata::Dfa>(build_dfa(formula, relaxed, minimize, max_states));
      },
      py::arg("formula"), py::kw_only(), py::arg("relaxed") = false, py::arg("minimize") = false,
      py::arg("max_states") = py::none(),
      "The normal DFA of a formula (a Formula or its text): it accepts the words with a prefix that "
      "satisfies φ; relaxed=True gives the temporally relaxed DFA (every window [a,b] read as [a,∞)). "
      "A construction past max_states raises RuntimeError (automata::SizeLimitExceeded).");

  m.def("monitor", &monitor, py::arg("formula"), py::arg("trace"), py::kw_only(), py::arg("ignore_unknown") = false,
        "Runs the TWTL semantics monitor on a finite trace: a list of sets of proposition names (one "
        "per time step) or the text format of traces. Returns {'verdict': 'satisfied'|'violated'|"
        "'undecided', 'step': the step it was decided at or None, 'tau': the temporal relaxation τ* "
        "or None (no relaxation satisfies), 'per_window': [{'window', 'lateness'}], 'steps', "
        "'formula'} — what `twtlkit monitor` prints.");
}

}  // namespace twtlkit::python
