// Exact auditor of allocation certificates (see certificate.hpp). Uses only the JSON reader, GMP
// rationals via CGAL, the instance and scenario readers (to bind inputs to their sources),
// verify/confidence.hpp and verify/certificate.hpp: none of the solver code.
//
// Two steps: parse_certificate reads the file into a ParsedCertificate (shape errors only, as
// located diagnostics); the check_* functions then check that value — the constraints of (3)/(4)
// and the objective, each lower bound against its provenance, and every input against its source.
#include <CGAL/Exact_rational.h>
#include <CGAL/Fraction_traits.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>

#include "exact.hpp"
#include "json_exact.hpp"
#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/alloc/instance_io.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"
#include "twtlkit/verify/certificate.hpp"
#include "twtlkit/verify/confidence.hpp"
#include "twtlkit/verify/exact_number.hpp"
#include "twtlkit/verify/probability_text.hpp"
#include "twtlkit/verify/product_interval.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::alloc {
namespace {

using detail::Q;
using Fractions = CGAL::Fraction_traits<Q>;
using Z = Fractions::Numerator_type;
using nlohmann::json;

struct Malformed {
  std::string message;
};

/// An exact number of the certificate: its value and the text it was written as.
struct Number {
  Q value;
  std::string text;
};

/// A source a certificate names: "instance" or "scenario" with its file and SHA-256.
struct SourceRecord {
  std::string file, sha256;
};

// ---- parse: the certificate as a value.

struct ParsedCertificate {
  std::string instance_name;
  std::optional<SourceRecord> instance;  ///< "instance" with a non-empty "file"
  std::optional<SourceRecord> scenario;  ///< "scenario" (episode certificates of the loop)
  std::vector<std::string> task_names, robot_names;
  std::vector<Number> threshold;             ///< K
  std::vector<Number> allocation, value;     ///< N × (K+1)
  std::vector<Number> lower;                 ///< N × K
  std::vector<Provenance> provenance;        ///< empty or N × K
  std::optional<Number> objective;
  std::optional<double> upper_bound;         ///< the solver's claim
  std::optional<json> solver;                ///< reported, not verified
  [[nodiscard]] std::size_t n() const { return robot_names.size(); }
  [[nodiscard]] std::size_t k() const { return task_names.size(); }
};

const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Malformed{where + ": missing \"" + key + "\""};
  return j[key];
}

Number exact_at(const json& j, const std::string& where) {
  std::string error;
  auto v = detail::exact_number(j, where, error);
  if (!v) throw Malformed{error};
  return {*detail::parse_q(v->text), v->text};
}

std::string string_at(const json& j, const std::string& where) {
  std::string error;
  auto s = detail::plain_string(j, where, error);
  if (!s) throw Malformed{error};
  return *s;
}

const json& array_of(const json& j, std::size_t size, const std::string& where) {
  if (!j.is_array() || j.size() != size)
    throw Malformed{where + ": expected an array of " + std::to_string(size) + " entries"};
  return j;
}

std::vector<Number> matrix(const json& root, const char* key, std::size_t rows, std::size_t cols) {
  const json& m = array_of(field(root, key, "certificate"), rows, key);
  std::vector<Number> out;
  out.reserve(rows * cols);
  for (std::size_t i = 0; i < rows; ++i) {
    const std::string where = std::string(key) + "[" + std::to_string(i) + "]";
    array_of(m[i], cols, where);
    for (std::size_t c = 0; c < cols; ++c) out.push_back(exact_at(m[i][c], where + "[" + std::to_string(c) + "]"));
  }
  return out;
}

std::optional<SourceRecord> source_record(const json& root, const char* key, bool file_required) {
  if (!root.contains(key)) return std::nullopt;
  const json& s = root[key];
  if (!s.is_object()) throw Malformed{std::string(key) + ": expected an object"};
  SourceRecord r;
  if (s.contains("file")) r.file = string_at(s["file"], std::string(key) + ".file");
  if (s.contains("sha256")) r.sha256 = string_at(s["sha256"], std::string(key) + ".sha256");
  if (file_required && !s.contains("file")) throw Malformed{std::string(key) + ": missing \"file\""};
  if (r.file.empty()) return std::nullopt;  // e.g. an instance read from standard input
  return r;
}

