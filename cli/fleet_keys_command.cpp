// twtlkit fleet-keys DIR --scenario SCENARIO [--fleet NAME] [--domain D] [--days N]
//                  [--not-before T] [--not-after T] [--force]
// Writes the DDS Security key material of a fleet (fleet/dds security.hpp says what the documents
// allow): two CAs, a certificate and key for the coordinator and every robot of the scenario, the
// signed governance and permissions documents. Private keys get mode 0600. An existing key file is
// never replaced without --force. Exit 0 ok, 1 bad scenario, 2 bad usage or an unwritable DIR.
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <tuple>

#include "commands.hpp"
#include "io.hpp"
#include "twtlkit/fleet/dds/bus.hpp"
#include "twtlkit/fleet/dds/security.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"

namespace twtlkit::cli {

namespace {

struct FleetKeysArgs {
  std::string dir;
  std::string scenario;
  std::string fleet = "twtlkit";
  std::uint32_t domain = 0;
  double days = 3650;
  std::string not_before;
  std::string not_after;
  bool force = false;
};

/// Writes one file, a secret one created with mode 0600 from the start (never readable by others,
/// not even for a moment).
bool write_key_file(const std::filesystem::path& path, const fleet::dds::KeyFile& f, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) {
    error = path.parent_path().string() + ": cannot create directory: " + ec.message();
    return false;
  }
  std::filesystem::remove(path, ec);  // --force: a fresh file gets the fresh mode
  const mode_t old = umask(f.secret ? 077 : 022);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << f.contents;
    out.close();
    umask(old);
    if (!out) {
      error = path.string() + ": cannot write";
      return false;
    }
  }
  std::filesystem::permissions(path,
                               f.secret ? std::filesystem::perms::owner_read | std::filesystem::perms::owner_write
                                        : std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                              std::filesystem::perms::group_read | std::filesystem::perms::others_read,
                               ec);
  if (ec) {
    error = path.string() + ": cannot set its mode: " + ec.message();
    return false;
  }
  return true;
}

int run_fleet_keys(const FleetKeysArgs& a) {
  std::string error;
  const std::optional<std::string> text = read_text(a.scenario, error);
  if (!text) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  mdp::ScenarioReadResult read = mdp::read_scenario(*text, a.scenario == "-" ? "<stdin>" : a.scenario);
  if (!read.scenario) {
    std::cerr << logic::render(read.diagnostics);
    return 1;
  }
  if (std::string problem = fleet::dds::fleet_name_problem(a.fleet); !problem.empty()) {
    std::cerr << "error: --fleet: " << problem << "\n";
    return 2;
  }
  fleet::dds::FleetKeysSpec spec;
  spec.fleet = a.fleet;
  spec.domain = a.domain;
  for (const mdp::Robot& r : read.scenario->robots) spec.robots.push_back(r.id);
  const std::time_t now = std::time(nullptr);
  // An hour back by default: a machine whose clock is a little behind still accepts the files.
  spec.not_before = now - 3600;
  spec.not_after = now + static_cast<std::time_t>(a.days * 86400.0);
  for (const auto& [flag, value, out] : {std::tuple{"--not-before", &a.not_before, &spec.not_before},
                                         std::tuple{"--not-after", &a.not_after, &spec.not_after}}) {
    if (value->empty()) continue;
    const std::optional<std::time_t> t = fleet::dds::parse_utc_time(*value);
    if (!t) {
      std::cerr << "error: " << flag << ": '" << *value << "' is not a UTC time YYYY-MM-DDTHH:MM:SSZ\n";
      return 2;
    }
    *out = *t;
  }
  std::vector<fleet::dds::KeyFile> files;
  try {
    files = fleet::dds::make_fleet_keys(spec);
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  // Refuse before writing anything: a half-replaced key set would mix two CAs.
  const std::filesystem::path dir(a.dir);
  if (!a.force)
    for (const fleet::dds::KeyFile& f : files)
      if (std::error_code ec; std::filesystem::exists(dir / f.path, ec)) {
        std::cerr << "error: " << (dir / f.path).string()
                  << ": exists; pass --force to replace the fleet's keys (every participant then needs the new "
                     "files)\n";
        return 2;
      }
  for (const fleet::dds::KeyFile& f : files)
    if (!write_key_file(dir / f.path, f, error)) {
      std::cerr << "error: " << error << "\n";
      return 2;
    }
  std::cout << "twtlkit fleet-keys: " << files.size() << " files in " << a.dir << " for fleet '" << a.fleet
            << "' on DDS domain " << a.domain << ": coordinator and " << spec.robots.size()
            << " robot(s); private keys (mode 0600): identity_ca.key.pem, permissions_ca.key.pem (keep these "
               "off the robots), <participant>/key.pem\n";
  return 0;
}

}  // namespace

void register_fleet_keys(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand(
      "fleet-keys",
      "Write the DDS Security files of a fleet (identity and permissions CAs, a certificate and key "
      "per participant, signed governance and permissions) for coordinator/robot/fleet --security DIR");
  auto a = std::make_shared<FleetKeysArgs>();
  cmd->add_option("DIR", a->dir, "directory to write the files into")->required();
  cmd->add_option("--scenario", a->scenario, "scenario YAML file whose robots get keys ('-' = stdin)")->required();
  cmd->add_option("--fleet", a->fleet, "fleet name (the topics rt/twtlkit/<fleet>/… the documents allow)")
      ->capture_default_str();
  cmd->add_option("--domain", a->domain, "DDS domain id the documents allow (0 to 232)")
      ->check(CLI::Range(0u, 232u))
      ->capture_default_str();
  cmd->add_option("--days", a->days, "validity of certificates and grants, in days from now")
      ->check(CLI::Range(1e-6, 36500.0))
      ->capture_default_str();
  cmd->add_option("--not-before", a->not_before, "start of the validity, UTC YYYY-MM-DDTHH:MM:SSZ (default: an hour ago)");
  cmd->add_option("--not-after", a->not_after, "end of the validity, UTC YYYY-MM-DDTHH:MM:SSZ (overrides --days)");
  cmd->add_flag("--force", a->force, "replace existing key files");
  cmd->callback([&context, a] { context.exit_code = run_fleet_keys(*a); });
}

}  // namespace twtlkit::cli
