#include "convert.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace twtlkit::python {

namespace {
// The type object, owned by the module (a module-lifetime reference).
PyObject* spec_error_type = nullptr;

py::dict diagnostic_dict(const logic::Diagnostic& d) {
  py::dict out;
  out["file"] = d.where.file;
  out["line"] = d.where.line;
  out["column"] = d.where.column;
  out["message"] = d.message;
  out["expected"] = d.expected;
  return out;
}

[[noreturn]] void raise(const std::string& text, const logic::Diagnostic& first, py::list all) {
  py::object error = py::reinterpret_borrow<py::object>(spec_error_type)(text);
  error.attr("file") = first.where.file;
  error.attr("line") = first.where.line;
  error.attr("column") = first.where.column;
  error.attr("message") = first.message;
  error.attr("expected") = first.expected;
  error.attr("diagnostics") = std::move(all);
  PyErr_SetObject(spec_error_type, error.ptr());
  throw py::error_already_set();
}
}  // namespace

void define_spec_error(py::module_& module) {
  spec_error_type = PyErr_NewExceptionWithDoc(
      "twtlkit.SpecError",
      "A bad specification (formula, trace, scenario, model, instance or certificate): "
      "str(e) is the located diagnostic as the CLI prints it; e.file, e.line, e.column (1-based, 0 = "
      "unknown), e.message and e.expected describe the first error, e.diagnostics lists all.",
      PyExc_ValueError, nullptr);
  module.add_object("SpecError", py::reinterpret_borrow<py::object>(spec_error_type));
}

void raise_spec_error(const logic::Diagnostics& diagnostics) {
  py::list all;
  for (const auto& d : diagnostics) all.append(diagnostic_dict(d));
  const logic::Diagnostic* first = diagnostics.empty() ? nullptr : &diagnostics.front();
  for (const auto& d : diagnostics)
    if (d.severity == logic::Severity::Error) {
      first = &d;
      break;
    }
  if (first == nullptr) raise("invalid input", logic::Diagnostic{}, std::move(all));
  std::string text = logic::render(diagnostics);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  raise(text, *first, std::move(all));
}

void raise_spec_error(const std::string& file, const std::string& message) {
  logic::Diagnostic d;
  d.where.file = file;
  d.message = message;
  raise_spec_error(logic::Diagnostics{d});
}

py::object fraction(const std::string& exact_text) {
  static py::handle fraction_type = py::object(py::module_::import("fractions").attr("Fraction")).release();
  return py::reinterpret_borrow<py::object>(fraction_type)(exact_text);
}

py::object fraction(const verify::ExactNumber& value) { return fraction(value.text); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    PyErr_SetFromErrnoWithFilename(error == ENOENT ? PyExc_FileNotFoundError : PyExc_OSError, path.c_str());
    throw py::error_already_set();
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace twtlkit::python