ParsedCertificate parse_certificate(const json& root) {
  ParsedCertificate c;
  if (!root.is_object()) throw Malformed{"a certificate must be a JSON object"};
  std::string kind_error;
  const auto kind = detail::plain_string(field(root, "kind", "certificate"), "kind", kind_error);
  if (!kind || *kind != kAllocationCertificateKind) throw Malformed{"kind: expected \"allocation-certificate\""};
  const json& version = field(root, "format_version", "certificate");
  if (!version.is_number_integer() || version.get<int>() != 1) throw Malformed{"format_version: expected 1"};
  if (root.contains("instance") && root["instance"].is_object() && root["instance"].contains("name"))
    c.instance_name = string_at(root["instance"]["name"], "instance.name");
  c.instance = source_record(root, "instance", false);
  c.scenario = source_record(root, "scenario", true);
  const json& tasks = field(root, "tasks", "certificate");
  const json& robots = field(root, "robots", "certificate");
  if (!tasks.is_array() || tasks.empty()) throw Malformed{"tasks: expected a non-empty array"};
  if (!robots.is_array() || robots.empty()) throw Malformed{"robots: expected a non-empty array"};
  const std::size_t k_count = tasks.size(), n = robots.size();
  if (k_count > kMaxTasks || n > kMaxRobots || n * (k_count + 1) > kMaxEntries) throw Malformed{"size limits exceeded"};
  for (std::size_t k = 0; k < k_count; ++k) {
    const std::string where = "tasks[" + std::to_string(k) + "]";
    c.task_names.push_back(string_at(field(tasks[k], "name", where), where + ".name"));
    c.threshold.push_back(exact_at(field(tasks[k], "threshold", where), where + ".threshold"));
  }
  for (std::size_t i = 0; i < n; ++i) c.robot_names.push_back(string_at(robots[i], "robots[" + std::to_string(i) + "]"));
  c.allocation = matrix(root, "allocation", n, k_count + 1);
  c.lower = matrix(root, "lower_bound", n, k_count);
  c.value = matrix(root, "value", n, k_count + 1);
  if (root.contains("provenance")) {
    const json& m = array_of(root["provenance"], n, "provenance");
    for (std::size_t i = 0; i < n; ++i) {
      array_of(m[i], k_count, "provenance[" + std::to_string(i) + "]");
      for (std::size_t k = 0; k < k_count; ++k) {
        std::string error;
        auto prov = detail::read_provenance(m[i][k], "provenance[" + std::to_string(i) + "][" + std::to_string(k) + "]", error);
        if (!prov) throw Malformed{error};
        c.provenance.push_back(*prov);
      }
    }
  }
  if (root.contains("objective")) c.objective = exact_at(root["objective"], "objective");
  if (root.contains("solver") && root["solver"].is_object()) {
    c.solver = root["solver"];
    if (root["solver"].contains("upper_bound") && !root["solver"]["upper_bound"].is_null())
      c.upper_bound = detail::to_double(exact_at(root["solver"]["upper_bound"], "solver.upper_bound").value);
  }
  return c;
}

// ---- check: (3c), (3d), (4), ranges, objective.

std::string at(std::size_t i, std::size_t k) { return "[" + std::to_string(i) + "][" + std::to_string(k) + "]"; }

/// v[lo] · … · v[hi − 1] (1 when empty), by halving the range so that GMP multiplies numbers of
/// similar length.
Z range_product(const std::vector<Z>& v, std::size_t lo, std::size_t hi) {
  if (hi - lo == 0) return Z(1);
  if (hi - lo == 1) return v[lo];
  const std::size_t mid = lo + (hi - lo) / 2;
  return range_product(v, lo, mid) * range_product(v, mid, hi);
}

/// The audit's progress (AllocationAuditOptions::progress): steps done of a known total.
struct Steps {
  const std::function<void(std::uint64_t, std::uint64_t)>& report;
  std::uint64_t total = 0;
  std::uint64_t done = 0;
  void advance(std::uint64_t n = 1) {
    if (n == 0) return;
    done += n;
    if (report) report(done, total);
  }
};

