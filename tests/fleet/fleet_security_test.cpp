// DDS Security in the fleet (issue 11), as processes on loopback: keys of `twtlkit fleet-keys`
// written into each test's scratch directory at test time (none committed). A secured run gives
// the open run's results byte for byte; a participant without valid credentials (no --security,
// or keys of another CA) is not admitted and sees nothing of the run; a robot with valid
// credentials cannot speak for another robot (its claim is rejected); a robot's credentials cannot
// publish assignments (the fault injector tries, with a permissive governance of its own so that
// only the robots' check of its permissions stands in the way — and, as the control, with the
// coordinator's credentials, whose NaN assignments do arrive and are rejected); expired and wrongly
// signed files end the process with exit 2 and the file's name. Every process is bounded by its
// own timeouts and this test's watchdog (own PIDs only).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>

#include "process_test_util.hpp"

namespace twtlkit::cli {
namespace {

/// Runs fleet-keys for small.yaml into `keys` (fleet, domain, more flags); asserts success.
void make_keys(const fs::path& keys, const std::vector<std::string>& fleet, std::vector<std::string> more = {}) {
  const fs::path log = keys.string() + ".log";
  ASSERT_EQ(run(cat({"fleet-keys", keys.string(), "--scenario", kSmall}, fleet, more), log, 60s), 0) << slurp(log);
}

std::vector<std::string> secured(const fs::path& keys) { return {"--security", keys.string()}; }

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TEST(FleetSecurity, SecuredRunGivesTheOpenRunsResults) {
  const fs::path dir = scratch("security-same");
  const auto fleet = dds("sec_same", 180);
  make_keys(dir / "keys", fleet);
  // Two robot processes (d1 g1 | g2): a process hosting two robots runs two participants.
  const std::vector<std::string> flags{"--episodes", "100", "--iterations", "1", "--bounds", "adaptive",
                                       "--seed", "5", "--robots-per-process", "2", "--watchdog", "150"};
  auto t = Clock::now();
  ASSERT_EQ(run(cat({"fleet", kSmall, "--out", (dir / "secured").string()}, flags, fleet, secured(dir / "keys")),
                dir / "secured.log"),
            0)
      << slurp(dir / "secured.log") << slurp(dir / "secured/logs/coordinator.log");
  const double secured_seconds = seconds_since(t);
  t = Clock::now();
  ASSERT_EQ(run(cat({"fleet", kSmall, "--out", (dir / "open").string()}, flags, dds("sec_open", 180)),
                dir / "open.log"),
            0)
      << slurp(dir / "open.log");
  const double open_seconds = seconds_since(t);
  std::cout << "wall time: secured " << secured_seconds << " s, open " << open_seconds << " s\n";
  RecordProperty("secured_seconds", std::to_string(secured_seconds));
  RecordProperty("open_seconds", std::to_string(open_seconds));
  for (const char* f : {"rates.csv", "rewards.csv", "shares.csv"}) {
    ASSERT_TRUE(fs::exists(dir / "secured" / f)) << f;
    EXPECT_EQ(slurp(dir / "secured" / f), slurp(dir / "open" / f)) << f;
  }
  // Each says once at start which it is.
  EXPECT_NE(slurp(dir / "secured.log").find("DDS Security on with the files of"), std::string::npos);
  EXPECT_NE(slurp(dir / "secured/logs/coordinator.log").find("DDS Security (PKI-DH, Access-Permissions"),
            std::string::npos)
      << slurp(dir / "secured/logs/coordinator.log");
  EXPECT_NE(slurp(dir / "secured/logs/robots-00.log").find("robot_d1/cert.pem"), std::string::npos)
      << slurp(dir / "secured/logs/robots-00.log");
  EXPECT_NE(slurp(dir / "open.log").find("DDS Security is off: an open fleet"), std::string::npos)
      << slurp(dir / "open.log");
}

TEST(FleetSecurity, ParticipantsWithoutValidCredentialsAreNotAdmitted) {
  const fs::path dir = scratch("security-admission");
  const auto fleet = dds("sec_admit", 181);
  make_keys(dir / "keys", fleet);
  make_keys(dir / "other", fleet);  // same fleet and domain, other CAs: valid in themselves
  std::vector<Child> children;
  children.push_back(start("coordinator",
                           cat({"coordinator", kSmall, "--episodes", "5", "--iterations", "1", "--startup-timeout", "6"},
                               fleet, secured(dir / "keys")),
                           dir / "coordinator.log"));
  const std::vector<std::string> robot_timeout{"--coordinator-timeout", "12"};
  children.push_back(start("d1", cat({"robot", kSmall, "--id", "d1"}, fleet, robot_timeout, secured(dir / "keys")),
                           dir / "d1.log"));
  children.push_back(start("g1", cat({"robot", kSmall, "--id", "g1"}, fleet, robot_timeout, secured(dir / "other")),
                           dir / "g1.log"));
  children.push_back(start("g2", cat({"robot", kSmall, "--id", "g2"}, fleet, robot_timeout), dir / "g2.log"));
  supervise(children, Clock::now() + 60s, 3s, 0, 20s);
  const std::string coordinator = slurp(dir / "coordinator.log");
  EXPECT_EQ(children[0].exit_code, 1) << coordinator;
  EXPECT_NE(coordinator.find("robot(s) g1, g2 did not announce themselves within 6"), std::string::npos) << coordinator;
  EXPECT_NE(coordinator.find("accepted robot d1"), std::string::npos) << coordinator;
  EXPECT_EQ(coordinator.find("rejected a message"), std::string::npos) << "nothing of g1, g2 got through:\n"
                                                                        << coordinator;
  EXPECT_NE(slurp(dir / "d1.log").find("accepted by the coordinator"), std::string::npos) << slurp(dir / "d1.log");
  for (const char* outsider : {"g1", "g2"}) {
    const std::string log = slurp(dir / (std::string(outsider) + ".log"));
    // Saw nothing: not the coordinator's status (transient-local), not the abort.
    EXPECT_EQ(log.find("accepted by the coordinator"), std::string::npos) << log;
    EXPECT_EQ(log.find("aborted"), std::string::npos) << log;
    EXPECT_NE(log.find("timed out (no word from the coordinator"), std::string::npos) << log;
  }
  EXPECT_EQ(children[2].exit_code, 1);
  EXPECT_EQ(children[3].exit_code, 1);
}

TEST(FleetSecurity, ARobotCannotSpeakForAnotherRobot) {
  const fs::path dir = scratch("security-impostor");
  const auto fleet = dds("sec_impostor", 184);
  const fs::path keys = dir / "keys", impostor = dir / "impostor";
  make_keys(keys, fleet);
  // Valid files of the fleet, but robot g1's are robot d1's: a robot with valid credentials that
  // claims another robot's id. Every file checks out (they are d1's own, consistent).
  fs::copy(keys, impostor, fs::copy_options::recursive);
  fs::remove_all(impostor / "robot_g1");
  fs::copy(keys / "robot_d1", impostor / "robot_g1", fs::copy_options::recursive);
  std::vector<Child> children;
  children.push_back(start("coordinator",
                           cat({"coordinator", kSmall, "--episodes", "5", "--iterations", "1", "--startup-timeout", "6"},
                               fleet, secured(keys)),
                           dir / "coordinator.log"));
  const std::vector<std::string> robot_timeout{"--coordinator-timeout", "12"};
  children.push_back(start("d1 g2", cat({"robot", kSmall, "--id", "d1", "g2"}, fleet, robot_timeout, secured(keys)),
                           dir / "d1-g2.log"));
  children.push_back(start("g1 as d1", cat({"robot", kSmall, "--id", "g1"}, fleet, robot_timeout, secured(impostor)),
                           dir / "g1.log"));
  supervise(children, Clock::now() + 60s, 3s, 0, 20s);
  const std::string coordinator = slurp(dir / "coordinator.log");
  EXPECT_EQ(children[0].exit_code, 1) << coordinator;
  EXPECT_NE(coordinator.find("robot(s) g1 did not announce themselves within 6"), std::string::npos) << coordinator;
  EXPECT_NE(coordinator.find("(wrong identity): robot_presence of robot g1 from a participant whose certificate is "
                             "not robot g1's"),
            std::string::npos)
      << coordinator;
  // d1 and g2, in one process, are two participants with their own identities: both accepted.
  EXPECT_NE(coordinator.find("accepted robot d1"), std::string::npos) << coordinator;
  EXPECT_NE(coordinator.find("accepted robot g2"), std::string::npos) << coordinator;
  EXPECT_EQ(slurp(dir / "g1.log").find("accepted by the coordinator"), std::string::npos) << slurp(dir / "g1.log");
}

/// `keys`' governance with the assignment topic free of read and write access control, signed
/// with the fleet's permissions CA key by the `openssl` program: what a participant that skips its
/// own local checks amounts to. Returns its path.
fs::path permissive_governance(const fs::path& keys, const std::string& fleet) {
  std::string xml = slurp(keys / "governance.xml");
  const std::string wildcard = "        <topic_rule>\n          <topic_expression>rt/twtlkit/" + fleet + "/*";
  const std::size_t at = xml.find(wildcard);
  if (at == std::string::npos) throw std::runtime_error("governance.xml: no topic rule for the fleet");
  std::string rule = xml.substr(at, xml.find("</topic_rule>", at) + 14 - at);
  rule.replace(rule.find("/*</topic_expression>"), 2, "/assignment");
  for (const char* kind : {"read", "write"}) {
    const std::string on = std::string("<enable_") + kind + "_access_control>true";
    rule.replace(rule.find(on), on.size(), std::string("<enable_") + kind + "_access_control>false");
  }
  xml.insert(at, rule);
  const fs::path forged = keys / "forged-governance.xml", signed_doc = keys / "forged-governance.p7s";
  std::ofstream(forged) << xml;
  const std::string command = "openssl smime -sign -text -in " + forged.string() + " -signer " +
                              (keys / "permissions_ca.pem").string() + " -inkey " +
                              (keys / "permissions_ca.key.pem").string() + " -out " + signed_doc.string() +
                              " >" + keys.string() + "/forge.log 2>&1";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("openssl smime -sign failed");
  return signed_doc;
}

/// Runs the fault injector beside the fleet (bounded); its exit code, output in `log`.
int inject(const std::vector<std::string>& fleet, const fs::path& keys, const std::string& as,
           const fs::path& governance, const fs::path& log) {
  Child c;
  c.name = "fault injector as " + as;
  c.log = log.string();
  std::vector<std::string> argv{TWTLKIT_FAULT_INJECTOR, "--fleet", fleet[1], "--domain", fleet[3], "--rounds", "10",
                                "--timeout", "40", "--security", keys.string(), "--as", as};
  if (!governance.empty()) argv.insert(argv.end(), {"--governance", governance.string()});
  std::string error;
  if (!spawn(c, argv, error)) throw std::runtime_error(error);
  std::vector<Child> one{c};
  supervise(one, Clock::now() + 60s, 3s, 0, 0ms);
  return one[0].killed ? -1 : one[0].exit_code.value_or(-1);
}

TEST(FleetSecurity, ARobotsCredentialsCannotPublishAssignments) {
  const fs::path dir = scratch("security-assignments");
  const auto fleet = dds("sec_assign", 182);
  const fs::path keys = dir / "keys";
  make_keys(keys, fleet);
  std::vector<Child> children;
  // Paced (≥ 30 s) so that the run outlasts the three injections.
  children.push_back(start("coordinator",
                           cat({"coordinator", kSmall, "--episodes", "600", "--iterations", "1", "--bounds", "adaptive",
                                "--episode-period", "0.05", "--out", (dir / "out").string()},
                               fleet, secured(keys)),
                           dir / "coordinator.log"));
  children.push_back(start("robots", cat({"robot", kSmall, "--id", "d1", "g1", "g2"}, fleet, secured(keys)),
                           dir / "robots.log"));
  ASSERT_TRUE(wait_for(dir / "coordinator.log", "robots accepted; running")) << slurp(dir / "coordinator.log");
  const std::string rejected_nan = "(not finite): assignment of robot d1, episode 1: P[0] is nan";

  // 1. With d1's own files, the local plugin refuses the assignment writer outright.
  EXPECT_EQ(inject(fleet, keys, "d1", {}, dir / "inject-d1.log"), 3) << slurp(dir / "inject-d1.log");
  EXPECT_NE(slurp(dir / "inject-d1.log").find("refused locally"), std::string::npos) << slurp(dir / "inject-d1.log");
  // 2. d1's certificate and permissions with a permissive governance of its own: the writer exists
  //    and publishes, but no robot's reader matches it (their plugin checks d1's permissions).
  const fs::path forged = permissive_governance(keys, fleet[1]);
  ASSERT_EQ(inject(fleet, keys, "d1", forged, dir / "inject-d1-forged.log"), 0) << slurp(dir / "inject-d1-forged.log");
  EXPECT_NE(slurp(dir / "inject-d1-forged.log").find("as d1: 0 assignment readers matched; sent 10 rounds"),
            std::string::npos)
      << slurp(dir / "inject-d1-forged.log");
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(slurp(dir / "robots.log").find(rejected_nan), std::string::npos) << slurp(dir / "robots.log");
  // 3. The control: the coordinator's credentials may publish assignments; the robots receive the
  //    NaN ones and reject them (so the silence above is the permissions', not the injector's).
  ASSERT_EQ(inject(fleet, keys, "coordinator", {}, dir / "inject-coordinator.log"), 0)
      << slurp(dir / "inject-coordinator.log");
  EXPECT_NE(slurp(dir / "inject-coordinator.log").find("as coordinator: 3 assignment readers matched"),
            std::string::npos)
      << slurp(dir / "inject-coordinator.log");
  EXPECT_TRUE(wait_for(dir / "robots.log", rejected_nan, 20s)) << slurp(dir / "robots.log");

  supervise(children, Clock::now() + 90s, 3s, 0, 20s);
  EXPECT_EQ(children[0].exit_code, 0) << slurp(dir / "coordinator.log");
  EXPECT_EQ(children[1].exit_code, 0) << slurp(dir / "robots.log");
}

TEST(FleetSecurity, ExpiredAndWronglySignedFilesFailClearly) {
  const fs::path dir = scratch("security-files");
  const auto fleet = dds("sec_files", 183);
  const fs::path keys = dir / "keys", other = dir / "other", expired = dir / "expired";
  make_keys(keys, fleet);
  make_keys(other, fleet);
  make_keys(expired, fleet, {"--not-before", "2020-01-01T00:00:00Z", "--not-after", "2020-01-02T00:00:00Z"});
  // fleet-keys: private keys 0600, the rest readable; an existing key set is not replaced.
  struct stat st {};
  ASSERT_EQ(stat((keys / "robot_d1/key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(stat((keys / "identity_ca.key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(stat((keys / "robot_d1/cert.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  const std::string ca_before = slurp(keys / "identity_ca.pem");
  EXPECT_EQ(run(cat({"fleet-keys", keys.string(), "--scenario", kSmall}, fleet), dir / "again.log", 60s), 2);
  EXPECT_NE(slurp(dir / "again.log").find("identity_ca.pem: exists; pass --force"), std::string::npos)
      << slurp(dir / "again.log");
  EXPECT_EQ(slurp(keys / "identity_ca.pem"), ca_before);

  const auto robot = [&](const fs::path& k, const std::string& name) {
    return run(cat({"robot", kSmall, "--id", "d1", "--coordinator-timeout", "5"}, fleet, secured(k)), dir / name, 30s);
  };
  // Expired.
  EXPECT_EQ(robot(expired, "expired.log"), 2);
  EXPECT_NE(slurp(dir / "expired.log")
                .find("error: --security: robot d1: " + (expired / "identity_ca.pem").string() +
                      ": certificate expired on 2020-01-02 00:00:00 UTC"),
            std::string::npos)
      << slurp(dir / "expired.log");
  // A certificate (and its key) of another identity CA.
  fs::copy_file(other / "robot_d1/cert.pem", keys / "robot_d1/cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(other / "robot_d1/key.pem", keys / "robot_d1/key.pem", fs::copy_options::overwrite_existing);
  EXPECT_EQ(robot(keys, "other-ca.log"), 2);
  EXPECT_NE(slurp(dir / "other-ca.log")
                .find((keys / "robot_d1/cert.pem").string() + ": not a certificate of the identity CA " +
                      (keys / "identity_ca.pem").string()),
            std::string::npos)
      << slurp(dir / "other-ca.log");
  // The launcher checks every process's files before it starts any.
  EXPECT_EQ(run(cat({"fleet", kSmall, "--episodes", "5", "--watchdog", "30"}, fleet, secured(keys)), dir / "fleet.log",
                60s),
            2);
  EXPECT_NE(slurp(dir / "fleet.log").find("robot d1: " + (keys / "robot_d1/cert.pem").string()), std::string::npos)
      << slurp(dir / "fleet.log");
  EXPECT_EQ(slurp(dir / "fleet.log").find("started"), std::string::npos) << slurp(dir / "fleet.log");
  // Permissions signed by another permissions CA.
  fs::copy_file(other / "coordinator/permissions.p7s", keys / "coordinator/permissions.p7s",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(run(cat({"coordinator", kSmall, "--episodes", "5"}, fleet, secured(keys)), dir / "coordinator.log", 30s), 2);
  EXPECT_NE(slurp(dir / "coordinator.log")
                .find((keys / "coordinator/permissions.p7s").string() +
                      ": its signature does not verify against the permissions CA"),
            std::string::npos)
      << slurp(dir / "coordinator.log");
  // A directory without keys.
  EXPECT_EQ(robot(dir / "nowhere", "nowhere.log"), 2);
  EXPECT_NE(slurp(dir / "nowhere.log").find((dir / "nowhere/identity_ca.pem").string() + ": no such file"),
            std::string::npos)
      << slurp(dir / "nowhere.log");
}

}  // namespace
}  // namespace twtlkit::cli
