// Scenarios, interval models (JSON, DRN, or Python data through the JSON reader), robust
// step-bounded reachability (sound double path, exact rational path) and the static lower bounds
// of a scenario (verify/scenario_bounds.hpp, the pipeline `twtlkit bound` runs).
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "twtlkit/logic/print.hpp"
#include "twtlkit/mdp/scenario_yaml.hpp"
#include "twtlkit/verify/certificate.hpp"
#include "twtlkit/verify/drn.hpp"
#include "twtlkit/verify/exact_reachability.hpp"
#include "twtlkit/verify/model_json.hpp"
#include "twtlkit/verify/probability_text.hpp"
#include "twtlkit/verify/robust_reachability.hpp"
#include "twtlkit/verify/scenario_bounds.hpp"
#include "twtlkit/verify/sha256.hpp"

namespace twtlkit::python {

namespace {

/// A model file as read: the interval model, its initial state and goal set, and where it came from.
struct PyModel {
  std::shared_ptr<const verify::ModelFile> file;
  std::string name;    ///< file name, or "<python>"
  std::string sha256;  ///< of the text it was read from
};

/// A scenario as read, with its text's SHA-256 (bound certificates record it).
struct PyScenario {
  std::shared_ptr<const mdp::Scenario> scenario;
  std::string sha256;
};

using Progress = std::optional<std::function<void(std::uint64_t, std::uint64_t)>>;

/// A progress callback for C++ code running without the GIL: takes the GIL for the Python call.
std::function<void(std::uint64_t, std::uint64_t)> with_gil(const Progress& progress) {
  if (!progress) return {};
  const auto* f = &*progress;  // outlives the C++ call it is passed to
  return [f](std::uint64_t done, std::uint64_t total) {
    py::gil_scoped_acquire acquire;
    (*f)(done, total);
  };
}

PyModel read_model(const std::string& text, const std::string& name, bool drn, const std::string& goal_label) {
  verify::ModelReadResult read;
  {
    py::gil_scoped_release release;
    read = drn ? verify::read_model_drn(text, name, {goal_label}) : verify::read_model_json(text, name);
  }
  if (!read.file) raise_spec_error(read.diagnostics);
  return PyModel{std::make_shared<const verify::ModelFile>(std::move(*read.file)), name, verify::sha256_hex(text)};
}

verify::Quantifier quantifier_of(const verify::IntervalModel& model, const std::optional<std::string>& text) {
  if (!text) return model.type() == verify::ModelType::Imdp ? verify::Quantifier::MaxMin : verify::Quantifier::Min;
  const auto q = verify::parse_quantifier(*text);
  if (!q) throw py::value_error("unknown quantifier '" + *text + "' (min, max, maxmin, maxmax, minmin, minmax)");
  return *q;
}

py::dict reachability(const PyModel& m, const std::vector<std::uint32_t>& horizons,
                      const std::optional<std::string>& quantifier, bool exact, bool all_states,
                      const Progress& progress) {
  const verify::ModelFile& file = *m.file;
  const verify::Quantifier q = quantifier_of(file.model, quantifier);
  for (const std::uint32_t k : horizons)
    if (k > 1'000'000) throw py::value_error("horizon " + std::to_string(k) + " is above 1000000");
  verify::ReachabilityResult fast;
  std::optional<verify::ExactReachabilityResult> exact_result;
  {
    py::gil_scoped_release release;
    verify::ReachabilityOptions options;
    options.quantifier = q;
    options.progress = with_gil(progress);
    fast = verify::robust_reachability(file.model, file.goal, horizons, options);
    if (exact) {
      const verify::ModelState init[1] = {file.initial};
      exact_result = verify::exact_robust_reachability(
          file.model, file.goal, horizons, q,
          all_states ? std::span<const verify::ModelState>{} : std::span<const verify::ModelState>(init));
    }
  }
  const std::size_t init = file.initial.index();
  py::dict out;
  out["initial"] = file.model.state_name(file.initial);
  out["quantifier"] = std::string(verify::to_string(q));
  out["guarantee"] = std::string(verify::to_string(fast.guarantee));
  out["horizons"] = horizons;
  py::list lower, lower_text, exact_values, states_values, states_exact;
  for (std::size_t i = 0; i < horizons.size(); ++i) {
    lower.append(fast.values[i][init]);
    lower_text.append(verify::probability_text(fast.values[i][init], verify::Rounding::Down));
    if (exact_result) {
      const auto& row = exact_result->values[i];
      exact_values.append(fraction(all_states ? row[init] : row[0]));
      if (all_states) {
        py::list r;
        for (const auto& v : row) r.append(fraction(v));
        states_exact.append(r);
      }
    }
    if (all_states) states_values.append(fast.values[i]);
  }
  out["lower_bound"] = lower;
  out["lower_bound_text"] = lower_text;
  out["exact"] = exact_result ? py::object(exact_values) : py::object(py::none());
  if (all_states) {
    out["states"] = file.model.state_names();
    out["state_lower_bounds"] = states_values;
    out["state_exact"] = exact_result ? py::object(states_exact) : py::object(py::none());
  }
  return out;
}

PyScenario load_scenario(const std::string& text, const std::string& file) {
  mdp::ScenarioReadResult read;
  {
    py::gil_scoped_release release;
    read = mdp::read_scenario(text, file);
  }
  if (!read.scenario) raise_spec_error(read.diagnostics);
  return PyScenario{std::make_shared<const mdp::Scenario>(std::move(*read.scenario)), verify::sha256_hex(text)};
}

py::tuple cell_tuple(mdp::Cell c) { return py::make_tuple(c.row, c.col); }

std::size_t index_of(const std::optional<std::size_t>& found, const std::string& what, const std::string& name) {
  if (!found) throw py::value_error("no " + what + " '" + name + "' in the scenario");
  return *found;
}

py::dict static_bounds(const PyScenario& s, const std::optional<std::vector<std::string>>& robot_ids,
                       const std::optional<std::vector<std::string>>& task_names, const py::object& start,
                       const std::optional<std::string>& policy_text, const std::string& pi_eps_on_text,
                       bool certificate, const Progress& progress) {
  const mdp::Scenario& sc = *s.scenario;
  std::vector<std::size_t> robots, tasks;
  if (robot_ids)
    for (const auto& id : *robot_ids) robots.push_back(index_of(mdp::find_robot(sc, id), "robot", id));
  else
    for (std::size_t r = 0; r < sc.robots.size(); ++r) robots.push_back(r);
  if (task_names)
    for (const auto& name : *task_names) tasks.push_back(index_of(mdp::find_task(sc, name), "task", name));
  else
    for (std::size_t t = 0; t < sc.tasks.size(); ++t) tasks.push_back(t);
  std::optional<verify::BoundPolicy> policy;
  if (policy_text) {
    policy = verify::parse_bound_policy(*policy_text);
    if (!policy) throw py::value_error("policy must be 'pi-eps' or 'robust-optimal'");
  }
  const auto pi_eps_on = verify::parse_pi_eps_on(pi_eps_on_text);
  if (!pi_eps_on) throw py::value_error("pi_eps_on must be 'normal' or 'relaxed'");
  bool all_cells = false;
  std::optional<mdp::Cell> from;
  if (py::isinstance<py::str>(start)) {
    if (start.cast<std::string>() != "all") throw py::value_error("start must be None, 'all' or a cell (row, col)");
    all_cells = true;
  } else if (!start.is_none()) {
    const auto rc = start.cast<std::pair<std::int32_t, std::int32_t>>();
    from = mdp::Cell{rc.first, rc.second};
  }
  const bool want_pi = !policy || *policy == verify::BoundPolicy::PiEps;
  const bool want_ro = !policy || *policy == verify::BoundPolicy::RobustOptimal;

  std::vector<verify::ScenarioBound> rows;
  std::string certificate_text;
  {
    py::gil_scoped_release release;
    const auto report = with_gil(progress);
    verify::ScenarioModels models(sc);
    for (std::size_t r : robots)
      for (std::size_t t : tasks) {
        verify::ScenarioBoundRequest request;
        request.robot = r;
        request.task = t;
        if (!all_cells) request.from = {from ? *from : sc.robots[r].start};
        request.policy = policy;
        request.pi_eps_on = *pi_eps_on;
        request.keep_models = certificate;
        rows.push_back(verify::scenario_bound(models, request));
        if (report) report(rows.size(), robots.size() * tasks.size());
      }
    if (certificate) {
      std::vector<verify::BoundEntry> entries;
      for (const auto& row : rows)
        for (verify::BoundPolicy which : {verify::BoundPolicy::PiEps, verify::BoundPolicy::RobustOptimal})
          if (which == verify::BoundPolicy::PiEps ? want_pi : want_ro)
            entries.push_back(verify::bound_entry(models, row, which, row.robot));
      verify::share_models(models, entries);
      certificate_text = verify::write_bound_certificate({"scenario", sc.file, s.sha256}, entries);
    }
  }
  py::dict out;
  out["scenario"] = sc.file;
  out["horizon"] = sc.episode_length;
  out["guarantee"] =
      "sound lower bound: each value is computed with downward rounding and is never above the exact "
      "minimum, over every transition distribution inside the Assumption-1 intervals, of the probability "
      "of satisfying the task within the horizon (paper §4.2 A); audit(certificate) re-checks it exactly";
  py::list robot_list, task_list, bounds;
  for (std::size_t r : robots) robot_list.append(sc.robots[r].id);
  for (std::size_t t : tasks) task_list.append(sc.tasks[t].name);
  for (const auto& row : rows) {
    py::dict b;
    b["robot"] = sc.robots[row.robot].id;
    b["task"] = sc.tasks[row.task].name;
    b["epsilon_i"] = fraction(row.bound.epsilon);
    py::list cells, pi, ro;
    for (std::size_t c = 0; c < row.cells.size(); ++c) {
      cells.append(cell_tuple(row.cells[c]));
      pi.append(row.bound.starts[c].pi_eps);
      ro.append(row.bound.starts[c].robust_optimal);
    }
    b["cells"] = cells;
    b["pi_eps"] = want_pi ? py::object(pi) : py::object(py::none());
    b["robust_optimal"] = want_ro ? py::object(ro) : py::object(py::none());
    b["dfa_states"] = row.dfa_states;
    b["product_states"] = row.product.product.num_states();
    b["product_transitions"] = row.product.product.num_transitions();
    bounds.append(b);
  }
  out["robots"] = robot_list;
  out["tasks"] = task_list;
  out["rows"] = sc.map.rows;
  out["cols"] = sc.map.cols;
  out["start"] = all_cells ? py::object(py::str("all")) : from ? py::object(cell_tuple(*from)) : py::object(py::none());
  out["bounds"] = bounds;
  out["certificate"] = certificate ? py::object(py::str(certificate_text)) : py::object(py::none());
  return out;
}

}  // namespace

void bind_verify(py::module_& m) {
  py::class_<PyModel>(m, "IntervalModel",
                      "An explicit interval DTMC or MDP with its initial state and goal set, as read from "
                      "a twtlkit JSON model or a Storm DRN file (read_model / twtlkit.load_model).")
      .def_property_readonly("type", [](const PyModel& p) { return std::string(verify::to_string(p.file->model.type())); })
      .def_property_readonly("name", [](const PyModel& p) { return p.name; })
      .def_property_readonly("sha256", [](const PyModel& p) { return p.sha256; })
      .def_property_readonly("num_states", [](const PyModel& p) { return p.file->model.num_states(); })
      .def_property_readonly("num_choices", [](const PyModel& p) { return p.file->model.num_choices(); })
      .def_property_readonly("num_transitions", [](const PyModel& p) { return p.file->model.num_transitions(); })
      .def_property_readonly("states", [](const PyModel& p) { return p.file->model.state_names(); })
      .def_property_readonly("initial", [](const PyModel& p) { return p.file->model.state_name(p.file->initial); })
      .def_property_readonly("goal",
                             [](const PyModel& p) {
                               std::vector<std::string> out;
                               for (std::uint32_t s = 0; s < p.file->model.num_states(); ++s)
                                 if (p.file->goal[s]) out.push_back(p.file->model.state_name(verify::ModelState(s)));
                               return out;
                             })
      .def_property_readonly(
          "transitions",
          [](const PyModel& p) {
            const verify::IntervalModel& model = p.file->model;
            py::list out;
            for (std::uint32_t s = 0; s < model.num_states(); ++s)
              for (std::uint32_t c = model.choice_begin(verify::ModelState(s)); c < model.choice_end(verify::ModelState(s)); ++c)
                for (std::uint32_t t = model.row_begin(c); t < model.row_end(c); ++t) {
                  py::dict e;
                  e["from"] = model.state_name(verify::ModelState(s));
                  if (model.type() == verify::ModelType::Imdp) e["action"] = model.action_name(c);
                  e["to"] = model.state_name(model.target(t));
                  e["lower"] = fraction(model.lower(t));
                  e["upper"] = fraction(model.upper(t));
                  out.append(e);
                }
            return out;
          },
          "[{'from', ('action',) 'to', 'lower', 'upper'}] with exact Fraction endpoints")
      .def("to_json", [](const PyModel& p) { return verify::write_model_json(p.file->model, p.file->initial, p.file->goal); })
      .def("__repr__", [](const PyModel& p) {
        return "twtlkit.IntervalModel(" + std::string(verify::to_string(p.file->model.type())) + ", " +
               std::to_string(p.file->model.num_states()) + " states, " + std::to_string(p.file->model.num_transitions()) +
               " transitions)";
      });

  m.def("read_model", &read_model, py::arg("text"), py::arg("name") = "<python>", py::arg("drn") = false,
        py::arg("goal_label") = "goal",
        "Reads an interval model from the text of a twtlkit JSON model (or, drn=True, a Storm DRN file). "
        "Probabilities are read exactly; a bad model raises twtlkit.SpecError, located.");
  m.def("robust_reachability", &reachability, py::arg("model"), py::arg("horizons"), py::kw_only(),
        py::arg("quantifier") = py::none(), py::arg("exact") = false, py::arg("all_states") = false,
        py::arg("progress") = py::none(),
        "Step-bounded robust reachability of the goal from the initial state for every horizon K "
        "(what `twtlkit verify` computes). 'lower_bound': sound lower bounds (float, directed rounding, "
        "never above the exact value; 'lower_bound_text' the same printed with 17 digits rounded down), "
        "'exact': the exact values as fractions.Fraction when exact=True. Quantifier: min (default) / max "
        "for an interval DTMC, maxmin (default) / maxmax / minmin / minmax for an interval MDP. "
        "progress(done, total) is called after each step. Releases the GIL.");

  py::class_<PyScenario>(m, "Scenario", "A validated scenario (YAML): grid map, regions, robot types, robots, tasks.")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario->name; })
      .def_property_readonly("file", [](const PyScenario& s) { return s.scenario->file; })
      .def_property_readonly("sha256", [](const PyScenario& s) { return s.sha256; })
      .def_property_readonly("rows", [](const PyScenario& s) { return s.scenario->map.rows; })
      .def_property_readonly("cols", [](const PyScenario& s) { return s.scenario->map.cols; })
      .def_property_readonly("episode_length", [](const PyScenario& s) { return s.scenario->episode_length; })
      .def_property_readonly("propositions", [](const PyScenario& s) { return mdp::proposition_names(*s.scenario); })
      .def_property_readonly("robot_types",
                             [](const PyScenario& s) {
                               py::list out;
                               for (const auto& t : s.scenario->robot_types) {
                                 py::dict d;
                                 d["name"] = t.name;
                                 d["mobility"] = t.mobility == mdp::Mobility::Aerial ? "aerial" : "ground";
                                 d["epsilon"] = t.epsilon;
                                 d["epsilon_estimate"] = t.epsilon_estimate;
                                 out.append(d);
                               }
                               return out;
                             }, "'epsilon' is the true slip (the simulator's), 'epsilon_estimate' ε_i (the robots')")
      .def_property_readonly("robots",
                             [](const PyScenario& s) {
                               py::list out;
                               for (const auto& r : s.scenario->robots) {
                                 py::dict d;
                                 d["id"] = r.id;
                                 d["type"] = s.scenario->robot_types[r.type].name;
                                 d["start"] = cell_tuple(r.start);
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("tasks",
                             [](const PyScenario& s) {
                               py::list out;
                               for (const auto& t : s.scenario->tasks) {
                                 py::dict d;
                                 d["name"] = t.name;
                                 d["formula"] = t.formula_text;
                                 d["normalized"] = logic::to_string(*t.formula);
                                 d["threshold"] = t.threshold;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("regions",
                             [](const PyScenario& s) {
                               py::dict out;
                               for (const auto& r : s.scenario->regions) {
                                 py::list cells;
                                 for (const auto& c : r.cells) cells.append(cell_tuple(c));
                                 out[py::str(r.name)] = cells;
                               }
                               return out;
                             }, "region name → its cells (row, col)")
      .def("__repr__", [](const PyScenario& s) {
        return "twtlkit.Scenario('" + s.scenario->name + "', " + std::to_string(s.scenario->robots.size()) + " robots, " +
               std::to_string(s.scenario->tasks.size()) + " tasks)";
      });

  m.def("read_scenario", &load_scenario, py::arg("text"), py::arg("file") = "<scenario>",
        "Reads a scenario from YAML text; errors raise twtlkit.SpecError located in the YAML.");
  m.def("static_bounds", &static_bounds, py::arg("scenario"), py::kw_only(), py::arg("robots") = py::none(),
        py::arg("tasks") = py::none(), py::arg("start") = py::none(), py::arg("policy") = py::none(),
        py::arg("pi_eps_on") = "normal", py::arg("certificate") = false, py::arg("progress") = py::none(),
        "Static lower bounds (paper §4.2 A) per robot × task × start cell, under π^ε and the robust-optimal "
        "policy, as `twtlkit bound` computes them. start: None (each robot's start cell), (row, col), or "
        "'all' (every cell the robot may occupy). The 'guarantee' field states what each number means. "
        "certificate=True adds the bound certificate's text (audit it with twtlkit.audit). Releases the GIL.");
}

}  // namespace twtlkit::python