void check_constraints(const ParsedCertificate& c, AllocationAuditReport& report, Steps& steps) {
  auto& f = report.findings;
  const std::size_t n = c.n(), k_count = c.k();
  for (std::size_t k = 0; k < k_count; ++k)
    if (c.threshold[k].value < 0 || c.threshold[k].value >= 1)
      f.push_back("tasks[" + std::to_string(k) + "].threshold " + c.threshold[k].text + " is outside [0, 1)");
  for (std::size_t e = 0; e < c.lower.size(); ++e)
    if (c.lower[e].value < 0 || c.lower[e].value > 1)
      f.push_back("lower_bound" + at(e / k_count, e % k_count) + " = " + c.lower[e].text + " is outside [0, 1]");
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (c.robot_names[a] == c.robot_names[b]) f.push_back("robots[" + std::to_string(b) + "]: robot " + c.robot_names[b] + " is named twice");
  for (std::size_t a = 0; a < k_count; ++a)
    for (std::size_t b = a + 1; b < k_count; ++b)
      if (c.task_names[a] == c.task_names[b]) f.push_back("tasks[" + std::to_string(b) + "]: task " + c.task_names[b] + " is named twice");
  for (std::size_t i = 0; i < n; ++i) {
    Q sum(0);
    for (std::size_t k = 0; k <= k_count; ++k) {
      const Q& a = c.allocation[i * (k_count + 1) + k].value;
      if (a < 0) f.push_back("(3d) allocation" + at(i, k) + " = " + detail::q_text(a) + " is negative");
      sum += a;
    }
    if (sum != 1) f.push_back("(3c) row of robot " + c.robot_names[i] + " sums to " + detail::q_text(sum) + ", not exactly 1");
  }
  for (std::size_t k = 0; k < k_count; ++k) {
    // Written apart from exact.cpp's product tree: the factors' numerators and denominators as
    // integers, multiplied by halving the range (a left-to-right product costs O(N²) word operations,
    // a rational one a gcd of ever longer numbers at every step: minutes at N = 10,000).
    std::vector<Z> nums, dens;
    for (std::size_t i = 0; i < n; ++i) {
      const Q& a = c.allocation[i * (k_count + 1) + k].value;
      const Q& l = c.lower[i * k_count + k].value;
      if (a == 0 || l == 0) continue;
      Z num, den;
      Fractions::Decompose()(Q(Q(1) - a * l), num, den);
      nums.push_back(std::move(num));
      dens.push_back(std::move(den));
    }
    const Q margin = Q(1) - Fractions::Compose()(range_product(nums, 0, nums.size()), range_product(dens, 0, dens.size())) -
                     c.threshold[k].value;
    TaskAudit t{c.task_names[k], c.threshold[k].text, detail::to_double(margin), detail::round_down(margin),
                detail::q_text_within(margin, verify::kMaxExactNumberChars).value_or(""), margin >= 0};
    if (!t.holds)
      f.push_back("(4) task " + c.task_names[k] + ": 1 - prod(1 - P*L) is below its threshold " + c.threshold[k].text +
                  " (margin " + verify::probability_text(t.margin_lower, verify::Rounding::Down) + ")");
    report.tasks.push_back(t);
    steps.advance();
  }
  Q objective(0);
  for (std::size_t e = 0; e < c.allocation.size(); ++e) objective += c.allocation[e].value * c.value[e].value;
  if (c.objective && c.objective->value != objective)
    f.push_back("objective: stated " + c.objective->text + " but sum P*V = " + detail::q_text(objective));
  if (c.upper_bound && Q(*c.upper_bound) < objective &&
      detail::to_double(objective) - *c.upper_bound > 1e-9 * std::max(1.0, std::fabs(*c.upper_bound)))
    f.push_back("solver.upper_bound " + std::to_string(*c.upper_bound) + " is below the allocation's objective");
}

// ---- check: every lower bound against its provenance.

