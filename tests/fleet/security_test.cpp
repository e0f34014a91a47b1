// DDS Security key material (fleet/dds security.hpp): what make_fleet_keys writes is accepted by an
// independent implementation, the `openssl` program (certificate chains, S/MIME signatures, the
// curve), and security_problem finds every kind of bad file and names it: missing, another CA,
// expired (the certificate alone, the CA valid), not yet valid, tampered document, another
// participant's permissions or key, another domain or fleet.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "twtlkit/fleet/dds/security.hpp"

namespace twtlkit::fleet::dds {
namespace {

namespace fs = std::filesystem;

const std::time_t kNow = 1'800'000'000;  // 2027-01-15, a fixed "now" for the checks
const std::time_t kDay = 86400;

FleetKeysSpec spec(const std::string& fleet = "sec") {
  FleetKeysSpec s;
  s.fleet = fleet;
  s.domain = 42;
  s.robots = {"d1", "g1"};
  s.not_before = kNow - kDay;
  s.not_after = kNow + 30 * kDay;
  return s;
}

fs::path write_keys(const std::string& name, const FleetKeysSpec& s) {
  // One folder per name, every name used by one test only (ctest may run the tests at once).
  const fs::path dir = fs::temp_directory_path() / "twtlkit-security-test" / name;
  fs::remove_all(dir);
  for (const KeyFile& f : make_fleet_keys(s)) {
    fs::create_directories((dir / f.path).parent_path());
    std::ofstream(dir / f.path, std::ios::binary) << f.contents;
  }
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// S/MIME text content travels in canonical form (CRLF line ends); the signed text with LF ends.
std::string lf(std::string text) {
  std::erase(text, '\r');
  return text;
}

/// Runs a shell command (the `openssl` oracle); its exit code, output in `out`.
int shell(const std::string& command, std::string& out) {
  const fs::path log = fs::temp_directory_path() / ("twtlkit-security-test-" + std::to_string(getpid()) + ".out");
  const int rc = std::system((command + " >" + log.string() + " 2>&1").c_str());
  out = slurp(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string problem(const fs::path& dir, const FleetMember& m, std::time_t now = kNow, std::uint32_t domain = 42,
                    const std::string& fleet = "sec") {
  return security_problem(security_files(dir.string(), m), fleet, domain, now);
}

TEST(SecurityKeys, KeysAreAcceptedByOpensslAndByTheCheck) {
  const fs::path dir = write_keys("good", spec());
  std::string out;
  for (const char* m : {"coordinator", "robot_d1", "robot_g1"}) {
    const fs::path d = dir / m;
    // The `openssl` program as the oracle; its own clock is real time, inside the validity window
    // only when kNow is near, so the time checks are asked of it with -attime.
    EXPECT_EQ(shell("openssl verify -attime " + std::to_string(kNow) + " -CAfile " + (dir / "identity_ca.pem").string() +
                        " " + (d / "cert.pem").string(),
                    out),
              0)
        << out;
    EXPECT_EQ(shell("openssl smime -verify -attime " + std::to_string(kNow) + " -in " +
                        (d / "permissions.p7s").string() + " -CAfile " + (dir / "permissions_ca.pem").string() +
                        " -text -out " + (d / "verified.xml").string(),
                    out),
              0)
        << out;
    EXPECT_EQ(lf(slurp(d / "verified.xml")), slurp(d / "permissions.xml")) << m;
    EXPECT_EQ(shell("openssl x509 -noout -text -in " + (d / "cert.pem").string(), out), 0);
    EXPECT_NE(out.find("prime256v1"), std::string::npos) << out;
    EXPECT_NE(out.find("Subject: CN = " + std::string(m) + ".sec.twtlkit"), std::string::npos) << out;
  }
  EXPECT_EQ(shell("openssl smime -verify -attime " + std::to_string(kNow) + " -in " + (dir / "governance.p7s").string() +
                      " -CAfile " + (dir / "permissions_ca.pem").string() + " -text -out " +
                      (dir / "verified.xml").string(),
                  out),
            0)
      << out;
  EXPECT_EQ(lf(slurp(dir / "verified.xml")), slurp(dir / "governance.xml"));
  const std::string governance = slurp(dir / "governance.xml");
  for (const char* rule : {"<allow_unauthenticated_participants>false", "<discovery_protection_kind>ENCRYPT",
                           "<data_protection_kind>ENCRYPT", "<enable_write_access_control>true",
                           "<topic_expression>rt/twtlkit/sec/*", "<id>42</id>"})
    EXPECT_NE(governance.find(rule), std::string::npos) << rule;
  // Who may publish what: the robot's topics for robots, the coordinator's for the coordinator.
  const std::string robot = slurp(dir / "robot_d1/permissions.xml");
  const std::string publish = robot.substr(robot.find("<publish>"), robot.find("</publish>") - robot.find("<publish>"));
  EXPECT_NE(publish.find("rt/twtlkit/sec/robot_stats"), std::string::npos);
  EXPECT_EQ(publish.find("rt/twtlkit/sec/assignment"), std::string::npos) << publish;
  const std::string boss = slurp(dir / "coordinator/permissions.xml");
  const std::string boss_pub = boss.substr(boss.find("<publish>"), boss.find("</publish>") - boss.find("<publish>"));
  EXPECT_NE(boss_pub.find("rt/twtlkit/sec/assignment"), std::string::npos);
  EXPECT_EQ(boss_pub.find("rt/twtlkit/sec/robot_stats"), std::string::npos);

  EXPECT_EQ(problem(dir, {true, {}}), "");
  EXPECT_EQ(problem(dir, {false, "d1"}), "");
  EXPECT_EQ(problem(dir, {false, "g1"}), "");
}

TEST(SecurityKeys, BadFilesAreNamed) {
  const fs::path dir = write_keys("bad", spec());
  const fs::path other = write_keys("other", spec());  // same fleet, another pair of CAs
  const FleetMember d1{false, "d1"};
  // Missing.
  EXPECT_EQ(problem(dir, {false, "x9"}), (dir / "robot_x9/cert.pem").string() + ": no such file");
  // Another identity CA's certificate (with its own key, so only the chain is wrong).
  fs::copy_file(other / "robot_d1/cert.pem", dir / "robot_d1/cert.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(problem(dir, d1).find((dir / "robot_d1/cert.pem").string() + ": not a certificate of the identity CA"),
            std::string::npos)
      << problem(dir, d1);
  fs::copy_file(other / "robot_d1/key.pem", dir / "robot_d1/key.pem", fs::copy_options::overwrite_existing);
  EXPECT_NE(problem(dir, d1).find("not a certificate of the identity CA"), std::string::npos);
  // Back to its own certificate, another participant's key.
  const fs::path good = write_keys("good2", spec());
  fs::remove_all(dir);
  fs::copy(good, dir, fs::copy_options::recursive);
  fs::copy_file(dir / "robot_g1/key.pem", dir / "robot_d1/key.pem", fs::copy_options::overwrite_existing);
  EXPECT_EQ(problem(dir, d1), (dir / "robot_d1/key.pem").string() + ": not the private key of " +
                                  (dir / "robot_d1/cert.pem").string());
  fs::copy_file(good / "robot_d1/key.pem", dir / "robot_d1/key.pem", fs::copy_options::overwrite_existing);
  // Permissions signed by another permissions CA; another participant's permissions.
  fs::copy_file(other / "robot_d1/permissions.p7s", dir / "robot_d1/permissions.p7s",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(problem(dir, d1).find((dir / "robot_d1/permissions.p7s").string() +
                                  ": its signature does not verify against the permissions CA"),
            std::string::npos)
      << problem(dir, d1);
  fs::copy_file(dir / "robot_g1/permissions.p7s", dir / "robot_d1/permissions.p7s",
                fs::copy_options::overwrite_existing);
  EXPECT_NE(problem(dir, d1).find("grants 'CN=robot_g1.sec.twtlkit', not the certificate's subject "
                                  "'CN=robot_d1.sec.twtlkit'"),
            std::string::npos)
      << problem(dir, d1);
  fs::copy_file(good / "robot_d1/permissions.p7s", dir / "robot_d1/permissions.p7s",
                fs::copy_options::overwrite_existing);
  // A tampered governance: one topic rule weakened after signing.
  std::string g = slurp(dir / "governance.p7s");
  g.replace(g.find("<enable_write_access_control>true"), 34, "<enable_write_access_control>fals");
  std::ofstream(dir / "governance.p7s", std::ios::binary) << g;
  EXPECT_NE(problem(dir, d1).find((dir / "governance.p7s").string() + ": its signature does not verify"),
            std::string::npos)
      << problem(dir, d1);
  fs::copy_file(good / "governance.p7s", dir / "governance.p7s", fs::copy_options::overwrite_existing);
  EXPECT_EQ(problem(dir, d1), "");
  // Another domain, another fleet.
  EXPECT_EQ(problem(dir, d1, kNow, 43), (dir / "governance.p7s").string() + ": not for DDS domain 43");
  EXPECT_NE(problem(dir, d1, kNow, 42, "lab").find("governance.p7s: not for fleet 'lab'"), std::string::npos);
  // Garbage where a certificate should be.
  std::ofstream(dir / "robot_d1/cert.pem") << "not a certificate\n";
  EXPECT_NE(problem(dir, d1).find("robot_d1/cert.pem: not a PEM X.509 certificate"), std::string::npos);
}

TEST(SecurityKeys, ValidityIsChecked) {
  const fs::path dir = write_keys("times", spec());
  // Every file valid from kNow − 1 day to kNow + 30 days: before and after, the CA is named first.
  EXPECT_EQ(problem(dir, {true, {}}, kNow + 31 * kDay),
            (dir / "identity_ca.pem").string() + ": certificate expired on 2027-02-14 08:00:00 UTC");
  EXPECT_NE(problem(dir, {true, {}}, kNow - 2 * kDay).find("identity_ca.pem: certificate not valid before"),
            std::string::npos);
  // A robot certificate alone expired (re-issued by the fleet's identity CA with the `openssl`
  // program, valid 1 day from real time), its CA valid: at real time + 2 days it is expired.
  const std::time_t real_now = std::time(nullptr);
  FleetKeysSpec s = spec();
  s.not_before = real_now - kDay;
  s.not_after = real_now + 30 * kDay;
  const fs::path fresh = write_keys("fresh", s);
  std::string out;
  const fs::path d1 = fresh / "robot_d1";
  ASSERT_EQ(shell("openssl x509 -x509toreq -in " + (d1 / "cert.pem").string() + " -signkey " +
                      (d1 / "key.pem").string() + " -out " + (d1 / "req.pem").string() +
                      " && openssl x509 -req -in " + (d1 / "req.pem").string() + " -CA " +
                      (fresh / "identity_ca.pem").string() + " -CAkey " + (fresh / "identity_ca.key.pem").string() +
                      " -days 1 -out " + (d1 / "cert.pem").string(),
                  out),
            0)
      << out;
  // Checked at a time after the re-issue: `openssl` dates the new certificate from its own clock
  // (real_now may be a second earlier than that).
  const std::time_t issued = std::time(nullptr);
  EXPECT_EQ(problem(fresh, {false, "d1"}, issued, 42), "");
  const std::string expired = problem(fresh, {false, "d1"}, issued + 2 * kDay, 42);
  EXPECT_NE(expired.find((d1 / "cert.pem").string() + ": certificate expired on"), std::string::npos) << expired;
  // The permissions grant's own window is checked too: robot g1's grant re-signed by the
  // `openssl` program with a validity ending in 1 day, its certificate valid 30 days.
  const fs::path g1 = fresh / "robot_g1";
  std::string xml = slurp(g1 / "permissions.xml");
  const std::size_t at = xml.find("<not_after>") + 11;
  std::tm tm{};
  const std::time_t end = real_now + kDay;
  gmtime_r(&end, &tm);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S", &tm);
  xml.replace(at, 19, when);
  std::ofstream(g1 / "short.xml", std::ios::binary) << xml;
  ASSERT_EQ(shell("openssl smime -sign -text -in " + (g1 / "short.xml").string() + " -signer " +
                      (fresh / "permissions_ca.pem").string() + " -inkey " +
                      (fresh / "permissions_ca.key.pem").string() + " -out " + (g1 / "permissions.p7s").string(),
                  out),
            0)
      << out;
  EXPECT_EQ(problem(fresh, {false, "g1"}, real_now, 42), "");
  EXPECT_EQ(problem(fresh, {false, "g1"}, real_now + 2 * kDay, 42),
            (g1 / "permissions.p7s").string() + ": its grant is expired since " + when + " UTC");
}

TEST(SecurityKeys, ParticipantKeyCarriesTheSubjectHash) {
  // The oracle: the DER encoding of the subject Name CN=robot_d1.sec.twtlkit written out by hand
  // (SEQUENCE { SET { SEQUENCE { OID 2.5.4.3, UTF8String } } }), hashed by the `openssl` program.
  const fs::path dir = write_keys("hash", spec());
  std::string out, problem;
  const std::optional<SubjectHash> h = subject_hash((dir / "robot_d1/cert.pem").string(), problem);
  ASSERT_TRUE(h) << problem;
  const std::string cn = "robot_d1.sec.twtlkit";
  const auto n = static_cast<char>(cn.size());
  std::string der{0x30, static_cast<char>(n + 11), 0x31, static_cast<char>(n + 9), 0x30, static_cast<char>(n + 7),
                  0x06, 0x03, 0x55, 0x04, 0x03, 0x0c, n};
  der += cn;
  std::ofstream(dir / "subject.der", std::ios::binary) << der;
  ASSERT_EQ(shell("openssl dgst -sha256 -r " + (dir / "subject.der").string(), out), 0) << out;
  char hex[13] = {};
  for (std::size_t i = 0; i < 6; ++i) std::snprintf(hex + 2 * i, 3, "%02x", (*h)[i]);
  EXPECT_EQ(out.substr(0, 12), std::string(hex)) << out;
  // A GUID prefix as PKI-DH builds it: bit 0 set, bits 1…47 the hash's first 47 bits, the rest free.
  std::array<std::uint8_t, 12> prefix{};
  prefix[0] = static_cast<std::uint8_t>(0x80 | ((*h)[0] >> 1));
  for (std::size_t i = 1; i < 6; ++i)
    prefix[i] = static_cast<std::uint8_t>(((*h)[i - 1] << 7) | ((*h)[i] >> 1));
  for (std::size_t i = 6; i < 12; ++i) prefix[i] = static_cast<std::uint8_t>(17 * i);
  EXPECT_TRUE(participant_key_matches(prefix, *h));
  std::array<std::uint8_t, 12> other = prefix;
  other[6] ^= 0xff;  // past the 48 bits PKI-DH fixes: the participant's own
  EXPECT_TRUE(participant_key_matches(other, *h));
  for (std::size_t bit = 0; bit < 47; ++bit) {  // any of the 47 fixed bits flipped: another subject
    other = prefix;
    other[(bit + 1) / 8] ^= static_cast<std::uint8_t>(0x80 >> ((bit + 1) % 8));
    EXPECT_FALSE(participant_key_matches(other, *h)) << bit;
  }
  other = prefix;
  other[0] &= 0x7f;  // not a PKI-DH participant key at all
  EXPECT_FALSE(participant_key_matches(other, *h));
  const std::optional<SubjectHash> g = subject_hash((dir / "robot_g1/cert.pem").string(), problem);
  ASSERT_TRUE(g);
  EXPECT_NE(*g, *h);
  EXPECT_FALSE(participant_key_matches(prefix, *g));
  EXPECT_FALSE(subject_hash((dir / "nope.pem").string(), problem));
  EXPECT_EQ(problem, (dir / "nope.pem").string() + ": no such file");
}

TEST(SecurityKeys, MakeRefusesAnEmptyWindowAndABadFleet) {
  FleetKeysSpec s = spec();
  s.not_after = s.not_before;
  EXPECT_THROW((void)make_fleet_keys(s), std::invalid_argument);
  EXPECT_THROW((void)make_fleet_keys(spec("no-dash")), std::invalid_argument);
  EXPECT_EQ(parse_utc_time("2027-01-15T08:00:00Z"), std::optional<std::time_t>(1'800'000'000));
  EXPECT_EQ(parse_utc_time("2027-01-15 08:00:00"), std::nullopt);
  EXPECT_EQ(parse_utc_time("2027-01-15T08:00:00Zjunk"), std::nullopt);
}

}  // namespace
}  // namespace twtlkit::fleet::dds
