#pragma once
// DDS Security for the fleet (issue 11): the key material of a fleet and its checks, plain C++
// (OpenSSL's libcrypto and Fast DDS stay in fleet/dds/src).
//
// The OMG DDS Security 1.1 builtin plugins, as Fast DDS 2.9 ships them: authentication
// DDS:Auth:PKI-DH (X.509 identity certificates of an identity CA, ECDSA P-256 = prime256v1),
// access control DDS:Access:Permissions (a governance document and one permissions document per
// participant, S/MIME-signed by a permissions CA), cryptography DDS:Crypto:AES-GCM-GMAC.
//
// What the documents say (make_fleet_keys):
//   - governance, for the fleet's domain: unauthenticated participants are not allowed, joining
//     needs valid permissions, discovery and liveliness encrypted, RTPS messages signed, and on
//     every topic rt/twtlkit/<fleet>/* read and write access control with metadata and data
//     encrypted;
//   - the coordinator may publish coordinator_status, run_parameters and assignment and subscribe
//     to robot_presence, robot_stats and episode_outcome;
//   - a robot the reverse: publish robot_presence, robot_stats, episode_outcome; subscribe to
//     coordinator_status, run_parameters, assignment. Nothing else (default DENY). DDS permissions
//     are per topic, so which robot a sample speaks for is bound separately: every robot runs its
//     own participant with its own certificate, and the coordinator accepts a robot's
//     announcements, stats and outcomes only from a participant authenticated as that robot
//     (participant_key_matches).
//
// Files of a key directory DIR (security_files): DIR/identity_ca.pem, DIR/permissions_ca.pem,
// DIR/governance.p7s (+ .xml, the signed text for reading), and per participant DIR/<member>/
// cert.pem, key.pem, permissions.p7s (+ .xml), <member> = "coordinator" or "robot_<id>". The CAs'
// private keys DIR/*_ca.key.pem let an operator add or renew participants; they are not needed at
// run time and belong off the robots in a real deployment.

#include <array>
#include <cstdint>
#include <ctime>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace twtlkit::fleet::dds {

/// A participant of the fleet as the keys know it: the coordinator or one robot.
struct FleetMember {
  bool coordinator = false;
  std::string robot_id;  ///< the robot's scenario id (empty for the coordinator)
};

/// "coordinator" or "robot_<id>": the member's folder in a key directory and its subject's name.
[[nodiscard]] std::string member_name(const FleetMember& member);

/// The files Fast DDS's builtin plugins read for one participant (absolute or relative paths).
struct SecurityFiles {
  std::string identity_ca;
  std::string certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

/// The files of `member` in the key directory `dir` (layout above). Nothing is read.
[[nodiscard]] SecurityFiles security_files(const std::string& dir, const FleetMember& member);

/// OpenSSL failed where it should not (out of memory, a broken library).
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FleetKeysSpec {
  std::string fleet = "twtlkit";  ///< the topics' namespace rt/twtlkit/<fleet>/…
  std::uint32_t domain = 0;       ///< the DDS domain the governance and permissions allow
  std::vector<std::string> robots;  ///< robot ids of the scenario
  std::time_t not_before = 0;       ///< validity of every certificate and permissions grant
  std::time_t not_after = 0;
};

/// One file of a key directory: its path relative to the directory, its text, and whether it is a
/// private key (written with mode 0600).
struct KeyFile {
  std::string path;
  std::string contents;
  bool secret = false;
};

/// Fresh key material for a fleet: two self-signed CAs (identity, permissions; keyUsage
/// keyCertSign + digitalSignature — S/MIME verification of the documents needs the latter), an
/// ECDSA P-256 key and certificate signed by the identity CA for the coordinator and every robot,
/// the governance and one permissions document per participant, signed (S/MIME, detached, text)
/// by the permissions CA. Throws std::invalid_argument when not_after ≤ not_before or a name is
/// unusable, SecurityError when OpenSSL fails.
[[nodiscard]] std::vector<KeyFile> make_fleet_keys(const FleetKeysSpec& spec);

/// What is wrong with `files` for a participant of fleet `fleet` on DDS domain `domain` at time
/// `now`, checked as the plugins will check them but with a message that names the file: each
/// file exists and parses; the CAs and the certificate are valid now; the certificate chains to the
/// identity CA and the private key is its key; governance and permissions carry a valid S/MIME
/// signature of the permissions CA; the governance is for `domain` and the fleet's topics; the
/// permissions grant is for the certificate's subject, `domain`, and valid now. Empty: usable.
[[nodiscard]] std::string security_problem(const SecurityFiles& files, const std::string& fleet,
                                           std::uint32_t domain, std::time_t now);

/// The first 48 bits of the SHA-256 of a certificate's subject name (X509_NAME_digest): what
/// PKI-DH builds a participant's GUID prefix from (DDS Security 1.1, 9.3.3: the first bit 1, the
/// next 47 bits those of the hash). Fast DDS 2.9 refuses the handshake of a participant whose
/// GUID prefix does not carry its certificate's hash ("Bad participant_key's 47bits in c.pdata"),
/// so an authenticated participant's GUID prefix names its certificate.
using SubjectHash = std::array<std::uint8_t, 6>;
/// The subject hash of the certificate in `path`; nullopt with `problem` set (naming the file).
[[nodiscard]] std::optional<SubjectHash> subject_hash(const std::string& path, std::string& problem);
/// Whether the participant GUID prefix `prefix` carries `hash` (the 47 bits PKI-DH fixes).
[[nodiscard]] bool participant_key_matches(const std::array<std::uint8_t, 12>& prefix, const SubjectHash& hash);

/// "YYYY-MM-DDTHH:MM:SSZ" (UTC) to a time; nullopt when it is not such a time.
[[nodiscard]] std::optional<std::time_t> parse_utc_time(const std::string& text);

}  // namespace twtlkit::fleet::dds