/// A referenced bound certificate, audited once per allocation audit.
struct BoundAudit {
  std::string path;         ///< where it was found
  verify::AuditReport report;
  std::string source_path;  ///< where its source was found ("" if not found)
};

// Audits the bound certificate `content` (found at `path`); its source scenario is looked up like
// every other source (audit_sources.hpp), so that its models are re-derived when it is at hand.
BoundAudit audit_bound(const std::string& content, const std::string& path, const verify::SourceSearch& search) {
  BoundAudit out;
  out.path = path;
  verify::SourceSearch beside = search;
  beside.certificate_dir = std::filesystem::path(path).parent_path().string();
  verify::AuditOptions options;
  options.read_source = [&](const verify::CertificateSource& source) -> std::optional<std::string> {
    auto found = verify::find_source(beside, source.file, source.sha256);
    if (!found) return std::nullopt;
    out.source_path = found->path;
    return std::move(found->text);
  };
  out.report = verify::audit_bound_certificate(content, out.path, options);
  return out;
}

bool adaptive_holds(const AdaptiveProvenance& a, const std::string& lower_text) {
  switch (a.method) {
    case ConfidenceMethod::Wilson:
      return verify::wilson_lower_at_least_exact(lower_text, a.n, a.n_success, a.z);
    case ConfidenceMethod::ClopperPearson:
      return verify::clopper_pearson_lower_at_least_exact(lower_text, a.n, a.n_success, a.alpha);
    case ConfidenceMethod::AnytimeClopperPearson:
      return verify::anytime_clopper_pearson_lower_at_least_exact(lower_text, a.n, a.n_success,
                                                                   a.alpha);
  }
  return false;
}

/// The smallest claim of `bound` for (robot, task[, initial]), or nullopt.
std::optional<Q> certified_claim(const verify::AuditReport& bound, const std::string& robot, const std::string& task,
                                 const std::string& initial) {
  std::optional<Q> claim;
  for (const auto& c : bound.claims) {
    if (c.robot != robot || c.task != task) continue;
    if (!initial.empty() && c.initial != initial) continue;
    const auto q = detail::parse_q(c.claimed.text);
    if (q && (!claim || *q < *claim)) claim = *q;
  }
  return claim;
}

/// What check_provenance learnt: the bound certificates it audited, and how many lower bounds
/// have no provenance.
struct ProvenanceOutcome {
  std::vector<BoundAudit> bound_audits;
  std::size_t without = 0;
};

void check_static(const ParsedCertificate& c, std::size_t e, const StaticProvenance& s,
                  const verify::SourceSearch& search, ProvenanceOutcome& out, AllocationAuditReport& report) {
  auto& f = report.findings;
  const std::size_t i = e / c.k(), k = e % c.k();
  const std::string where = "provenance" + at(i, k);
  if (s.certificate.empty()) {
    report.notes.push_back(where + ": static bound without a bound certificate (not checkable)");
    ++out.without;
    return;
  }
  ++report.static_checked;
  const auto found = verify::find_source(search, s.certificate, s.sha256, verify::RelativeTo::Certificate);
  if (!found) {
    f.push_back(where + ": cannot read bound certificate " +
                (std::filesystem::path(search.certificate_dir) / s.certificate).string());
    return;
  }
  if (!s.sha256.empty() && verify::sha256_hex(found->text) != s.sha256) {
    f.push_back(where + ": bound certificate " + s.certificate + " does not have the stated sha256");
    return;
  }
  auto it = std::find_if(out.bound_audits.begin(), out.bound_audits.end(),
                         [&](const BoundAudit& x) { return x.path == found->path; });
  if (it == out.bound_audits.end()) {
    out.bound_audits.push_back(audit_bound(found->text, found->path, search));
    it = std::prev(out.bound_audits.end());
  }
  const verify::AuditReport& br = it->report;
  if (br.malformed || !br.valid) {
    f.push_back(where + ": bound certificate " + s.certificate + " does not verify" +
                (br.findings.empty() ? std::string() : ": " + br.findings.front()));
    return;
  }
  // An episode certificate and the bound certificate it cites come from one scenario.
  if (c.scenario && br.source.sha256 != c.scenario->sha256) {
    f.push_back(where + ": bound certificate " + s.certificate + " was computed from a scenario with SHA-256 " +
                br.source.sha256 + ", this certificate's scenario has " + c.scenario->sha256);
    return;
  }
  const std::string robot = s.robot.empty() ? c.robot_names[i] : s.robot;
  const std::string task = s.task.empty() ? c.task_names[k] : s.task;
  const std::optional<Q> claim = certified_claim(br, robot, task, s.initial);
  if (!claim)
    f.push_back(where + ": bound certificate " + s.certificate + " has no claim for robot " + robot + ", task " + task +
                (s.initial.empty() ? "" : ", initial " + s.initial));
  else if (c.lower[e].value > *claim)
    f.push_back(where + ": lower bound " + c.lower[e].text + " exceeds the certified bound " + detail::q_text(*claim));
}

