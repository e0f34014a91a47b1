// twtlkit check FILE… | -e FORMULA… — parse TWTL specifications and report, per formula, its
// normalized text, propositions, time bound ‖φ‖ and the sizes of its normal and relaxed DFAs
// (trimmed and minimized), or located errors.
// Exit: 0 all formulas good, 1 any specification error, 2 usage error (no input, unreadable file).
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io.hpp"
#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/logic/parse.hpp"
#include "twtlkit/logic/print.hpp"

namespace twtlkit::cli {

namespace {

/// What `check` reports for one formula that parsed.
struct FormulaReport {
  std::string file;  ///< file name, or "<formula>" for -e
  std::uint32_t line = 0;
  std::string text;  ///< as written
  logic::FormulaRef formula;
  /// Further facts (name, value), printed in order and put into the JSON object under `name`.
  std::vector<std::pair<std::string, nlohmann::json>> facts;
  /// A fact that failed to compute (e.g. an automaton past its size limit) makes the formula bad.
  std::vector<std::string> problems;
};

// ---- automata facts per formula: sizes of the trimmed and of the minimized normal and relaxed
// DFAs. A construction past its size limit is reported as a problem of that formula.
void add_automata_facts(FormulaReport& r) {
  const std::pair<automata::DfaKind, const char*> kinds[] = {
      {automata::DfaKind::Normal, "dfa"}, {automata::DfaKind::Relaxed, "relaxed_dfa"}};
  for (const auto& [kind, name] : kinds) {
    try {
      const automata::Dfa dfa = automata::to_dfa(*r.formula, kind);
      const automata::Dfa minimal = automata::minimize(dfa);
      r.facts.emplace_back(std::string(name) + "_states", dfa.num_states());
      r.facts.emplace_back(std::string(name) + "_minimal_states", minimal.num_states());
    } catch (const automata::SizeLimitExceeded& e) {
      r.problems.push_back(std::string(name) + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      r.problems.push_back(std::string(name) + ": " + e.what());
    } catch (const std::bad_alloc&) {
      r.problems.push_back(std::string(name) + ": out of memory building the automaton");
    }
  }
}

void add_logic_facts(FormulaReport& r) {
  const logic::Formula& f = *r.formula;
  r.facts.emplace_back("normalized", logic::to_string(f));
  r.facts.emplace_back("propositions", logic::propositions(f));
  r.facts.emplace_back("time_bound", logic::time_bound(f));
  r.facts.emplace_back("windows", logic::windows(f).size());
  r.facts.emplace_back("size", logic::size(f));
}

nlohmann::json diagnostic_json(const logic::Diagnostic& d) {
  nlohmann::json j;
  j["file"] = d.where.file;
  j["line"] = d.where.line;
  j["column"] = d.where.column;
  j["message"] = d.message;
  if (!d.expected.empty()) j["expected"] = d.expected;
  return j;
}

std::string fact_text(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array()) {
    std::string out;
    for (const auto& v : value) {
      if (!out.empty()) out += ' ';
      out += v.is_string() ? v.get<std::string>() : v.dump();
    }
    return out.empty() ? "(none)" : out;
  }
  return value.dump();
}

struct CheckOptions {
  std::vector<std::string> files;
  std::vector<std::string> expressions;
  std::string format = "text";
  bool no_dfa = false;
};

int run_check(const CheckOptions& options) {
  if (options.files.empty() && options.expressions.empty()) {
    std::cerr << "twtlkit check: no input; give spec files or -e FORMULA (see --help)\n";
    return 2;
  }
  std::vector<FormulaReport> reports;
  logic::Diagnostics errors;
  bool usage_error = false;
  std::vector<std::string> io_errors;

  for (const auto& text : options.expressions) {
    logic::ParseResult r = logic::parse_formula(text);
    if (r.formula) reports.push_back(FormulaReport{"<formula>", 1, text, r.formula, {}, {}});
    errors.insert(errors.end(), r.diagnostics.begin(), r.diagnostics.end());
  }
  for (const auto& path : options.files) {
    std::string error;
    const auto content = read_text(path, error);
    if (!content) {
      io_errors.push_back(error);
      usage_error = true;
      continue;
    }
    logic::SpecFile spec = logic::parse_spec_file(*content, path);
    if (spec.entries.empty() && spec.diagnostics.empty()) {
      logic::Diagnostic d;
      d.where.file = path;
      d.message = "no formula in the file (only blank and comment lines)";
      spec.diagnostics.push_back(d);
    }
    for (auto& e : spec.entries)
      reports.push_back(FormulaReport{path, e.line, e.text, e.formula, {}, {}});
    errors.insert(errors.end(), spec.diagnostics.begin(), spec.diagnostics.end());
  }
  for (auto& r : reports) {
    add_logic_facts(r);
    if (!options.no_dfa) add_automata_facts(r);
  }

  bool spec_error = !errors.empty();
  for (const auto& r : reports) spec_error = spec_error || !r.problems.empty();

  if (options.format == "json") {
    nlohmann::json out;
    out["formulas"] = nlohmann::json::array();
    for (const auto& r : reports) {
      nlohmann::json j;
      j["file"] = r.file;
      j["line"] = r.line;
      j["text"] = r.text;
      for (const auto& [name, value] : r.facts) j[name] = value;
      if (!r.problems.empty()) j["problems"] = r.problems;
      out["formulas"].push_back(std::move(j));
    }
    out["errors"] = nlohmann::json::array();
    for (const auto& d : errors) out["errors"].push_back(diagnostic_json(d));
    for (const auto& e : io_errors) out["errors"].push_back(nlohmann::json{{"message", e}});
    out["ok"] = !spec_error && !usage_error;
    std::cout << out.dump(2) << '\n';
  } else {
    for (const auto& r : reports) {
      std::cout << r.file << ':' << r.line << ": " << r.text << '\n';
      for (const auto& [name, value] : r.facts)
        std::cout << "  " << name << ": " << fact_text(value) << '\n';
      for (const auto& p : r.problems) std::cout << "  error: " << p << '\n';
    }
    std::cerr << logic::render(errors);
    for (const auto& e : io_errors) std::cerr << "twtlkit check: " << e << '\n';
  }
  if (usage_error) return 2;
  return spec_error ? 1 : 0;
}

}  // namespace

void register_check(CLI::App& app, Context& context) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Parse TWTL specifications (.twtl: one formula per line, '#' comments) and report each\n"
      "formula's normalized text, propositions, time bound and automaton sizes, or located "
      "errors.\n"
      "Exit status: 0 all good, 1 a specification error, 2 usage error (no input, unreadable "
      "file).");
  cmd->add_option("files", options->files, "Specification files ('-' = stdin)");
  cmd->add_option("-e,--expr", options->expressions,
                  "A formula given on the command line (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--format", options->format, "Output format")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->add_flag("--no-dfa", options->no_dfa, "Skip building the DFAs (parse and check only)");
  cmd->callback([options, &context] { context.exit_code = run_check(*options); });
}

}  // namespace twtlkit::cli
