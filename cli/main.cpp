// twtlkit: check TWTL specs, compute certified lower bounds, allocate and audit.
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <utility>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "twtlkit — certified multi-robot allocation of time-window temporal logic (TWTL) tasks.\n"
      "Checks TWTL specs, builds DFAs, computes certified lower bounds on task-completion\n"
      "probability, allocates tasks and audits allocation certificates exactly."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "twtlkit 0.1.0");

  twtlkit::cli::Context context;
  twtlkit::cli::register_check(app, context);
  twtlkit::cli::register_monitor(app, context);
  twtlkit::cli::register_dfa(app, context);
  twtlkit::cli::register_simulate(app, context);
  twtlkit::cli::register_demo(app, context);
  twtlkit::cli::register_verify(app, context);
  twtlkit::cli::register_bound(app, context);
  twtlkit::cli::register_audit(app, context);
  twtlkit::cli::register_export(app, context);
  twtlkit::cli::register_allocate(app, context);
  twtlkit::cli::register_fleet_commands(app, context);
  twtlkit::cli::register_fleet_keys(app, context);

  // An unknown first word is a command the user meant: name it and the commands there are
  // (CLI11 alone would only say that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : std::as_const(app).get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->check_name(word);
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "twtlkit: unknown command '" << word << "' (commands: " << names << "; see twtlkit --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return 2;  // bad usage
  } catch (const std::bad_alloc&) {
    // A size limit that did not catch it: say so instead of aborting.
    std::cerr << "twtlkit: out of memory (the input is too large for this machine)\n";
    return 1;
  } catch (const std::exception& e) {
    // Commands report their own errors; anything escaping them is still an error of the input,
    // never an abort.
    std::string what = e.what();
    if (what.size() > 300) what = what.substr(0, 150) + " … " + what.substr(what.size() - 100);
    std::cerr << "twtlkit: error: " << what << "\n";
    return 1;
  }
  return context.exit_code;
}
