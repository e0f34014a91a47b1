// twtlkit audit FILE [--source FILE…] [--expect-threshold TASK=P…] [--require-sources]
//                    [--format table|json]
// Re-verifies a certificate exactly and binds its inputs to their sources. Dispatches on the
// top-level "kind" field:
//   "bound-certificate"      → verify::audit_bound_certificate (exact rational re-computation)
//   "allocation-certificate" → alloc::audit_allocation_certificate
// Verdict (the last line of the table, "verdict" in JSON): VALID, every input bound to its source;
// VALID-UNBOUND, no claim failed but the inputs listed were taken on trust; INVALID.
// Exit: 0 VALID or VALID-UNBOUND (VALID-UNBOUND is 1 with --require-sources), 1 INVALID or a
// well-formed JSON file that is not a certificate (not an object, no or another "kind", missing
// fields), 2 bad usage, an unreadable file or a file that is not JSON.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "io.hpp"
#include "progress.hpp"
#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/verify/audit_sources.hpp"
#include "twtlkit/verify/certificate.hpp"
#include "twtlkit/verify/exact_number.hpp"
#include "twtlkit/verify/probability_text.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::cli {

namespace {

struct AuditArgs {
  std::string file;
  std::string format = "table";
  std::vector<std::string> sources;
  std::vector<std::string> expect_threshold;
  bool require_sources = false;
};

/// The parts of an audit every kind reports the same way.
struct AuditOutcome {
  verify::Verdict verdict = verify::Verdict::Invalid;
  const std::vector<std::string>* unbound = nullptr;
};

int exit_code(const AuditOutcome& outcome, bool require_sources) {
  switch (outcome.verdict) {
    case verify::Verdict::Valid: return 0;
    case verify::Verdict::ValidUnbound: return require_sources ? 1 : 0;
    case verify::Verdict::Invalid: return 1;
  }
  return 1;
}

void print_verdict(const AuditOutcome& outcome) {
  for (const auto& u : *outcome.unbound) std::cout << "unbound: " << u << "\n";
  std::cout << verify::to_string(outcome.verdict) << "\n";
}

void add_verdict(nlohmann::ordered_json& j, const AuditOutcome& outcome) {
  j["verdict"] = std::string(verify::to_string(outcome.verdict));
  j["unbound"] = *outcome.unbound;
}

int audit_bound(const std::string& text, const AuditArgs& a, const verify::SourceSearch& search) {
  // Provenance: the claims are checked against the interval model written in the certificate; the
  // source's hash ties that model to a file, and a scenario source lets the audit rebuild the model
  // (verify::rederive_bound_models). A source that is present but differs is a violation.
  std::optional<verify::FoundSource> source;
  verify::AuditOptions options;
  options.read_source = [&](const verify::CertificateSource& s) -> std::optional<std::string> {
    source = verify::find_source(search, s.file, s.sha256);
    if (!source) return std::nullopt;
    return source->text;
  };
  Progress progress("audit", "bound entries");
  if (progress.enabled())
    options.progress = [&](std::uint64_t done, std::uint64_t total) { progress.update(done, total); };
  const verify::AuditReport r = verify::audit_bound_certificate(text, a.file, options);
  if (r.malformed) {
    if (!r.diagnostics.empty()) std::cerr << logic::render(r.diagnostics);
    else for (const auto& f : r.findings) std::cerr << a.file << ": error: " << f << "\n";
    return 1;
  }
  const std::string provenance =
      !source ? "source file " + r.source.file + " not found: its SHA-256 was not checked"
      : verify::sha256_hex(source->text) == r.source.sha256
          ? "source file " + r.source.file + " found (" + source->path + "), SHA-256 matches"
          : "source file " + r.source.file + " found (" + source->path + "), SHA-256 differs";
  const std::string trusted =
      r.model_rederived
          ? "the claims are checked exactly against the interval models written in the certificate, "
            "and each of these was rebuilt from the source file and compared with it exactly"
          : "the claims are checked exactly against the interval model written in the certificate; that "
            "this model is the Assumption-1 model of the source is not re-derived (" + r.model_note + ")";
  const AuditOutcome outcome{r.verdict, &r.unbound};
  if (a.format == "json") {
    nlohmann::ordered_json j;
    j["kind"] = "bound-certificate";
    add_verdict(j, outcome);
    j["valid"] = r.valid;
    j["source"] = {{"kind", r.source.kind}, {"file", r.source.file}, {"sha256", r.source.sha256}};
    j["findings"] = r.findings;
    j["provenance"] = provenance;
    j["model_rederived"] = r.model_rederived;
    j["model_note"] = r.model_note;
    j["trusted"] = trusted;
    auto& claims = j["claims"] = nlohmann::ordered_json::array();
    for (const auto& c : r.claims)
      claims.push_back({{"bound", c.bound}, {"robot", c.robot}, {"task", c.task},
                        {"initial", c.initial}, {"start", c.start}, {"horizon", c.horizon},
                        {"quantifier", c.quantifier}, {"claimed", c.claimed.text},
                        {"exact", c.exact.text}, {"holds", c.holds}});
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "bound certificate (source " << r.source.kind << " " << r.source.file << ", sha256 "
              << r.source.sha256 << "): " << r.claims.size() << " claims checked exactly\n";
    for (const auto& c : r.claims) {
      std::cout << "  " << (c.holds ? "ok  " : "FAIL") << "  ";
      if (!c.robot.empty() || !c.task.empty()) std::cout << c.robot << " / " << c.task << "  ";
      // 15 significant digits, both rounded down (so a claim that holds is never shown above its
      // exact value, and 1 − 10⁻¹⁰ is not shown as 1); the JSON output has both exactly.
      std::cout << c.initial << "  K=" << c.horizon << "  claimed "
                << verify::probability_text(c.claimed, verify::Rounding::Down, 15) << (c.holds ? " <= " : " > ")
                << "exact " << c.quantifier << " " << verify::probability_text(c.exact, verify::Rounding::Down, 15) << (c.holds ? "" : "  (a lower bound may not exceed it)")
                << "\n";
    }
    for (const auto& f : r.findings) std::cout << "violation: " << f << "\n";
    std::cout << "note: " << provenance << "\n";
    std::cout << "model re-derived from the source: " << (r.model_rederived ? "yes" : "no") << " ("
              << r.model_note << ")\n";
    std::cout << "note: " << trusted << "\n";
    print_verdict(outcome);
  }
  return exit_code(outcome, a.require_sources);
}

/// A task's exact margin, rounded down to `digits` significant digits (from the largest double below
/// it when the exact text was too long to keep).
std::string margin_text(const alloc::TaskAudit& t, int digits) {
  if (t.margin_exact.empty()) return verify::probability_text(t.margin_lower, verify::Rounding::Down, digits);
  verify::ExactNumber margin;
  margin.text = t.margin_exact;
  return verify::probability_text(margin, verify::Rounding::Down, digits);
}

int audit_allocation(const std::string& text, const AuditArgs& a, const verify::SourceSearch& search,
                     std::vector<alloc::ExpectedThreshold> expected) {
  alloc::AllocationAuditOptions options;
  options.sources = search;
  options.expected_thresholds = std::move(expected);
  Progress progress("audit", "steps");
  if (progress.enabled())
    options.progress = [&](std::uint64_t done, std::uint64_t total) { progress.update(done, total); };
  const auto r = alloc::audit_allocation_certificate(text, search.certificate_dir, a.file, options);
  progress.finish();
  if (r.malformed) {
    std::cerr << logic::render(r.diagnostics);
    return 1;
  }
  const AuditOutcome outcome{r.verdict, &r.unbound};
  if (a.format == "json") {
    nlohmann::ordered_json j;
    j["kind"] = std::string(alloc::kAllocationCertificateKind);
    add_verdict(j, outcome);
    j["valid"] = r.valid;
    j["findings"] = r.findings;
    j["notes"] = r.notes;
    auto& tasks = j["tasks"] = nlohmann::ordered_json::array();
    for (const auto& t : r.tasks)
      tasks.push_back({{"name", t.name}, {"threshold", t.threshold},
                       {"margin", json_number_text(margin_text(t, 17))},
                       {"margin_exact", t.margin_exact.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(t.margin_exact)},
                       {"holds", t.holds}});
    std::cout << dump_json(j, 2) << "\n";
  } else {
    std::cout << "allocation certificate: " << r.robots << " robots, " << r.tasks.size()
              << " tasks checked exactly\n";
    for (const auto& t : r.tasks)
      std::cout << "  " << (t.holds ? "ok  " : "FAIL") << "  task " << t.name << "  threshold " << t.threshold
                << "  exact margin >= "
                << margin_text(t, 15) << "\n";
    for (const auto& n : r.notes) std::cout << "note: " << n << "\n";
    for (const auto& f : r.findings) std::cout << "violation: " << f << "\n";
    print_verdict(outcome);
  }
  return exit_code(outcome, a.require_sources);
}

/// --expect-threshold TASK=P, P an exact decimal or p/q; nullopt (with a message) otherwise.
std::optional<std::vector<alloc::ExpectedThreshold>> expectations(const std::vector<std::string>& flags) {
  std::vector<alloc::ExpectedThreshold> out;
  for (const std::string& flag : flags) {
    const auto eq = flag.rfind('=');
    std::string why;
    if (eq == std::string::npos || eq == 0 || !verify::parse_exact(flag.substr(eq + 1), &why)) {
      std::cerr << "twtlkit audit: --expect-threshold expects TASK=P with P an exact number (e.g. phi1=0.9 or "
                   "phi1=9/10), got '"
                << flag << "'" << (why.empty() ? "" : ": " + why) << "\n";
      return std::nullopt;
    }
    out.push_back({flag.substr(0, eq), flag.substr(eq + 1)});
  }
  return out;
}

int run_audit(const AuditArgs& a) {
  if (a.format != "json" && a.format != "table") {
    std::cerr << "twtlkit audit: --format must be json or table\n";
    return 2;
  }
  auto expected = expectations(a.expect_threshold);
  if (!expected) return 2;
  for (const std::string& s : a.sources) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(s, ec)) {
      std::cerr << "twtlkit audit: --source " << s << ": not a readable file\n";
      return 2;
    }
  }
  std::string error;
  const auto text = read_text(a.file, error);
  if (!text) {
    std::cerr << "twtlkit audit: " << error << "\n";
    return 2;
  }
  verify::SourceSearch search;
  search.supplied = a.sources;
  search.certificate_dir = a.file == "-" ? std::string(".") : std::filesystem::path(a.file).parent_path().string();
  if (search.certificate_dir.empty()) search.certificate_dir = ".";
  const std::string kind = verify::certificate_kind(*text);
  if (kind == verify::kBoundCertificateKind) {
    if (!expected->empty()) {
      std::cerr << "twtlkit audit: --expect-threshold applies to allocation certificates; " << a.file
                << " is a bound certificate\n";
      return 2;
    }
    return audit_bound(*text, a, search);
  }
  if (kind == alloc::kAllocationCertificateKind) return audit_allocation(*text, a, search, std::move(*expected));
  if (kind.empty()) {
    // Not JSON at all: the bound audit's reader gives the located syntax error (exit 2).
    if (!nlohmann::json::accept(*text)) {
      const auto r = verify::audit_bound_certificate(*text, a.file);
      std::cerr << logic::render(r.diagnostics);
      return 2;
    }
    std::cerr << a.file << ": error: not a certificate: "
              << (nlohmann::json::parse(*text).is_object() ? "no \"kind\"" : "not a JSON object")
              << " (expected \"kind\": \"" << verify::kBoundCertificateKind << "\" or \""
              << alloc::kAllocationCertificateKind << "\")\n";
    return 1;
  }
  std::cerr << a.file << ": error: unknown certificate kind '" << kind << "' (expected \""
            << verify::kBoundCertificateKind << "\" or \"" << alloc::kAllocationCertificateKind << "\")\n";
  return 1;
}

}  // namespace

void register_audit(CLI::App& app, Context& context) {
  auto args = std::make_shared<AuditArgs>();
  CLI::App* cmd = app.add_subcommand(
      "audit",
      "Re-verify a certificate exactly (rational arithmetic, no floating point) and bind its inputs to their "
      "sources. Verdict: VALID, VALID-UNBOUND (inputs taken on trust are listed) or INVALID.");
  cmd->add_option("file", args->file, "certificate file (JSON; '-' = stdin)")->required();
  cmd->add_option("--source", args->sources,
                  "a source the certificate names (instance, scenario or bound certificate), e.g. after it "
                  "moved; matched by SHA-256, then by file name (repeatable)");
  cmd->add_option("--expect-threshold", args->expect_threshold,
                  "TASK=P: the auditor's own threshold for TASK (exact); a certificate below it is INVALID "
                  "(repeatable)");
  cmd->add_flag("--require-sources", args->require_sources, "exit 1 on VALID-UNBOUND");
  cmd->add_option("--format", args->format, "table (default) or json");
  cmd->callback([args, &context] { context.exit_code = run_audit(*args); });
}

}  // namespace twtlkit::cli