ProvenanceOutcome check_provenance(const ParsedCertificate& c, const verify::SourceSearch& search,
                                   AllocationAuditReport& report, Steps& steps) {
  ProvenanceOutcome out;
  if (c.provenance.empty()) out.without = c.lower.size();
  for (std::size_t e = 0; e < c.provenance.size(); ++e) {
    if (e % 256 == 255) steps.advance(256);
    const std::string where = "provenance" + at(e / c.k(), e % c.k());
    if (const auto* a = std::get_if<AdaptiveProvenance>(&c.provenance[e])) {
      ++report.adaptive_checked;
      try {
        if (!adaptive_holds(*a, c.lower[e].text))
          report.findings.push_back(
              where + ": lower bound " + c.lower[e].text + " exceeds the " +
              (a->method == ConfidenceMethod::Wilson ? "Wilson (z = " + a->z
               : a->method == ConfidenceMethod::ClopperPearson
                   ? "Clopper-Pearson (alpha = " + a->alpha
                   : "anytime Clopper-Pearson (alpha = " + a->alpha) +
              ") lower bound for n = " + std::to_string(a->n) + ", n_S = " + std::to_string(a->n_success));
      } catch (const std::invalid_argument& ex) {
        report.findings.push_back(where + ": " + ex.what());
      }
    } else if (const auto* s = std::get_if<StaticProvenance>(&c.provenance[e])) {
      check_static(c, e, *s, search, out, report);
    } else {
      ++out.without;
    }
  }
  for (const BoundAudit& b : out.bound_audits) {
    if (b.report.malformed) continue;
    report.notes.push_back("bound certificate " + b.path + ": " +
                           (b.report.model_rederived
                                ? "its interval models were re-derived from the source " + b.source_path +
                                      " and are identical"
                                : b.report.model_note));
    for (const std::string& u : b.report.unbound) report.unbound.push_back("bound certificate " + b.path + ": " + u);
  }
  return out;
}

// ---- check: every input against its source.

/// Collects the differences of one kind between the certificate and its source, at most a few.
class Differences {
 public:
  Differences(std::vector<std::string>& findings, std::string source) : findings_(findings), source_(std::move(source)) {}
  void add(const std::string& what) {
    if (++count_ <= kShown) findings_.push_back(what + " (" + source_ + ")");
  }
  ~Differences() {
    if (count_ > kShown) findings_.push_back(std::to_string(count_ - kShown) + " more differences from " + source_);
  }
  Differences(const Differences&) = delete;
  Differences& operator=(const Differences&) = delete;

 private:
  static constexpr std::size_t kShown = 8;
  std::vector<std::string>& findings_;
  std::string source_;
  std::size_t count_ = 0;
};

bool same_number(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return a == b;
  const auto qa = detail::parse_q(a), qb = detail::parse_q(b);
  return qa && qb && *qa == *qb;
}

