// twtlkit audit FILE [--format table|json]
// Re-verifies a certificate exactly. Dispatches on the top-level "kind" field:
//   "bound-certificate"      → verify::audit_bound_certificate (exact rational re-computation)
//   "allocation-certificate" → the alloc module's audit (see the marked place below)
// Exit: 0 valid, 1 invalid (the first violated claim is named first), 2 malformed / unreadable.
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "io.hpp"
#include "twtlkit/verify/certificate.hpp"

namespace twtlkit::cli {

namespace {

struct AuditArgs {
  std::string file;
  std::string format = "table";
};

int report_bound_audit(const verify::AuditReport& r, const std::string& format) {
  if (r.malformed) {
    if (!r.diagnostics.empty()) std::cerr << logic::render(r.diagnostics);
    else for (const auto& f : r.findings) std::cerr << "error: " << f << "\n";
    return 2;
  }
  if (format == "json") {
    nlohmann::ordered_json j;
    j["kind"] = "bound-certificate";
    j["valid"] = r.valid;
    j["source"] = {{"kind", r.source.kind}, {"file", r.source.file}, {"sha256", r.source.sha256}};
    j["findings"] = r.findings;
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
      std::cout << c.initial << "  K=" << c.horizon << "  claimed " << verify::exact_to_decimal(c.claimed, 9)
                << " <= exact " << c.quantifier << " " << verify::exact_to_decimal(c.exact, 9) << "\n";
    }
    for (const auto& f : r.findings) std::cout << "violation: " << f << "\n";
    std::cout << (r.valid ? "VALID" : "INVALID") << "\n";
  }
  return r.valid ? 0 : 1;
}

int run_audit(const AuditArgs& a) {
  if (a.format != "json" && a.format != "table") {
    std::cerr << "twtlkit audit: --format must be json or table\n";
    return 2;
  }
  std::string error;
  const auto text = read_text(a.file, error);
  if (!text) {
    std::cerr << "twtlkit audit: " << error << "\n";
    return 2;
  }
  const std::string kind = verify::certificate_kind(*text);
  if (kind == verify::kBoundCertificateKind)
    return report_bound_audit(verify::audit_bound_certificate(*text, a.file), a.format);
  // ---- allocation certificates (alloc::audit_allocation_certificate; see allocate_command.cpp)
  if (kind == "allocation-certificate") return report_allocation_audit(*text, a.file, a.format);
  if (kind.empty()) {
    // Let the bound audit produce the located diagnostic (malformed JSON, missing "kind").
    return report_bound_audit(verify::audit_bound_certificate(*text, a.file), a.format);
  }
  std::cerr << a.file << ": error: unknown certificate kind '" << kind
            << "' (expected \"bound-certificate\" or \"allocation-certificate\")\n";
  return 2;
}

}  // namespace

void register_audit(CLI::App& app, Context& context) {
  auto args = std::make_shared<AuditArgs>();
  CLI::App* cmd = app.add_subcommand(
      "audit", "Re-verify a certificate exactly (rational arithmetic, no floating point).");
  cmd->add_option("file", args->file, "certificate file (JSON; '-' = stdin)")->required();
  cmd->add_option("--format", args->format, "table (default) or json");
  cmd->callback([args, &context] { context.exit_code = run_audit(*args); });
}

}  // namespace twtlkit::cli
