// Allocation (problem (3)/(4), every mode, every answer certified exactly) and the exact audit of
// bound and allocation certificates, as `twtlkit allocate` and `twtlkit audit` run them.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "twtlkit/alloc/certificate.hpp"
#include "twtlkit/alloc/instance_io.hpp"
#include "twtlkit/alloc/solve.hpp"
#include "twtlkit/verify/audit_sources.hpp"
#include "twtlkit/verify/certificate.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::python {

namespace {

py::object optional_float(const std::optional<double>& x) { return x ? py::object(py::float_(*x)) : py::object(py::none()); }

py::dict allocate(const std::string& text, const std::string& name, const std::string& mode,
                  const std::string& solver, double gap, double time_limit, bool certificate) {
  alloc::SolveOptions options;
  if (mode == "stochastic") options.mode = alloc::Mode::Stochastic;
  else if (mode == "deterministic") options.mode = alloc::Mode::Deterministic;
  else if (mode == "global") options.mode = alloc::Mode::Global;
  else throw py::value_error("mode must be 'stochastic', 'deterministic' or 'global'");
  if (solver == "ipopt") options.local_solver = alloc::LocalSolver::Ipopt;
  else if (solver != "interior-point") throw py::value_error("solver must be 'interior-point' or 'ipopt'");
  if (!(gap >= 0) || !(time_limit > 0)) throw py::value_error("gap must be >= 0 and time_limit > 0");
  options.gap = gap;
  options.time_limit = time_limit;
  options.starts = alloc::multistart();  // what `twtlkit allocate` runs (issue 12)
  alloc::InstanceReadResult read;
  alloc::AllocationResult r;
  std::string certificate_text;
  {
    py::gil_scoped_release release;
    read = alloc::read_instance(text, name);
    if (read.problem) {
      r = alloc::solve_allocation(*read.problem, options);
      // The instance is recorded by name and SHA-256 only when it came from a file ("<…>": not).
      const bool from_file = !name.empty() && name.front() != '<';
      if (certificate && !r.allocation.p.empty())
        certificate_text = alloc::write_allocation_certificate(
            *read.problem, r, {from_file ? name : std::string(), from_file ? verify::sha256_hex(text) : std::string()});
    }
  }
  if (!read.problem) raise_spec_error(read.diagnostics);
  const alloc::AllocationProblem& p = *read.problem;
  const bool has = !r.allocation.p.empty();
  py::dict out;
  out["status"] = alloc::to_string(r.status);
  out["mode"] = alloc::to_string(r.mode);
  out["robots"] = p.robots;
  py::list task_names, thresholds;
  for (const auto& t : p.tasks) {
    task_names.append(t.name);
    thresholds.append(fraction(verify::parse_exact(t.threshold.text).value()));
  }
  out["tasks"] = task_names;
  out["thresholds"] = thresholds;
  out["objective"] = has ? py::object(py::float_(r.objective)) : py::object(py::none());
  out["upper_bound"] = optional_float(r.upper_bound);
  out["gap"] = optional_float(r.gap);
  py::list rows;
  for (std::size_t i = 0; i < r.allocation.robots && has; ++i) {
    py::list row;
    for (std::size_t k = 0; k < r.allocation.columns; ++k) row.append(r.allocation.at(i, k));
    rows.append(row);
  }
  out["allocation"] = rows;
  out["task_probability"] = r.task_probability;
  out["task_margin_lower"] = r.task_margin;
  out["exactly_verified"] = r.exactly_verified;
  out["solve_seconds"] = r.solve_seconds;
  out["nodes"] = r.nodes;
  out["start"] = r.start ? py::object(py::str(alloc::to_string(*r.start))) : py::object(py::none());
  out["zero_one_objective"] = optional_float(r.zero_one_objective);
  out["zero_one_proven"] = r.zero_one_proven;
  py::list starts;
  for (const auto& st : r.starts) {
    py::dict d;
    d["start"] = alloc::to_string(st.kind);
    d["objective"] = optional_float(st.objective);
    d["seconds"] = st.seconds;
    starts.append(d);
  }
  out["starts"] = starts;
  out["message"] = r.message;
  if (r.status == alloc::SolveStatus::Infeasible) {
    py::dict inf;
    py::list unreachable;
    for (auto t : r.infeasibility.unreachable) unreachable.append(p.tasks[t.index()].name);
    inf["unreachable"] = unreachable;
    inf["max_probability"] = r.infeasibility.max_probability;
    inf["jointly_infeasible"] = r.infeasibility.jointly_infeasible;
    out["infeasibility"] = inf;
  }
  out["certificate"] = certificate && has ? py::object(py::str(certificate_text)) : py::object(py::none());
  return out;
}

/// The fields every audit reports the same way (as `twtlkit audit --format json`).
template <typename Report>
void add_verdict(py::dict& out, const Report& r) {
  out["verdict"] = std::string(verify::to_string(r.verdict));
  out["valid"] = r.valid;
  out["findings"] = r.findings;
  out["unbound"] = r.unbound;
}

py::dict audit(const std::string& text, const std::string& file, const std::vector<std::string>& sources,
               const std::map<std::string, std::string>& expect_thresholds, const std::optional<std::string>& base_dir) {
  verify::SourceSearch search;
  search.supplied = sources;
  search.certificate_dir = base_dir ? *base_dir
                           : file.empty() || file.front() == '<' ? std::string(".")
                                                                  : std::filesystem::path(file).parent_path().string();
  if (search.certificate_dir.empty()) search.certificate_dir = ".";
  const std::string kind = verify::certificate_kind(text);
  py::dict out;
  out["kind"] = kind;
  if (kind == verify::kBoundCertificateKind) {
    if (!expect_thresholds.empty())
      throw py::value_error("expect_thresholds applies to allocation certificates; this is a bound certificate");
    verify::AuditReport r;
    {
      py::gil_scoped_release release;
      verify::AuditOptions options;
      options.read_source = [&](const verify::CertificateSource& s) -> std::optional<std::string> {
        const auto found = verify::find_source(search, s.file, s.sha256);
        if (!found) return std::nullopt;
        return found->text;
      };
      r = verify::audit_bound_certificate(text, file, options);
    }
    if (r.malformed) {
      if (!r.diagnostics.empty()) raise_spec_error(r.diagnostics);
      raise_spec_error(file, r.findings.empty() ? "not a bound certificate" : r.findings.front());
    }
    add_verdict(out, r);
    out["model_rederived"] = r.model_rederived;
    out["model_note"] = r.model_note;
    py::list claims;
    for (const auto& c : r.claims) {
      py::dict d;
      d["bound"] = c.bound;
      d["robot"] = c.robot;
      d["task"] = c.task;
      d["initial"] = c.initial;
      d["start"] = c.start;
      d["horizon"] = c.horizon;
      d["quantifier"] = c.quantifier;
      d["claimed"] = fraction(c.claimed);
      d["exact"] = fraction(c.exact);
      d["holds"] = c.holds;
      claims.append(d);
    }
    out["claims"] = claims;
    return out;
  }
  if (kind == alloc::kAllocationCertificateKind) {
    alloc::AllocationAuditOptions options;
    options.sources = search;
    for (const auto& [task, p] : expect_thresholds) {
      std::string why;
      if (!verify::parse_exact(p, &why)) throw py::value_error("expect_thresholds['" + task + "']: " + why);
      options.expected_thresholds.push_back({task, p});
    }
    alloc::AllocationAuditReport r;
    {
      py::gil_scoped_release release;
      r = alloc::audit_allocation_certificate(text, search.certificate_dir, file, options);
    }
    if (r.malformed) raise_spec_error(r.diagnostics);
    add_verdict(out, r);
    out["notes"] = r.notes;
    py::list tasks;
    for (const auto& t : r.tasks) {
      py::dict d;
      d["name"] = t.name;
      d["threshold"] = fraction(verify::parse_exact(t.threshold).value());
      d["margin"] = t.margin;
      d["margin_exact"] = t.margin_exact.empty() ? py::none() : fraction(t.margin_exact);
      d["holds"] = t.holds;
      tasks.append(d);
    }
    out["tasks"] = tasks;
    out["robots"] = r.robots;
    return out;
  }
  raise_spec_error(file, kind.empty() ? "not a certificate (no \"kind\", or not a JSON object)"
                                      : "unknown certificate kind '" + kind + "'");
}

}  // namespace

void bind_alloc(py::module_& m) {
  m.def("allocate_text", &allocate, py::arg("text"), py::arg("name") = "<instance>", py::kw_only(),
        py::arg("mode") = "stochastic", py::arg("solver") = "interior-point", py::arg("gap") = 1e-6,
        py::arg("time_limit") = 60.0, py::arg("certificate") = false,
        "Solves the allocation problem (3)/(4) of the instance JSON text, as `twtlkit allocate` does. "
        "Releases the GIL.");
  m.def("audit_text", &audit, py::arg("text"), py::arg("file") = "<certificate>", py::kw_only(),
        py::arg("sources") = std::vector<std::string>{}, py::arg("expect_thresholds") = std::map<std::string, std::string>{},
        py::arg("base_dir") = py::none(),
        "Re-checks a bound or allocation certificate exactly, as `twtlkit audit` does. Releases the GIL.");
}

}  // namespace twtlkit::python