bool same_provenance(const Provenance& a, const Provenance& b) {
  if (a.index() != b.index()) return false;
  if (const auto* s = std::get_if<StaticProvenance>(&a)) {
    const auto& t = std::get<StaticProvenance>(b);
    return s->certificate == t.certificate && s->sha256 == t.sha256 && s->robot == t.robot && s->task == t.task &&
           s->initial == t.initial;
  }
  if (const auto* x = std::get_if<AdaptiveProvenance>(&a)) {
    const auto& y = std::get<AdaptiveProvenance>(b);
    return x->n == y.n && x->n_success == y.n_success && x->method == y.method && same_number(x->z, y.z) &&
           same_number(x->alpha, y.alpha);
  }
  return true;
}

bool same_value(const Number& n, const ExactValue& v) {
  const auto q = detail::parse_q(v.text);
  return q && *q == n.value;
}

/// Compares every input with the instance it names (names, thresholds, values, lower bounds,
/// provenance), exactly. O(N·K).
void compare_with_instance(const ParsedCertificate& c, const AllocationProblem& p, const std::string& path,
                           std::vector<std::string>& f) {
  Differences d(f, "instance " + path);
  if (!c.instance_name.empty() && c.instance_name != p.name)
    d.add("instance.name " + c.instance_name + " differs from the instance's name " + p.name);
  if (c.k() != p.num_tasks() || c.n() != p.num_robots()) {
    d.add("the certificate has " + std::to_string(c.n()) + " robots and " + std::to_string(c.k()) +
          " tasks, the instance " + std::to_string(p.num_robots()) + " and " + std::to_string(p.num_tasks()));
    return;
  }
  const std::size_t k_count = c.k();
  for (std::size_t k = 0; k < k_count; ++k) {
    if (c.task_names[k] != p.tasks[k].name)
      d.add("tasks[" + std::to_string(k) + "].name " + c.task_names[k] + " is " + p.tasks[k].name + " in the instance");
    if (!same_value(c.threshold[k], p.tasks[k].threshold))
      d.add("tasks[" + std::to_string(k) + "].threshold " + c.threshold[k].text + " is " + p.tasks[k].threshold.text +
            " in the instance");
  }
  for (std::size_t i = 0; i < c.n(); ++i) {
    if (c.robot_names[i] != p.robots[i])
      d.add("robots[" + std::to_string(i) + "] " + c.robot_names[i] + " is " + p.robots[i] + " in the instance");
    for (std::size_t k = 0; k <= k_count; ++k)
      if (!same_value(c.value[i * (k_count + 1) + k], p.value[i * (k_count + 1) + k]))
        d.add("value" + at(i, k) + " " + c.value[i * (k_count + 1) + k].text + " is " +
              p.value[i * (k_count + 1) + k].text + " in the instance");
    for (std::size_t k = 0; k < k_count; ++k)
      if (!same_value(c.lower[i * k_count + k], p.lower_bound[i * k_count + k]))
        d.add("lower_bound" + at(i, k) + " " + c.lower[i * k_count + k].text + " is " +
              p.lower_bound[i * k_count + k].text + " in the instance");
  }
  if (c.provenance.empty() != p.provenance.empty()) {
    d.add(c.provenance.empty() ? "the certificate has no provenance, the instance has"
                               : "the certificate has provenance, the instance has none");
    return;
  }
  for (std::size_t e = 0; e < c.provenance.size(); ++e)
    if (!same_provenance(c.provenance[e], p.provenance[e]))
      d.add("provenance" + at(e / k_count, e % k_count) + " differs from the instance's");
}

/// The exact P_k the scenario states. The scenario reader keeps P_k as a double today; what the
/// file states is the shortest decimal that reads back as it (0.7, not 0.6999999999999999555…),
/// which is also what the loop certifies against (coordinator.cpp) — the conversion verify uses for
/// ε_i. When the reader keeps the YAML scalar's exact value (issue 9 §3), compare with that.
Q scenario_threshold(const mdp::Task& task) {
  return *detail::parse_q(verify::exact_epsilon(task.threshold).text);
}

