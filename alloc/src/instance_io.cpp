// Instance JSON reader/writer (see instance_io.hpp). Numbers keep their literal text: a SAX handler
// builds the DOM and stores every floating-point literal as a marked string holding its characters.
#include "twtlkit/alloc/instance_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <set>

#include "exact.hpp"
#include "json_exact.hpp"
#include "twtlkit/logic/counting_iterator.hpp"

namespace twtlkit::alloc {
namespace detail {

namespace {

class ExactDomSax {
 public:
  using json = nlohmann::json;
  /// position: characters the lexer has consumed (a CountingIterator publishes it), to locate
  /// the errors the SAX callbacks themselves raise (depth, duplicate key).
  ExactDomSax(json& root, const std::size_t& position) : root_(root), position_(position) {}

  bool null() { return put(json(nullptr)); }
  bool boolean(bool b) { return put(json(b)); }
  bool number_integer(json::number_integer_t v) { return put(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)); }
  bool number_float(json::number_float_t, const std::string& s) { return put(json(std::string(kNumberMark) + s)); }
  bool string(std::string& s) { return put(json(s)); }
  bool binary(json::binary_t&) { return put(json(nullptr)); }
  bool start_object(std::size_t) {
    if (too_deep()) return false;
    json* slot = place(json::object());
    stack_.push_back(slot);
    keys_.emplace_back();
    return true;
  }
  bool key(std::string& k) {
    if (!keys_.back().insert(k).second) {
      duplicate_key_ = k;
      error_position_ = position_;
      return false;
    }
    key_ = k;
    return true;
  }
  bool end_object() {
    stack_.pop_back();
    keys_.pop_back();
    return true;
  }
  bool start_array(std::size_t) {
    if (too_deep()) return false;
    json* slot = place(json::array());
    stack_.push_back(slot);
    keys_.emplace_back();
    return true;
  }
  bool end_array() {
    stack_.pop_back();
    keys_.pop_back();
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::json::exception& e) {
    error_position_ = position;
    error_ = e.what();
    return false;
  }

  std::size_t error_position_ = 0;
  std::string error_;
  std::string duplicate_key_;
  bool too_deep_ = false;

 private:
  /// Instances and certificates need 3 levels; refuse deep nesting before it costs memory.
  static constexpr std::size_t kMaxDepth = 64;
  bool too_deep() {
    if (stack_.size() < kMaxDepth) return false;
    too_deep_ = true;
    error_position_ = position_;
    error_ = "arrays and objects nested deeper than " + std::to_string(kMaxDepth) + " levels";
    return true;
  }

  json* place(json value) {
    if (stack_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(std::move(value));
      return &top.back();
    }
    top[key_] = std::move(value);
    return &top[key_];
  }
  bool put(json value) {
    place(std::move(value));
    return true;
  }

