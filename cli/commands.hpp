#pragma once
// The twtlkit subcommands. Each lives in its own <name>_command.cpp and registers itself on the
// CLI11 app; main.cpp calls every register_* function. A command's callback stores its exit code in
// Context: 0 success, 1 bad specification / invalid input content / invalid result, 2 bad usage, an
// unreadable file or a file that is not JSON / YAML at all.

#include <CLI/CLI.hpp>

namespace twtlkit::cli {

struct Context {
  int exit_code = 0;
};

// One line per command, added as the commands land:
void register_check(CLI::App& app, Context& context);    // check_command.cpp
void register_monitor(CLI::App& app, Context& context);  // monitor_command.cpp
void register_dfa(CLI::App& app, Context& context);      // dfa_command.cpp
void register_simulate(CLI::App& app, Context& context);  // simulate_command.cpp
void register_demo(CLI::App& app, Context& context);      // demo_command.cpp
void register_verify(CLI::App& app, Context& context);    // verify_command.cpp
void register_bound(CLI::App& app, Context& context);     // bound_command.cpp
void register_audit(CLI::App& app, Context& context);     // audit_command.cpp
void register_export(CLI::App& app, Context& context);    // export_command.cpp
void register_allocate(CLI::App& app, Context& context);  // allocate_command.cpp
/// coordinator, robot, fleet: the loop as processes on DDS (fleet_commands.cpp).
void register_fleet_commands(CLI::App& app, Context& context);
/// fleet-keys: the DDS Security files of a fleet (fleet_keys_command.cpp).
void register_fleet_keys(CLI::App& app, Context& context);

}  // namespace twtlkit::cli