/// Compares tasks (names, order, thresholds) and robots (scenario robots, each once, in the
/// scenario's order; failed robots are absent) with the scenario, exactly. O(N·R + K).
void compare_with_scenario(const ParsedCertificate& c, const mdp::Scenario& s, const std::string& path,
                           std::vector<std::string>& f) {
  Differences d(f, "scenario " + path);
  if (c.k() != s.tasks.size()) {
    d.add("the certificate has " + std::to_string(c.k()) + " tasks, the scenario " + std::to_string(s.tasks.size()));
    return;
  }
  for (std::size_t k = 0; k < c.k(); ++k) {
    if (c.task_names[k] != s.tasks[k].name)
      d.add("tasks[" + std::to_string(k) + "].name " + c.task_names[k] + " is " + s.tasks[k].name + " in the scenario");
    if (c.threshold[k].value != scenario_threshold(s.tasks[k]))
      d.add("tasks[" + std::to_string(k) + "].threshold " + c.threshold[k].text + " is " +
            detail::q_text(scenario_threshold(s.tasks[k])) + " in the scenario");
  }
  std::optional<std::size_t> previous;
  for (std::size_t i = 0; i < c.n(); ++i) {
    std::optional<std::size_t> index;
    for (std::size_t r = 0; r < s.robots.size() && !index; ++r)
      if (s.robots[r].id == c.robot_names[i]) index = r;
    if (!index) d.add("robots[" + std::to_string(i) + "] " + c.robot_names[i] + " is not a robot of the scenario");
    else if (previous && *index <= *previous)
      d.add("robots[" + std::to_string(i) + "] " + c.robot_names[i] + " is out of the scenario's order");
    if (index) previous = index;
  }
}

/// Looks up and compares the certificate's instance and scenario. Returns whether every input a
/// source states was bound to one (a source at hand that differs is a finding).
bool check_sources(const ParsedCertificate& c, const verify::SourceSearch& search, AllocationAuditReport& report) {
  auto& f = report.findings;
  bool bound = false;
  const auto lookup = [&](const SourceRecord& r, const char* what) -> std::optional<verify::FoundSource> {
    auto found = verify::find_source(search, r.file, r.sha256);
    if (!found) {
      report.notes.push_back(std::string(what) + " " + r.file + " not found: inputs not compared with it");
      return std::nullopt;
    }
    if (const std::string hash = verify::sha256_hex(found->text); hash != r.sha256) {
      f.push_back(std::string("the ") + what + " " + found->path + " has SHA-256 " + hash +
                  ", the certificate states " + r.sha256);
      return std::nullopt;
    }
    return found;
  };
  if (c.instance) {
    if (auto found = lookup(*c.instance, "instance")) {
      const auto read = read_instance(found->text, found->path);
      if (!read.problem) {
        f.push_back("the instance " + found->path + " does not read as an instance" +
                    (read.diagnostics.empty() ? "" : ": " + read.diagnostics.front().message));
      } else {
        compare_with_instance(c, *read.problem, found->path, f);
        report.notes.push_back("instance " + found->path +
                               " (SHA-256 matches): names, thresholds, values, lower bounds and provenance "
                               "compared exactly");
        bound = true;
      }
    }
  }
  if (c.scenario) {
    if (auto found = lookup(*c.scenario, "scenario")) {
      const auto read = mdp::read_scenario(found->text, found->path);
      if (!read.scenario) {
        f.push_back("the scenario " + found->path + " does not read as a scenario" +
                    (read.diagnostics.empty() ? "" : ": " + read.diagnostics.front().message));
      } else {
        compare_with_scenario(c, *read.scenario, found->path, f);
        report.notes.push_back("scenario " + found->path +
                               " (SHA-256 matches): task names, thresholds and robots compared exactly; the "
                               "values are the robots' learned estimates (they bear on the objective only)");
        bound = true;
      }
    }
  }
  return bound;
}

/// --expect-threshold: the auditor's own statement of P_k; a certificate below it is invalid.
std::vector<bool> check_expectations(const ParsedCertificate& c, const std::vector<ExpectedThreshold>& expected,
                                     AllocationAuditReport& report) {
  std::vector<bool> stated(c.k(), false);
  for (const ExpectedThreshold& x : expected) {
    const auto want = detail::parse_q(x.threshold);
    const auto k = std::find(c.task_names.begin(), c.task_names.end(), x.task) - c.task_names.begin();
    if (!want) {
      report.findings.push_back("expected threshold " + x.task + "=" + x.threshold + " is not an exact number");
    } else if (static_cast<std::size_t>(k) == c.k()) {
      report.findings.push_back("expected task " + x.task + " is not in the certificate");
    } else if (c.threshold[k].value < *want) {
      report.findings.push_back("task " + x.task + ": the certificate's threshold " + c.threshold[k].text +
                                " is below the expected " + x.threshold);
    } else {
      stated[k] = true;
    }
  }
  return stated;
}

