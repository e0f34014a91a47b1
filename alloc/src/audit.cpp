// Exact auditor of allocation certificates (see certificate.hpp). Uses only the JSON reader, GMP
// rationals via CGAL, verify/confidence.hpp and verify/certificate.hpp: none of the solver code.
#include <CGAL/Exact_rational.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "exact.hpp"
#include "json_exact.hpp"
#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/verify/certificate.hpp"
#include "twtlkit/verify/confidence.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::alloc {
namespace {

using detail::Q;
using nlohmann::json;

struct Malformed {
  std::string message;
};

const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Malformed{where + ": missing \"" + key + "\""};
  return j[key];
}

Q exact_at(const json& j, const std::string& where, std::string* text = nullptr) {
  std::string error;
  auto v = detail::exact_number(j, where, error);
  if (!v) throw Malformed{error};
  if (text) *text = v->text;
  return *detail::parse_q(v->text);
}

const json& array_of(const json& j, std::size_t size, const std::string& where) {
  if (!j.is_array() || j.size() != size)
    throw Malformed{where + ": expected an array of " + std::to_string(size) + " entries"};
  return j;
}

std::optional<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A referenced bound certificate, audited once per allocation audit.
struct BoundAudit {
  std::string path;
  verify::AuditReport report;
  std::string source_path;  ///< where its source was found ("" if not found)
  std::string source_sha;   ///< the found source's SHA-256
};

// Audits the bound certificate `content` (read from `path`). Its source scenario is looked up as
// written and then beside the bound certificate (as `twtlkit audit` does), so that its models are
// re-derived from the scenario when it is at hand.
BoundAudit audit_bound(const std::string& content, const std::filesystem::path& path) {
  BoundAudit out;
  out.path = path.string();
  verify::AuditOptions options;
  options.read_source = [&](const verify::CertificateSource& source) -> std::optional<std::string> {
    if (source.file.empty() || source.file == "-") return std::nullopt;
    for (const std::filesystem::path& candidate :
         {std::filesystem::path(source.file),
          path.parent_path() / std::filesystem::path(source.file).filename()}) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(candidate, ec)) continue;
      if (auto text = read_file(candidate)) {
        out.source_path = candidate.string();
        out.source_sha = verify::sha256_hex(*text);
        return text;
      }
    }
    return std::nullopt;
  };
  out.report = verify::audit_bound_certificate(content, out.path, options);
  return out;
}

}  // namespace