  json& root_;
  const std::size_t& position_;
  std::vector<json*> stack_;
  std::vector<std::set<std::string>> keys_;
  std::string key_;
};

}  // namespace

JsonParse parse_json_exact(std::string_view text) {
  JsonParse out;
  std::size_t position = 0;
  ExactDomSax sax(out.value, position);
  const logic::CountingIterator first{text.data(), text.data(), &position};
  const logic::CountingIterator last{text.data() + text.size(), text.data(), nullptr};
  bool ok = false;
  try {
    ok = nlohmann::json::sax_parse(first, last, &sax);
  } catch (const std::exception& e) {
    sax.error_ = e.what();
  }
  if (ok) return out;
  std::size_t pos = sax.error_position_;
  if (!sax.duplicate_key_.empty()) {
    out.error = "duplicate key \"" + sax.duplicate_key_ + "\"";
  } else if (sax.too_deep_) {
    out.error = sax.error_;
    out.too_deep = true;
  } else {
    out.error = sax.error_.empty() ? std::string("malformed JSON") : sax.error_;
    // nlohmann's text repeats the position ("[json.exception.parse_error.101] parse error at line 3,
    // column 1: ..."); the diagnostic has its own.
    if (const auto colon = out.error.find(": "); out.error.rfind("[json.exception", 0) == 0 && colon != std::string::npos)
      out.error = out.error.substr(colon + 2);
  }
  // The error is at the last character read; at the end of the input, just after it.
  const std::size_t upto = pos >= text.size() ? text.size() : (pos == 0 ? 0 : pos - 1);
  std::uint32_t line = 1, col = 1;
  for (std::size_t i = 0; i < upto; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  out.line = line;
  out.column = col;
  out.ok = false;
  return out;
}

std::optional<ExactValue> exact_number(const nlohmann::json& j, const std::string& where, std::string& error) {
  ExactValue v;
  if (j.is_number_integer()) {
    v.text = j.dump();
    v.value = std::strtod(v.text.c_str(), nullptr);
  } else if (j.is_string()) {
    std::string s = j.get<std::string>();
    if (s.rfind(kNumberMark, 0) == 0) s.erase(0, std::char_traits<char>::length(kNumberMark));
    const auto q = parse_q(s);
    if (!q) {
      error = where + ": '" + s + "' is not a number (decimal or \"p/q\")";
      return std::nullopt;
    }
    v.text = s;
    v.value = s.find('/') == std::string::npos ? std::strtod(s.c_str(), nullptr) : to_double(*q);
  } else {
    error = where + ": expected a number, got " + std::string(j.type_name());
    return std::nullopt;
  }
  if (!std::isfinite(v.value)) {
    error = where + ": '" + v.text + "' is out of the double range";
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> plain_string(const nlohmann::json& j, const std::string& where, std::string& error) {
  if (!j.is_string() || j.get<std::string>().rfind(kNumberMark, 0) == 0) {
    error = where + ": expected a string";
    return std::nullopt;
  }
  return j.get<std::string>();
}

std::optional<std::uint64_t> count(const nlohmann::json& j, const std::string& where, std::string& error) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(j.get<std::int64_t>());
  error = where + ": expected a non-negative integer";
  return std::nullopt;
}

std::string exact_json_dump(const nlohmann::json& j, int indent) { return unmark_numbers(j.dump(indent)); }

std::string unmark_numbers(const std::string& text) {
  // Marked strings "\u0001…" become raw JSON numbers again. Copied into a new string in one pass
  // (replacing in place was quadratic: minutes for a 10,000 × 50 instance).
  const std::string mark = "\"\\u0001";
  std::string out;
  out.reserve(text.size());
  std::size_t from = 0, pos = 0;
  while ((pos = text.find(mark, from)) != std::string::npos) {
    const std::size_t end = text.find('"', pos + mark.size());
    out.append(text, from, pos - from);
    out.append(text, pos + mark.size(), end - pos - mark.size());
    from = end + 1;
  }
  out.append(text, from, std::string::npos);
  return out;
}

}  // namespace detail

namespace {

using nlohmann::json;

logic::Diagnostic error_at(const std::string& file, std::string message, std::uint32_t line = 0,
                           std::uint32_t column = 0, std::string source_line = {}) {
  logic::Diagnostic d;
  d.where = {file, line, column};
  d.message = std::move(message);
  d.source_line = std::move(source_line);
  return d;
}

}  // namespace

std::optional<Provenance> detail::read_provenance(const json& j, const std::string& where, std::string& error) {
  if (j.is_null()) return Provenance{};
  if (!j.is_object()) {
    error = where + ": expected an object or null";
    return std::nullopt;
  }
  const auto kind_it = j.find("kind");
  if (kind_it == j.end()) {
    error = where + ": missing \"kind\"";
    return std::nullopt;
  }
  auto kind = detail::plain_string(*kind_it, where + ".kind", error);
  if (!kind) return std::nullopt;
  if (*kind == "static") {
    StaticProvenance s;
    for (const auto& [key, value] : j.items()) {
      if (key == "kind") continue;
      std::string* field = key == "certificate" ? &s.certificate
                           : key == "sha256"    ? &s.sha256
                           : key == "robot"     ? &s.robot
                           : key == "task"      ? &s.task
                           : key == "initial"   ? &s.initial
                                                : nullptr;
      if (field == nullptr) {
        error = where + ": unknown key \"" + key + "\"";
        return std::nullopt;
      }
      auto str = detail::plain_string(value, where + "." + key, error);
      if (!str) return std::nullopt;
      *field = *str;
    }
    return Provenance{s};
  }
  if (*kind == "adaptive") {
    AdaptiveProvenance a;
    bool have_n = false, have_s = false, have_m = false;
    for (const auto& [key, value] : j.items()) {
      if (key == "kind") continue;
      if (key == "n" || key == "n_success") {
        auto c = detail::count(value, where + "." + key, error);
        if (!c) return std::nullopt;
        (key == "n" ? a.n : a.n_success) = *c;
        (key == "n" ? have_n : have_s) = true;
      } else if (key == "method") {
        auto m = detail::plain_string(value, where + ".method", error);
        if (!m) return std::nullopt;
        const std::optional<ConfidenceMethod> method = parse_confidence_method(*m);
        if (!method) {
          error = where +
                  ".method: expected \"wilson\", \"clopper-pearson\" or \"anytime-clopper-pearson\"";
          return std::nullopt;
        }
        a.method = *method;
        have_m = true;
      } else if (key == "z" || key == "alpha") {
        auto v = detail::exact_number(value, where + "." + key, error);
        if (!v) return std::nullopt;
        (key == "z" ? a.z : a.alpha) = v->text;
      } else {
        error = where + ": unknown key \"" + key + "\"";
        return std::nullopt;
      }
    }
    if (!have_n || !have_s || !have_m) {
      error = where + ": adaptive provenance needs \"n\", \"n_success\" and \"method\"";
      return std::nullopt;
    }
    if ((a.method == ConfidenceMethod::Wilson && a.z.empty()) ||
        (a.method != ConfidenceMethod::Wilson && a.alpha.empty())) {
      error = where + ": wilson needs \"z\", (anytime-)clopper-pearson needs \"alpha\"";
      return std::nullopt;
    }
    return Provenance{a};
  }
  error = where + ".kind: expected \"static\" or \"adaptive\"";
  return std::nullopt;
}

namespace {

// Reads the problem body; returns an error message or nullopt.
std::optional<std::string> read_body(const json& root, AllocationProblem& p) {
  std::string error;
  if (!root.is_object()) return std::string("expected a JSON object at the top level");
  static const std::set<std::string> known = {"name", "tasks", "robots", "value", "lower_bound", "provenance"};
  for (const auto& [key, value] : root.items()) {
    (void)value;
    if (!known.count(key)) return "unknown key \"" + key + "\" (expected name, tasks, robots, value, lower_bound, provenance)";
  }
  for (const char* key : {"tasks", "robots", "value", "lower_bound"})
    if (!root.contains(key)) return std::string("missing key \"") + key + "\"";
  if (root.contains("name")) {
    auto name = detail::plain_string(root["name"], "name", error);
    if (!name) return error;
    p.name = *name;
  }
  const json& tasks = root["tasks"];
  if (!tasks.is_array()) return std::string("tasks: expected an array");
  if (tasks.empty()) return std::string("tasks: at least one task is required");
  if (tasks.size() > kMaxTasks) return "tasks: more than " + std::to_string(kMaxTasks) + " tasks";
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const auto where = "tasks[" + std::to_string(k) + "]";
    const json& t = tasks[k];
    if (!t.is_object()) return where + ": expected an object {\"name\", \"threshold\"}";
    for (const auto& [key, value] : t.items()) {
      (void)value;
      if (key != "name" && key != "threshold") return where + ": unknown key \"" + key + "\"";
    }
    if (!t.contains("name") || !t.contains("threshold")) return where + ": needs \"name\" and \"threshold\"";
    auto name = detail::plain_string(t["name"], where + ".name", error);
    if (!name) return error;
    auto threshold = detail::exact_number(t["threshold"], where + ".threshold", error);
    if (!threshold) return error;
    p.tasks.push_back(Task{*name, *threshold});
  }
  const json& robots = root["robots"];
  if (!robots.is_array()) return std::string("robots: expected an array of names");
  if (robots.empty()) return std::string("robots: at least one robot is required");
  if (robots.size() > kMaxRobots) return "robots: more than " + std::to_string(kMaxRobots) + " robots";
  for (std::size_t i = 0; i < robots.size(); ++i) {
    auto name = detail::plain_string(robots[i], "robots[" + std::to_string(i) + "]", error);
    if (!name) return error;
    p.robots.push_back(*name);
  }
  const std::size_t n = p.robots.size(), k = p.tasks.size();
  if (n * (k + 1) > kMaxEntries) return "value: N·(K+1) = " + std::to_string(n * (k + 1)) + " entries exceed the limit";
  const auto matrix = [&](const char* key, std::size_t cols, std::vector<ExactValue>& out) -> std::optional<std::string> {
    const json& m = root[key];
    const std::string name = key;
    if (!m.is_array()) return name + ": expected an array of " + std::to_string(n) + " rows";
    if (m.size() != n)
      return name + ": has " + std::to_string(m.size()) + " rows, expected one per robot (" + std::to_string(n) + ")";
    for (std::size_t i = 0; i < n; ++i) {
      const auto row_where = name + "[" + std::to_string(i) + "]";
      if (!m[i].is_array()) return row_where + ": expected an array";
      if (m[i].size() != cols)
        return row_where + ": has " + std::to_string(m[i].size()) + " entries, expected " + std::to_string(cols) +
               (name == "value" ? " (K+1: one per task plus the virtual task)" : " (K: one per task)");
      for (std::size_t j = 0; j < cols; ++j) {
        auto v = detail::exact_number(m[i][j], row_where + "[" + std::to_string(j) + "]", error);
        if (!v) return error;
        out.push_back(*v);
      }
    }
    return std::nullopt;
  };
  if (auto e = matrix("value", k + 1, p.value)) return e;
  if (auto e = matrix("lower_bound", k, p.lower_bound)) return e;
  if (root.contains("provenance")) {
    const json& m = root["provenance"];
    if (!m.is_array() || m.size() != n) return std::string("provenance: expected one row per robot");
    for (std::size_t i = 0; i < n; ++i) {
      if (!m[i].is_array() || m[i].size() != k) return "provenance[" + std::to_string(i) + "]: expected K entries";
      for (std::size_t j = 0; j < k; ++j) {
        auto prov = detail::read_provenance(m[i][j], "provenance[" + std::to_string(i) + "][" + std::to_string(j) + "]", error);
        if (!prov) return error;
        p.provenance.push_back(*prov);
      }
    }
  }
  return validate(p);
}

json number_json(const ExactValue& v) {
  // Plain decimals go out as raw JSON numbers (marked strings, unmarked by exact_json_dump).
  const bool plain = v.text.find('/') == std::string::npos;
  return plain ? json(std::string(detail::kNumberMark) + v.text) : json(v.text);
}

}  // namespace

InstanceReadResult read_instance(std::string_view text, const std::string& file_name) {
  InstanceReadResult result;
  auto parsed = detail::parse_json_exact(text);
  if (!parsed.ok) {
    result.diagnostics.push_back(error_at(file_name, detail::json_error_message(parsed), parsed.line,
                                          parsed.column, logic::line_of(text, parsed.line)));
    return result;
  }
  AllocationProblem p;
  if (auto e = read_body(parsed.value, p)) {
    result.diagnostics.push_back(error_at(file_name, *e));
    return result;
  }
  result.problem = std::move(p);
  return result;
}

std::string write_instance(const AllocationProblem& p) {
  json root;
  root["name"] = p.name;
  root["tasks"] = json::array();
  for (const auto& t : p.tasks) root["tasks"].push_back({{"name", t.name}, {"threshold", number_json(t.threshold)}});
  root["robots"] = p.robots;
  const std::size_t n = p.num_robots(), k = p.num_tasks();
  root["value"] = json::array();
  root["lower_bound"] = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    json vrow = json::array(), lrow = json::array();
    for (std::size_t j = 0; j <= k; ++j) vrow.push_back(number_json(p.value[i * (k + 1) + j]));
    for (std::size_t j = 0; j < k; ++j) lrow.push_back(number_json(p.lower_bound[i * k + j]));
    root["value"].push_back(vrow);
    root["lower_bound"].push_back(lrow);
  }
  if (!p.provenance.empty()) {
    root["provenance"] = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      json row = json::array();
      for (std::size_t j = 0; j < k; ++j) {
        row.push_back(detail::provenance_json(p.provenance[i * k + j]));
      }
      root["provenance"].push_back(row);
    }
  }
  return detail::exact_json_dump(root, 2) + "\n";
}

}  // namespace twtlkit::alloc

namespace twtlkit::alloc::detail {

nlohmann::json provenance_json(const Provenance& prov) {
  using nlohmann::json;
        if (const auto* s = std::get_if<StaticProvenance>(&prov)) {
          json o = {{"kind", "static"}};
          if (!s->certificate.empty()) o["certificate"] = s->certificate;
          if (!s->sha256.empty()) o["sha256"] = s->sha256;
          if (!s->robot.empty()) o["robot"] = s->robot;
          if (!s->task.empty()) o["task"] = s->task;
          if (!s->initial.empty()) o["initial"] = s->initial;
          return o;
        } else if (const auto* a = std::get_if<AdaptiveProvenance>(&prov)) {
          json o = {{"kind", "adaptive"}, {"n", a->n}, {"n_success", a->n_success}};
          o["method"] = confidence_method_name(a->method);
          if (a->method == ConfidenceMethod::Wilson)
            o["z"] = number_json(ExactValue{0, a->z});
          else
            o["alpha"] = number_json(ExactValue{0, a->alpha});
          return o;
        } else {
          return nullptr;
        }
}

}  // namespace twtlkit::alloc::detail
