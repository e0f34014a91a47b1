// Validation and construction of AllocationProblem (see problem.hpp).
#include "twtlkit/alloc/problem.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "exact.hpp"
#include "twtlkit/verify/confidence.hpp"

namespace twtlkit::alloc {

const char* confidence_method_name(ConfidenceMethod method) {
  switch (method) {
    case ConfidenceMethod::Wilson: return "wilson";
    case ConfidenceMethod::ClopperPearson: return "clopper-pearson";
    case ConfidenceMethod::AnytimeClopperPearson: return "anytime-clopper-pearson";
  }
  return "?";
}

std::optional<ConfidenceMethod> parse_confidence_method(std::string_view name) {
  for (ConfidenceMethod m : {ConfidenceMethod::Wilson, ConfidenceMethod::ClopperPearson,
                             ConfidenceMethod::AnytimeClopperPearson})
    if (name == confidence_method_name(m)) return m;
  return std::nullopt;
}

namespace {

std::string fmt_number(const ExactValue& v) { return v.text.empty() ? std::to_string(v.value) : v.text; }

// Text must parse and its double must be (within rounding) the stored double.
std::optional<std::string> check_exact(const ExactValue& v, const std::string& where) {
  if (!std::isfinite(v.value)) return where + ": value is not finite";
  const auto q = detail::parse_q(v.text);
  if (!q) return where + ": '" + v.text + "' is not an exact decimal or p/q number";
  const double d = detail::to_double(*q);
  if (!(std::fabs(d - v.value) <= 4 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(d))))
    return where + ": exact text '" + v.text + "' disagrees with its double value";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const AllocationProblem& p) {
  const std::size_t n = p.num_robots(), k = p.num_tasks();
  if (n == 0) return std::string("robots: at least one robot is required");
  if (k == 0) return std::string("tasks: at least one task is required");
  if (n > kMaxRobots) return "robots: " + std::to_string(n) + " robots exceed the limit " + std::to_string(kMaxRobots);
  if (k > kMaxTasks) return "tasks: " + std::to_string(k) + " tasks exceed the limit " + std::to_string(kMaxTasks);
  if (n * (k + 1) > kMaxEntries)
    return "value: N·(K+1) = " + std::to_string(n * (k + 1)) + " entries exceed the limit " + std::to_string(kMaxEntries);
  if (p.value.size() != n * (k + 1)) return std::string("value: expected N × (K+1) entries");
  if (p.lower_bound.size() != n * k) return std::string("lower_bound: expected N × K entries");
  if (!p.provenance.empty() && p.provenance.size() != n * k) return std::string("provenance: expected N × K entries");
  std::set<std::string> names;
  for (std::size_t j = 0; j < k; ++j) {
    const auto where = "tasks[" + std::to_string(j) + "]";
    if (p.tasks[j].name.empty()) return where + ".name: empty task name";
    if (!names.insert(p.tasks[j].name).second) return where + ".name: duplicate task name '" + p.tasks[j].name + "'";
    if (auto e = check_exact(p.tasks[j].threshold, where + ".threshold")) return e;
    const auto t = *detail::parse_q(p.tasks[j].threshold.text);
    if (t < 0 || t >= 1)
      return where + ".threshold: " + fmt_number(p.tasks[j].threshold) + " is outside [0, 1) (a threshold of 1 can never be certified)";
  }
  names.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const auto where = "robots[" + std::to_string(i) + "]";
    if (p.robots[i].empty()) return where + ": empty robot name";
    if (!names.insert(p.robots[i]).second) return where + ": duplicate robot name '" + p.robots[i] + "'";
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j <= k; ++j) {
      const auto where = "value[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      if (auto e = check_exact(p.value[i * (k + 1) + j], where)) return e;
      if (std::fabs(p.value[i * (k + 1) + j].value) > 1e12) return where + ": |value| exceeds 1e12";
    }
    for (std::size_t j = 0; j < k; ++j) {
      const auto where = "lower_bound[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      const auto& l = p.lower_bound[i * k + j];
      if (auto e = check_exact(l, where)) return e;
      const auto q = *detail::parse_q(l.text);
      if (q < 0 || q > 1) return where + ": " + fmt_number(l) + " is outside [0, 1]";
    }
  }
  for (std::size_t e = 0; e < p.provenance.size(); ++e) {
    const auto where = "provenance[" + std::to_string(e / k) + "][" + std::to_string(e % k) + "]";
    if (const auto* a = std::get_if<AdaptiveProvenance>(&p.provenance[e])) {
      if (a->n_success > a->n) return where + ": n_success > n";
      if (a->method == ConfidenceMethod::Wilson) {
        const auto z = detail::parse_q(a->z);
        if (!z || *z < 0) return where + ".z: expected an exact number >= 0";
      } else {
        const auto al = detail::parse_q(a->alpha);
        if (!al || *al <= 0 || *al >= 1) return where + ".alpha: expected an exact number in (0, 1)";
        if (a->n > verify::kMaxExactTrials)
          return where + ".n: too large for the exact Clopper-Pearson check";
      }
    }
  }
  return std::nullopt;
}

AllocationProblem make_problem(std::string name, std::vector<std::string> task_names,
                               const std::vector<double>& thresholds, std::vector<std::string> robot_names,
                               const std::vector<double>& value, const std::vector<double>& lower_bound) {
  AllocationProblem p;
  p.name = std::move(name);
  if (task_names.size() != thresholds.size()) throw std::invalid_argument("make_problem: task names vs thresholds");
  const auto exact = [](double v) {
    return ExactValue{v, std::isfinite(v) ? verify::exact_decimal(v) : std::string("nan")};
  };
  for (std::size_t k = 0; k < task_names.size(); ++k) p.tasks.push_back(Task{std::move(task_names[k]), exact(thresholds[k])});
  p.robots = std::move(robot_names);
  for (double v : value) p.value.push_back(exact(v));
  for (double l : lower_bound) p.lower_bound.push_back(exact(l));
  if (auto e = validate(p)) throw std::invalid_argument(*e);
  return p;
}

}  // namespace twtlkit::alloc