AllocationAuditReport audit_allocation_certificate(std::string_view text, const std::string& base_dir,
                                                   const std::string& file_name) {
  AllocationAuditReport report;
  const auto malformed = [&](const std::string& message, std::uint32_t line = 0, std::uint32_t column = 0) {
    logic::Diagnostic d;
    d.where = {file_name, line, column};
    d.message = message;
    if (line) d.source_line = logic::line_of(text, line);
    report.diagnostics.push_back(d);
    report.malformed = true;
    report.valid = false;
    return report;
  };
  auto parsed = detail::parse_json_exact(text);
  if (!parsed.ok) return malformed("malformed JSON: " + parsed.error, parsed.line, parsed.column);
  const json& root = parsed.value;
  try {
    std::string kind_error;
    const auto kind = detail::plain_string(field(root, "kind", "certificate"), "kind", kind_error);
    if (!kind || *kind != kAllocationCertificateKind)
      throw Malformed{"kind: expected \"allocation-certificate\""};
    const json& version = field(root, "format_version", "certificate");
    if (!version.is_number_integer() || version.get<int>() != 1) throw Malformed{"format_version: expected 1"};
    const json& tasks = field(root, "tasks", "certificate");
    const json& robots = field(root, "robots", "certificate");
    if (!tasks.is_array() || tasks.empty()) throw Malformed{"tasks: expected a non-empty array"};
    if (!robots.is_array() || robots.empty()) throw Malformed{"robots: expected a non-empty array"};
    const std::size_t k_count = tasks.size(), n = robots.size();
    if (k_count > kMaxTasks || n > kMaxRobots || n * (k_count + 1) > kMaxEntries) throw Malformed{"size limits exceeded"};
    report.robots = n;
    std::vector<std::string> task_names, robot_names;
    std::vector<Q> threshold(k_count);
    std::vector<std::string> threshold_text(k_count);
    for (std::size_t k = 0; k < k_count; ++k) {
      const std::string where = "tasks[" + std::to_string(k) + "]";
      std::string error;
      auto name = detail::plain_string(field(tasks[k], "name", where), where + ".name", error);
      if (!name) throw Malformed{error};
      task_names.push_back(*name);
      threshold[k] = exact_at(field(tasks[k], "threshold", where), where + ".threshold", &threshold_text[k]);
    }
    for (std::size_t i = 0; i < n; ++i) {
      std::string error;
      auto name = detail::plain_string(robots[i], "robots[" + std::to_string(i) + "]", error);
      if (!name) throw Malformed{error};
      robot_names.push_back(*name);
    }
    const auto matrix = [&](const char* key, std::size_t cols, std::vector<std::string>* texts) {
      const json& m = array_of(field(root, key, "certificate"), n, key);
      std::vector<Q> out;
      out.reserve(n * cols);
      for (std::size_t i = 0; i < n; ++i) {
        const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
        array_of(m[i], cols, where);
        for (std::size_t c = 0; c < cols; ++c) {
          std::string t;
          out.push_back(exact_at(m[i][c], where + "[" + std::to_string(c) + "]", &t));
          if (texts) texts->push_back(t);
        }
      }
      return out;
    };
    std::vector<std::string> l_text;
    const std::vector<Q> alloc = matrix("allocation", k_count + 1, nullptr);
    const std::vector<Q> lower = matrix("lower_bound", k_count, &l_text);
    const std::vector<Q> value = matrix("value", k_count + 1, nullptr);
    std::vector<Provenance> provenance;
    if (root.contains("provenance")) {
      const json& m = array_of(root["provenance"], n, "provenance");
      for (std::size_t i = 0; i < n; ++i) {
        array_of(m[i], k_count, "provenance[" + std::to_string(i) + "]");
        for (std::size_t c = 0; c < k_count; ++c) {
          std::string error;
          auto prov = detail::read_provenance(m[i][c], "provenance[" + std::to_string(i) + "][" + std::to_string(c) + "]", error);
          if (!prov) throw Malformed{error};
          provenance.push_back(*prov);
        }
      }
    }
    std::optional<Q> objective_claim;
    if (root.contains("objective")) objective_claim = exact_at(root["objective"], "objective");
    std::optional<double> upper_claim;
    if (root.contains("solver") && root["solver"].is_object() && root["solver"].contains("upper_bound") &&
        !root["solver"]["upper_bound"].is_null())
      upper_claim = detail::to_double(exact_at(root["solver"]["upper_bound"], "solver.upper_bound"));

    // ---- the checks, in order; findings name the first violated claim first.
    auto& f = report.findings;
    for (std::size_t k = 0; k < k_count; ++k)
      if (threshold[k] < 0 || threshold[k] >= 1)
        f.push_back("tasks[" + std::to_string(k) + "].threshold " + threshold_text[k] + " is outside [0, 1)");
    for (std::size_t e = 0; e < lower.size(); ++e)
      if (lower[e] < 0 || lower[e] > 1)
        f.push_back("lower_bound[" + std::to_string(e / k_count) + "][" + std::to_string(e % k_count) + "] = " +
                    l_text[e] + " is outside [0, 1]");
    for (std::size_t i = 0; i < n; ++i) {
      Q sum(0);
      for (std::size_t c = 0; c <= k_count; ++c) {
        const Q& a = alloc[i * (k_count + 1) + c];
        if (a < 0)
          f.push_back("(3d) allocation[" + std::to_string(i) + "][" + std::to_string(c) + "] = " + detail::q_text(a) +
                      " is negative");
        sum += a;
      }
      if (sum != 1)
        f.push_back("(3c) row of robot " + robot_names[i] + " sums to " + detail::q_text(sum) + ", not exactly 1");
    }
    for (std::size_t k = 0; k < k_count; ++k) {
      // Independent of exact.cpp's product tree: a plain left-to-right rational product.
      Q product(1);
      for (std::size_t i = 0; i < n; ++i) {
        const Q& a = alloc[i * (k_count + 1) + k];
        const Q& l = lower[i * k_count + k];
        if (a != 0 && l != 0) product *= Q(1) - a * l;
      }
      const Q margin = Q(1) - product - threshold[k];
      TaskAudit t{task_names[k], threshold_text[k], detail::to_double(margin), margin >= 0};
      if (!t.holds)
        f.push_back("(4) task " + task_names[k] + ": 1 - prod(1 - P*L) is below its threshold " + threshold_text[k] +
                    " (margin " + std::to_string(t.margin) + ")");
      report.tasks.push_back(t);
    }
    Q objective(0);
    for (std::size_t e = 0; e < alloc.size(); ++e) objective += alloc[e] * value[e];
    if (objective_claim && *objective_claim != objective)
      f.push_back("objective: stated " + detail::q_text(*objective_claim) + " but sum P*V = " + detail::q_text(objective));
    if (upper_claim && Q(*upper_claim) < objective &&
        detail::to_double(objective) - *upper_claim > 1e-9 * std::max(1.0, std::fabs(*upper_claim)))
      f.push_back("solver.upper_bound " + std::to_string(*upper_claim) + " is below the allocation's objective");
    // Provenance of every lower bound.
    std::vector<BoundAudit> bound_audits;  // per referenced file
    for (std::size_t e = 0; e < provenance.size(); ++e) {
      const std::size_t i = e / k_count, k = e % k_count;
      const std::string where = "provenance[" + std::to_string(i) + "][" + std::to_string(k) + "]";
      if (const auto* a = std::get_if<AdaptiveProvenance>(&provenance[e])) {
        ++report.adaptive_checked;
        bool ok = false;
        try {
          ok = a->method == ConfidenceMethod::Wilson
                   ? verify::wilson_lower_at_least_exact(l_text[e], a->n, a->n_success, a->z)
                   : verify::clopper_pearson_lower_at_least_exact(l_text[e], a->n, a->n_success, a->alpha);
        } catch (const std::invalid_argument& ex) {
          f.push_back(where + ": " + ex.what());
          continue;
        }
        if (!ok)
          f.push_back(where + ": lower bound " + l_text[e] + " exceeds the " +
                      (a->method == ConfidenceMethod::Wilson ? "Wilson (z = " + a->z : "Clopper-Pearson (alpha = " + a->alpha) +
                      ") lower bound for n = " + std::to_string(a->n) + ", n_S = " + std::to_string(a->n_success));
      } else if (const auto* s = std::get_if<StaticProvenance>(&provenance[e])) {
        if (s->certificate.empty()) {
          report.notes.push_back(where + ": static bound without a bound certificate (not checkable)");
          continue;
        }
        ++report.static_checked;
        const std::filesystem::path path = std::filesystem::path(base_dir) / s->certificate;
        const auto content = read_file(path);
        if (!content) {
          f.push_back(where + ": cannot read bound certificate " + path.string());
          continue;
        }
        if (!s->sha256.empty() && verify::sha256_hex(*content) != s->sha256) {
          f.push_back(where + ": bound certificate " + s->certificate + " does not have the stated sha256");
          continue;
        }
        auto it = std::find_if(bound_audits.begin(), bound_audits.end(),
                               [&](const BoundAudit& x) { return x.path == path.string(); });
        if (it == bound_audits.end()) {
          bound_audits.push_back(audit_bound(*content, path));
          it = std::prev(bound_audits.end());
        }
        const verify::AuditReport& br = it->report;
        // A source at hand that is not the one the bound certificate was computed from makes its
        // models unverifiable against it (as `twtlkit audit` on the bound certificate says).
        if (!br.malformed && !it->source_path.empty() && it->source_sha != br.source.sha256) {
          f.push_back(where + ": bound certificate " + s->certificate + ": its source file " +
                      it->source_path + " has SHA-256 " + it->source_sha +
                      ", the bound certificate states " + br.source.sha256);
          continue;
        }
        if (br.malformed || !br.valid) {
          f.push_back(where + ": bound certificate " + s->certificate + " does not verify" +
                      (br.findings.empty() ? std::string() : ": " + br.findings.front()));
          continue;
        }
        const std::string robot = s->robot.empty() ? robot_names[i] : s->robot;
        const std::string task = s->task.empty() ? task_names[k] : s->task;
        std::optional<Q> claim;
        for (const auto& c : br.claims) {
          if (c.robot != robot || c.task != task) continue;
          if (!s->initial.empty() && c.initial != s->initial) continue;
          const auto q = detail::parse_q(c.claimed.text);
          if (q && (!claim || *q < *claim)) claim = *q;
        }
        if (!claim) {
          f.push_back(where + ": bound certificate " + s->certificate + " has no claim for robot " + robot + ", task " +
                      task + (s->initial.empty() ? "" : ", initial " + s->initial));
        } else if (lower[e] > *claim) {
          f.push_back(where + ": lower bound " + l_text[e] + " exceeds the certified bound " + detail::q_text(*claim));
        }
      }
    }
    for (const BoundAudit& b : bound_audits)
      if (!b.report.malformed)
        report.notes.push_back("bound certificate " + b.path + ": " +
                               (b.report.model_rederived
                                    ? "its interval models were re-derived from the source " +
                                          b.source_path + " and are identical"
                                    : b.report.model_note));
    report.notes.push_back("checked exactly: (3c), (3d), (4) for " + std::to_string(k_count) + " tasks, ranges, objective; " +
                           std::to_string(report.adaptive_checked) + " adaptive and " +
                           std::to_string(report.static_checked) + " static provenances");
    if (root.contains("solver") && root["solver"].is_object())
      report.notes.push_back("solver claims (mode, status, gap) are reported, not verified: " +
                             detail::exact_json_dump(root["solver"], -1));
    report.valid = f.empty();
  } catch (const Malformed& m) {
    return malformed(m.message);
  } catch (const std::exception& e) {
    return malformed(std::string("unexpected: ") + e.what());
  }
  return report;
}

}  // namespace twtlkit::alloc
