// Allocation certificate writer (see certificate.hpp).
#include "twtlkit/alloc/certificate.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "exact.hpp"
#include "json_exact.hpp"
#include "twtlkit/verify/probability_text.hpp"

namespace twtlkit::alloc {

std::string write_allocation_certificate(const AllocationProblem& p, const AllocationResult& r,
                                         const CertificateContext& context) {
  using nlohmann::ordered_json;
  const std::size_t n = p.num_robots(), k = p.num_tasks();
  if (r.allocation.p.size() != n * (k + 1) || r.allocation.columns != k + 1)
    throw std::invalid_argument("write_allocation_certificate: the result carries no allocation");
  ordered_json j;
  j["kind"] = std::string(kAllocationCertificateKind);
  j["format_version"] = 1;
  j["generator"] = "twtlkit allocate";
  j["meaning"] =
      "Each robot i runs task k with probability allocation[i][k] (column K+1 = own reward). With L[i][k] lower "
      "bounds on robot i's probability of completing task k, 1 - prod_i (1 - allocation[i][k]*L[i][k]) >= "
      "threshold[k] (paper eq. (4)) guarantees each task's threshold (Proposition 4.1). All numbers in "
      "quotes are exact.";
  // Where the inputs come from, so that the audit can bind each one to its source.
  if (context.kind == CertificateSourceKind::Instance) {
    j["instance"] = {{"name", p.name}, {"file", context.file}, {"sha256", context.sha256}};
  } else {
    j["instance"] = {{"name", p.name}};
    j["scenario"] = {{"file", context.file}, {"sha256", context.sha256}};
  }
  j["tasks"] = ordered_json::array();
  for (const auto& t : p.tasks) j["tasks"].push_back({{"name", t.name}, {"threshold", t.threshold.text}});
  j["robots"] = p.robots;
  ordered_json alloc = ordered_json::array(), lb = ordered_json::array(), val = ordered_json::array(),
               prov = ordered_json::array();
  detail::Q objective(0);
  for (std::size_t i = 0; i < n; ++i) {
    ordered_json arow = ordered_json::array(), lrow = ordered_json::array(), vrow = ordered_json::array(),
                 prow = ordered_json::array();
    for (std::size_t c = 0; c <= k; ++c) {
      const detail::Q q(r.allocation.at(i, c));
      arow.push_back(detail::q_text(q));
      vrow.push_back(p.value[i * (k + 1) + c].text);
      objective += q * *detail::parse_q(p.value[i * (k + 1) + c].text);
    }
    for (std::size_t c = 0; c < k; ++c) {
      lrow.push_back(p.l_exact(i, c).text);
      if (!p.provenance.empty()) {
        // Exact numbers inside provenance (z, alpha) are marked strings (json_exact.hpp); here
        // they stay strings, as every exact number of the certificate.
        ordered_json entry = ordered_json::parse(detail::provenance_json(p.provenance[i * k + c]).dump());
        for (auto& field : entry.items())
          if (field.value().is_string() && field.value().get_ref<const std::string&>().rfind(detail::kNumberMark, 0) == 0)
            field.value() = field.value().get<std::string>().substr(1);
        prow.push_back(std::move(entry));
      }
    }
    alloc.push_back(arow);
    lb.push_back(lrow);
    val.push_back(vrow);
    if (!p.provenance.empty()) prov.push_back(prow);
  }
  j["allocation"] = alloc;
  j["lower_bound"] = lb;
  if (!p.provenance.empty()) j["provenance"] = prov;
  j["value"] = val;
  j["objective"] = detail::q_text(objective);
  j["objective_decimal"] = detail::to_double(objective);
  // Display values, rounded down at full precision (issue 13 §5; verify/probability_text.hpp):
  // a JSON library's shortest decimal may lie above the double, and the double's few digits of a
  // probability near 1 would read as 1.
  auto lower_numbers = [](const std::vector<double>& xs) {
    ordered_json out = ordered_json::array();
    for (const double x : xs)
      out.push_back(std::isfinite(x) ? ordered_json(detail::kNumberMark + verify::probability_text(x, verify::Rounding::Down))
                                     : ordered_json(nullptr));
    return out;
  };
  j["task_probability"] = lower_numbers(r.task_probability);
  j["task_margin_lower"] = lower_numbers(r.task_margin);
  ordered_json solver;
  solver["mode"] = to_string(r.mode);
  solver["status"] = to_string(r.status);
  solver["upper_bound"] = r.upper_bound ? ordered_json(*r.upper_bound) : ordered_json(nullptr);
  solver["gap"] = r.gap ? ordered_json(*r.gap) : ordered_json(nullptr);
  solver["nodes"] = r.nodes;
  if (r.start) solver["start"] = to_string(*r.start);
  if (r.zero_one_objective) {
    solver["zero_one_objective"] = *r.zero_one_objective;
    solver["zero_one_proven"] = r.zero_one_proven;
  }
  solver["solve_seconds"] = r.solve_seconds;
  solver["message"] = r.message;
  j["solver"] = solver;
  std::string out = detail::unmark_numbers(j.dump(2));
  out += '\n';
  return out;
}

}  // namespace twtlkit::alloc