/// The inputs taken on trust, given what was bound.
void list_unbound(const ParsedCertificate& c, bool source_bound, const std::vector<bool>& threshold_stated,
                  std::size_t without_provenance, AllocationAuditReport& report) {
  if (source_bound) {
    // The instance states every lower bound; a scenario states none, so there each needs its own.
    if (c.scenario && without_provenance > 0)
      report.unbound.push_back(std::to_string(without_provenance) + " lower bounds without provenance");
    return;
  }
  const auto missing = [](const char* what, const std::string& file) {
    return file == "-" ? std::string("the ") + what + " was read from standard input (-)"
                       : std::string("the ") + what + " " + file + " is not at hand";
  };
  const std::string why = c.instance ? missing("instance", c.instance->file)
                          : c.scenario ? missing("scenario", c.scenario->file)
                                       : "the certificate names no source file";
  std::string tasks;
  for (std::size_t k = 0; k < c.k(); ++k)
    if (!threshold_stated[k]) tasks += (tasks.empty() ? "" : ", ") + c.task_names[k];
  if (!tasks.empty()) report.unbound.push_back("thresholds of " + tasks + " (" + why + ")");
  if (without_provenance > 0)
    report.unbound.push_back(std::to_string(without_provenance) + " lower bounds without provenance (" + why + ")");
  report.unbound.push_back("robot and task names, values and provenance links (" + why + ")");
}

}  // namespace

AllocationAuditReport audit_allocation_certificate(std::string_view text, const std::string& base_dir,
                                                   const std::string& file_name, const AllocationAuditOptions& options) {
  AllocationAuditReport report;
  const auto malformed = [&](const std::string& message, std::uint32_t line = 0, std::uint32_t column = 0) {
    report = AllocationAuditReport{};
    logic::Diagnostic d;
    d.where = {file_name, line, column};
    d.message = message;
    if (line) d.source_line = logic::line_of(text, line);
    report.diagnostics.push_back(d);
    report.malformed = true;
    return report;
  };
  auto parsed = detail::parse_json_exact(text);
  if (!parsed.ok) return malformed(detail::json_error_message(parsed), parsed.line, parsed.column);
  try {
    const ParsedCertificate c = parse_certificate(parsed.value);
    report.robots = c.n();
    verify::SourceSearch search = options.sources;
    if (search.certificate_dir.empty()) search.certificate_dir = base_dir;
    Steps steps{options.progress, c.k() + c.provenance.size()};
    check_constraints(c, report, steps);
    const ProvenanceOutcome provenance = check_provenance(c, search, report, steps);
    steps.advance(steps.total - steps.done);
    const bool source_bound = check_sources(c, search, report);
    const std::vector<bool> stated = check_expectations(c, options.expected_thresholds, report);
    list_unbound(c, source_bound, stated, provenance.without, report);
    report.notes.push_back("checked exactly: (3c), (3d), (4) for " + std::to_string(c.k()) +
                           " tasks, ranges, objective; " + std::to_string(report.adaptive_checked) + " adaptive and " +
                           std::to_string(report.static_checked) + " static provenances");
    if (c.solver)
      report.notes.push_back("solver claims (mode, status, gap) are reported, not verified: " +
                             detail::exact_json_dump(*c.solver, -1));
  } catch (const Malformed& m) {
    return malformed(m.message);
  } catch (const std::exception& e) {
    return malformed(std::string("unexpected: ") + e.what());
  }
  report.valid = report.findings.empty();
  report.verdict = verify::verdict_of(!report.valid, !report.unbound.empty());
  return report;
}

}  // namespace twtlkit::alloc
