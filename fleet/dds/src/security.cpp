// DDS Security key material and its checks (security.hpp), on OpenSSL 3's libcrypto. Written
// with the library rather than by running the `openssl` program: one process, no shell quoting,
// no dependence on a binary on PATH, and the same calls serve the checks a participant makes
// before Fast DDS sees the files (Fast DDS only logs "cannot create participant" on failure).
#include "twtlkit/fleet/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "twtlkit/fleet/dds/bus.hpp"

namespace twtlkit::fleet::dds {

namespace {

// ---------------------------------------------------------------- OpenSSL handles

template <auto Free>
struct Deleter {
  template <typename T>
  void operator()(T* p) const {
    Free(p);
  }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;
using Extension = std::unique_ptr<X509_EXTENSION, Deleter<X509_EXTENSION_free>>;
using BigNum = std::unique_ptr<BIGNUM, Deleter<BN_free>>;

/// The oldest queued OpenSSL error, the queue cleared.
std::string openssl_error() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown OpenSSL error";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

[[noreturn]] void fail(const std::string& what) { throw SecurityError(what + ": " + openssl_error()); }

Bio memory_bio(const std::string& text = {}) {
  Bio bio(text.empty() ? BIO_new(BIO_s_mem()) : BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!bio) fail("BIO_new");
  return bio;
}

std::string bio_text(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// ---------------------------------------------------------------- times

std::string utc(std::time_t t, const char* format) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream out;
  out << std::put_time(&tm, format);
  return out.str();
}

/// An ASN.1 time as "YYYY-MM-DD HH:MM:SS UTC".
std::string asn1_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (!ASN1_TIME_to_tm(t, &tm)) return "(unreadable time)";
  std::ostringstream out;
  out << std::put_time(&tm, "%Y-%m-%d %H:%M:%S UTC");
  return out.str();
}

// ---------------------------------------------------------------- making

Key new_key() {
  // ECDSA over prime256v1 (NIST P-256), the curve the PKI-DH plugin signs its handshake with.
  Key key(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"));
  if (!key) fail("EC key generation");
  return key;
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  Extension ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
  if (!ext || !X509_add_ext(cert, ext.get(), -1)) fail(std::string("certificate extension ") + value);
}

/// A certificate for `key` named `common_name`, signed by `issuer` (its certificate and key;
/// nullptr: self-signed) and valid over the spec's window.
Cert new_certificate(const std::string& common_name, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
                     bool ca, const FleetKeysSpec& spec) {
  Cert cert(X509_new());
  if (!cert || !X509_set_version(cert.get(), X509_VERSION_3)) fail("X509_new");
  unsigned char serial[16];
  if (RAND_bytes(serial, sizeof serial) != 1) fail("RAND_bytes");
  serial[0] &= 0x7f;  // positive
  BigNum bn(BN_bin2bn(serial, sizeof serial, nullptr));
  if (!bn || !BN_to_ASN1_INTEGER(bn.get(), X509_get_serialNumber(cert.get()))) fail("serial number");
  X509_NAME* name = X509_get_subject_name(cert.get());
  if (!X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                                  reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1, 0))
    fail("subject " + common_name);
  if (!X509_set_issuer_name(cert.get(), issuer ? X509_get_subject_name(issuer) : name)) fail("issuer");
  if (!ASN1_TIME_set(X509_getm_notBefore(cert.get()), spec.not_before) ||
      !ASN1_TIME_set(X509_getm_notAfter(cert.get()), spec.not_after))
    fail("validity");
  if (!X509_set_pubkey(cert.get(), key)) fail("public key");
  X509* signer = issuer ? issuer : cert.get();
  add_extension(cert.get(), signer, NID_basic_constraints, ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  // A CA signs certificates and (the permissions CA) the S/MIME documents: digitalSignature is
  // needed for the latter ("unsuitable certificate purpose" otherwise, NOTES.md).
  add_extension(cert.get(), signer, NID_key_usage,
                ca ? "critical,keyCertSign,cRLSign,digitalSignature" : "critical,digitalSignature,keyAgreement");
  add_extension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (issuer) add_extension(cert.get(), signer, NID_authority_key_identifier, "keyid:always");
  if (!X509_sign(cert.get(), issuer_key ? issuer_key : key, EVP_sha256())) fail("signing " + common_name);
  return cert;
}

std::string pem(X509* cert) {
  Bio out = memory_bio();
  if (!PEM_write_bio_X509(out.get(), cert)) fail("PEM_write_bio_X509");
  return bio_text(out.get());
}

std::string pem(EVP_PKEY* key) {
  Bio out = memory_bio();
  if (!PEM_write_bio_PrivateKey(out.get(), key, nullptr, nullptr, 0, nullptr, nullptr))
    fail("PEM_write_bio_PrivateKey");
  return bio_text(out.get());
}

/// `text` signed by `cert`/`key`: S/MIME, detached, text — what `openssl smime -sign -text` writes
/// and what the Access-Permissions plugin reads.
std::string smime_sign(const std::string& text, X509* cert, EVP_PKEY* key) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in = memory_bio(text);
  Pkcs7 p7(PKCS7_sign(cert, key, nullptr, in.get(), flags));
  if (!p7) fail("PKCS7_sign");
  Bio out = memory_bio();
  if (!SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags)) fail("SMIME_write_PKCS7");
  return bio_text(out.get());
}

const char* kXmlHead = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

std::string governance_xml(const FleetKeysSpec& spec) {
  std::ostringstream x;
  x << kXmlHead
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/"
       "omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << "      <domains><id>" << spec.domain << "</id></domains>\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>rt/twtlkit/" << spec.fleet << "/*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

void topic_list(std::ostringstream& x, const char* kind, const std::string& fleet,
                const std::vector<Topic>& topics) {
  x << "        <" << kind << ">\n          <topics>\n";
  for (Topic t : topics) x << "            <topic>" << topic_name(fleet, t) << "</topic>\n";
  x << "          </topics>\n        </" << kind << ">\n";
}

std::string permissions_xml(const FleetKeysSpec& spec, const std::string& member, const std::string& subject) {
  const std::vector<Topic> robot_pub(std::begin(kRobotPublishes), std::end(kRobotPublishes));
  const std::vector<Topic> robot_sub(std::begin(kRobotSubscribes), std::end(kRobotSubscribes));
  const bool coordinator = member == member_name({true, {}});
  std::ostringstream x;
  x << kXmlHead
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-Security/20170801/"
       "omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << member << "\">\n"
    << "      <subject_name>" << subject << "</subject_name>\n"
    << "      <validity>\n"
    << "        <not_before>" << utc(spec.not_before, "%Y-%m-%dT%H:%M:%S") << "</not_before>\n"
    << "        <not_after>" << utc(spec.not_after, "%Y-%m-%dT%H:%M:%S") << "</not_after>\n"
    << "      </validity>\n"
    << "      <allow_rule>\n"
    << "        <domains><id>" << spec.domain << "</id></domains>\n";
  topic_list(x, "publish", spec.fleet, coordinator ? robot_sub : robot_pub);
  topic_list(x, "subscribe", spec.fleet, coordinator ? robot_pub : robot_sub);
  x << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

/// The certificate subject's common name of `member` in `fleet`. The subject is this one CN
/// attribute only, so that every textual form of it (RFC 2253, OpenSSL's one-line form) is the
/// string the permissions document names.
std::string common_name(const std::string& fleet, const std::string& member) {
  return member + "." + fleet + ".twtlkit";
}

// ---------------------------------------------------------------- checking

/// A file's bytes, or a problem naming it.
std::optional<std::string> read_file(const std::string& path, std::string& problem) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    problem = path + ": " + (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file");
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in) {
    problem = path + ": cannot be read";
    return std::nullopt;
  }
  return s.str();
}

Cert read_certificate(const std::string& path, std::string& problem) {
  const std::optional<std::string> text = read_file(path, problem);
  if (!text) return nullptr;
  Bio in = memory_bio(*text);
  Cert cert(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
  if (!cert) problem = path + ": not a PEM X.509 certificate (" + openssl_error() + ")";
  return cert;
}

/// Valid at `now`? Empty, or what is wrong.
std::string validity_problem(X509* cert, const std::string& path, std::time_t now) {
  std::time_t t = now;
  if (X509_cmp_time(X509_get0_notAfter(cert), &t) < 0)
    return path + ": certificate expired on " + asn1_text(X509_get0_notAfter(cert));
  if (X509_cmp_time(X509_get0_notBefore(cert), &t) > 0)
    return path + ": certificate not valid before " + asn1_text(X509_get0_notBefore(cert));
  return {};
}

std::string subject_text(X509* cert) {
  Bio out = memory_bio();
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  return bio_text(out.get());
}

/// The text `path` signs, verified against `ca` (S/MIME as smime_sign writes it).
std::optional<std::string> verified_document(const std::string& path, X509* ca, const std::string& ca_path,
                                             std::time_t now, std::string& problem) {
  const std::optional<std::string> bytes = read_file(path, problem);
  if (!bytes) return std::nullopt;
  Bio in = memory_bio(*bytes);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    problem = path + ": not an S/MIME signed document (" + openssl_error() + ")";
    return std::nullopt;
  }
  Store store(X509_STORE_new());
  if (!store || !X509_STORE_add_cert(store.get(), ca)) fail("X509_STORE");
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  Bio out = memory_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    problem = path + ": its signature does not verify against the permissions CA " + ca_path + " (" +
              openssl_error() + ")";
    return std::nullopt;
  }
  return bio_text(out.get());
}

/// The trimmed text between <tag> and </tag>, the first such element; nullopt if none.
std::optional<std::string> element(const std::string& xml, const std::string& tag) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const std::size_t a = xml.find(open);
  if (a == std::string::npos) return std::nullopt;
  const std::size_t b = xml.find(close, a + open.size());
  if (b == std::string::npos) return std::nullopt;
  std::string v = xml.substr(a + open.size(), b - a - open.size());
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  v.erase(v.begin(), std::find_if(v.begin(), v.end(), not_space));
  v.erase(std::find_if(v.rbegin(), v.rend(), not_space).base(), v.end());
  return v;
}

/// Whether a governance or permissions text covers `domain` (an <id> equal to it, or any
/// <id_range>, which this check leaves to the plugin) and names the fleet's topics when it names
/// twtlkit topics at all.
std::string scope_problem(const std::string& xml, const std::string& path, const std::string& fleet,
                          std::uint32_t domain) {
  bool domain_ok = xml.find("<id_range>") != std::string::npos;
  for (std::size_t at = xml.find("<id>"); !domain_ok && at != std::string::npos; at = xml.find("<id>", at + 1))
    domain_ok = element(xml.substr(at), "id") == std::to_string(domain);
  if (!domain_ok) return path + ": not for DDS domain " + std::to_string(domain);
  if (xml.find("rt/twtlkit/") != std::string::npos && xml.find("rt/twtlkit/" + fleet + "/") == std::string::npos)
    return path + ": not for fleet '" + fleet + "' (its topics are not rt/twtlkit/" + fleet + "/…)";
  return {};
}

}  // namespace

std::string member_name(const FleetMember& member) {
  return member.coordinator ? "coordinator" : "robot_" + member.robot_id;
}

SecurityFiles security_files(const std::string& dir, const FleetMember& member) {
  const std::filesystem::path d(dir), m = d / member_name(member);
  return {(d / "identity_ca.pem").string(), (m / "cert.pem").string(),       (m / "key.pem").string(),
          (d / "permissions_ca.pem").string(), (d / "governance.p7s").string(), (m / "permissions.p7s").string()};
}

std::optional<SubjectHash> subject_hash(const std::string& path, std::string& problem) {
  const Cert cert = read_certificate(path, problem);
  if (!cert) return std::nullopt;
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!X509_NAME_digest(X509_get_subject_name(cert.get()), EVP_sha256(), md, &length) || length < 6)
    fail("X509_NAME_digest");
  SubjectHash h{};
  std::copy(md, md + h.size(), h.begin());
  return h;
}

bool participant_key_matches(const std::array<std::uint8_t, 12>& prefix, const SubjectHash& hash) {
  // prefix bit 0 is 1, prefix bits 1…47 are hash bits 0…46 (the rest is the participant's own).
  if ((prefix[0] & 0x80) == 0) return false;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto shifted = static_cast<std::uint8_t>((prefix[i] << 1) | (i + 1 < 6 ? prefix[i + 1] >> 7 : 0));
    const std::uint8_t mask = i == 5 ? 0xFE : 0xFF;
    if ((shifted & mask) != (hash[i] & mask)) return false;
  }
  return true;
}

std::optional<std::time_t> parse_utc_time(const std::string& text) {
  std::tm tm{};
  std::istringstream in(text);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  if (in.fail() || in.peek() != std::char_traits<char>::eof()) return std::nullopt;
  return timegm(&tm);
}

std::vector<KeyFile> make_fleet_keys(const FleetKeysSpec& spec) {
  if (spec.not_after <= spec.not_before)
    throw std::invalid_argument("the validity ends (" + utc(spec.not_after, "%FT%TZ") + ") before it begins (" +
                                utc(spec.not_before, "%FT%TZ") + ")");
  if (std::string problem = fleet_name_problem(spec.fleet); !problem.empty()) throw std::invalid_argument(problem);
  std::vector<KeyFile> files;
  const Key identity_key = new_key(), permissions_key = new_key();
  const Cert identity_ca = new_certificate("identity CA." + spec.fleet + ".twtlkit", identity_key.get(), nullptr,
                                           nullptr, true, spec);
  const Cert permissions_ca = new_certificate("permissions CA." + spec.fleet + ".twtlkit", permissions_key.get(),
                                              nullptr, nullptr, true, spec);
  files.push_back({"identity_ca.pem", pem(identity_ca.get()), false});
  files.push_back({"identity_ca.key.pem", pem(identity_key.get()), true});
  files.push_back({"permissions_ca.pem", pem(permissions_ca.get()), false});
  files.push_back({"permissions_ca.key.pem", pem(permissions_key.get()), true});
  const std::string governance = governance_xml(spec);
  files.push_back({"governance.xml", governance, false});
  files.push_back({"governance.p7s", smime_sign(governance, permissions_ca.get(), permissions_key.get()), false});

  std::vector<FleetMember> members{{true, {}}};
  for (const std::string& id : spec.robots) members.push_back({false, id});
  for (const FleetMember& m : members) {
    const std::string name = member_name(m);
    const Key key = new_key();
    const Cert cert = new_certificate(common_name(spec.fleet, name), key.get(), identity_ca.get(),
                                      identity_key.get(), false, spec);
    const std::string permissions = permissions_xml(spec, name, subject_text(cert.get()));
    files.push_back({name + "/cert.pem", pem(cert.get()), false});
    files.push_back({name + "/key.pem", pem(key.get()), true});
    files.push_back({name + "/permissions.xml", permissions, false});
    files.push_back(
        {name + "/permissions.p7s", smime_sign(permissions, permissions_ca.get(), permissions_key.get()), false});
  }
  return files;
}

std::string security_problem(const SecurityFiles& files, const std::string& fleet, std::uint32_t domain,
                             std::time_t now) {
  std::string problem;
  // The CAs first: every later message can then say "signed by …" with confidence.
  const Cert identity_ca = read_certificate(files.identity_ca, problem);
  if (!identity_ca) return problem;
  if (problem = validity_problem(identity_ca.get(), files.identity_ca, now); !problem.empty()) return problem;
  const Cert permissions_ca = read_certificate(files.permissions_ca, problem);
  if (!permissions_ca) return problem;
  if (problem = validity_problem(permissions_ca.get(), files.permissions_ca, now); !problem.empty()) return problem;

  const Cert cert = read_certificate(files.certificate, problem);
  if (!cert) return problem;
  if (problem = validity_problem(cert.get(), files.certificate, now); !problem.empty()) return problem;
  {
    Store store(X509_STORE_new());
    StoreCtx ctx(X509_STORE_CTX_new());
    if (!store || !ctx || !X509_STORE_add_cert(store.get(), identity_ca.get()) ||
        !X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr))
      fail("X509_STORE");
    X509_VERIFY_PARAM_set_time(X509_STORE_CTX_get0_param(ctx.get()), now);
    if (X509_verify_cert(ctx.get()) != 1)
      return files.certificate + ": not a certificate of the identity CA " + files.identity_ca + " (" +
             X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) + ")";
  }
  {
    const std::optional<std::string> text = read_file(files.private_key, problem);
    if (!text) return problem;
    Bio in = memory_bio(*text);
    Key key(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr));
    if (!key) return files.private_key + ": not a PEM private key (" + openssl_error() + ")";
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      return files.private_key + ": not the private key of " + files.certificate;
    }
  }
  const std::optional<std::string> governance =
      verified_document(files.governance, permissions_ca.get(), files.permissions_ca, now, problem);
  if (!governance) return problem;
  if (problem = scope_problem(*governance, files.governance, fleet, domain); !problem.empty()) return problem;
  const std::optional<std::string> permissions =
      verified_document(files.permissions, permissions_ca.get(), files.permissions_ca, now, problem);
  if (!permissions) return problem;
  const std::string subject = subject_text(cert.get());
  if (const auto named = element(*permissions, "subject_name"); named != subject)
    return files.permissions + ": grants " + (named ? "'" + *named + "'" : std::string("no subject")) +
           ", not the certificate's subject '" + subject + "' (" + files.certificate + ")";
  if (problem = scope_problem(*permissions, files.permissions, fleet, domain); !problem.empty()) return problem;
  struct Bound {
    const char* tag;
    bool upper;
  };
  for (const Bound b : {Bound{"not_before", false}, Bound{"not_after", true}}) {
    const std::optional<std::string> v = element(*permissions, b.tag);
    const std::optional<std::time_t> t = v ? parse_utc_time(*v + "Z") : std::nullopt;
    if (!t) return files.permissions + ": no readable <" + b.tag + "> in its validity";
    if (b.upper ? *t < now : *t > now)
      return files.permissions + ": its grant is " + (b.upper ? "expired since " : "not valid before ") + *v +
             " UTC";
  }
  return {};
}

}  // namespace twtlkit::fleet::dds
