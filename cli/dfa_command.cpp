// twtlkit dfa [--relaxed] [--minimize] [--format text|json|dot|hoa] (-e FORMULA | FILE [--index N])
// — build the normal (or relaxed) DFA of one TWTL formula and print it. JSON follows the schema of
// automata::to_json (issue 2), DOT is Graphviz, HOA is HOA v1 read on finite words (automata/hoa.hpp).
// Exit: 0 printed, 1 a specification error (parse error, automaton past its size limit),
// 2 usage error (no/both inputs, unreadable file, several formulas without --index).
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io.hpp"
#include "twtlkit/automata/algorithms.hpp"
#include "twtlkit/automata/construct.hpp"
#include "twtlkit/automata/export.hpp"
#include "twtlkit/automata/hoa.hpp"
#include "twtlkit/logic/parse.hpp"

namespace twtlkit::cli {

namespace {

struct DfaCommandOptions {
  std::string file;
  std::string expression;
  std::size_t index = 0;  ///< 1-based formula number in FILE; 0 = the only one
  bool relaxed = false;
  bool minimize = false;
  std::string format = "text";
  std::string output = "-";
  bool force = false;
  std::size_t max_states = automata::DfaOptions{}.max_states;
};

int run_dfa(const DfaCommandOptions& options) {
  if (options.file.empty() == options.expression.empty()) {
    std::cerr << "twtlkit dfa: give exactly one of -e FORMULA or a spec FILE (see --help)\n";
    return 2;
  }
  logic::FormulaRef formula;
  if (!options.expression.empty()) {
    if (options.index != 0) {
      std::cerr << "twtlkit dfa: --index only applies to a spec FILE\n";
      return 2;
    }
    logic::ParseResult r = logic::parse_formula(options.expression);
    if (!r.formula) {
      std::cerr << logic::render(r.diagnostics);
      return 1;
    }
    formula = r.formula;
  } else {
    std::string error;
    const auto content = read_text(options.file, error);
    if (!content) {
      std::cerr << "twtlkit dfa: " << error << '\n';
      return 2;
    }
    const logic::SpecFile spec = logic::parse_spec_file(*content, options.file);
    if (!spec.diagnostics.empty()) {
      std::cerr << logic::render(spec.diagnostics);
      return 1;
    }
    const std::size_t n = spec.entries.size();
    if (n == 0) {
      std::cerr << options.file << ": error: no formula in the file\n";
      return 1;
    }
    if (options.index == 0 && n > 1) {
      std::cerr << "twtlkit dfa: " << options.file << " has " << n
                << " formulas; choose one with --index 1.." << n << '\n';
      return 2;
    }
    if (options.index > n) {
      std::cerr << "twtlkit dfa: --index " << options.index << " but " << options.file << " has only "
                << n << " formula" << (n == 1 ? "" : "s") << '\n';
      return 2;
    }
    formula = spec.entries[options.index == 0 ? 0 : options.index - 1].formula;
  }

  automata::DfaOptions dfa_options;
  dfa_options.max_states = options.max_states;
  std::string out;
  try {
    automata::Dfa dfa = options.relaxed ? automata::to_relaxed_dfa(*formula, dfa_options)
                                        : automata::to_dfa(*formula, dfa_options);
    if (options.minimize) dfa = automata::minimize(dfa);
    out = options.format == "json"  ? automata::to_json(dfa)
          : options.format == "dot" ? automata::to_dot(dfa)
          : options.format == "hoa" ? automata::to_hoa(dfa)
                                    : automata::to_text(dfa);
  } catch (const automata::SizeLimitExceeded& e) {
    // Only the state limit is a flag of this command.
    std::cerr << "twtlkit dfa: " << e.what()
              << (e.limit() == automata::SizeLimit::States ? " (raise it with --max-states)" : "")
              << '\n';
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "twtlkit dfa: " << e.what() << '\n';
    return 1;
  }
  std::string error;
  if (!write_text(options.output, out, options.force, error)) {
    std::cerr << "twtlkit dfa: " << error << '\n';
    return 2;
  }
  return 0;
}

}  // namespace

void register_dfa(CLI::App& app, Context& context) {
  auto options = std::make_shared<DfaCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "dfa",
      "Build the DFA of one TWTL formula: the normal DFA (accepts the words with a prefix that\n"
      "satisfies the formula) or, with --relaxed, the temporally relaxed DFA (every window [a,b]\n"
      "read as [a,inf)). A missing transition means rejection.\n"
      "Exit status: 0 ok, 1 a specification error, 2 usage error.");
  cmd->add_option("file", options->file, "Specification file (.twtl; '-' = stdin)");
  cmd->add_option("-e,--expr", options->expression, "The formula, given on the command line");
  cmd->add_option("--index", options->index,
                  "Which formula of FILE (1-based; required when it has several)");
  cmd->add_flag("--relaxed", options->relaxed, "Build the temporally relaxed DFA");
  cmd->add_flag("--minimize", options->minimize, "Minimize (Hopcroft) before printing");
  cmd->add_option("--format", options->format, "Output format")
      ->check(CLI::IsMember({"text", "json", "dot", "hoa"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", options->output, "Output file ('-' = stdout)")->capture_default_str();
  cmd->add_flag("--force", options->force, "Overwrite an existing output file");
  cmd->add_option("--max-states", options->max_states, "Size limit on the DFA")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([options, &context] { context.exit_code = run_dfa(*options); });
}

}  // namespace twtlkit::cli
