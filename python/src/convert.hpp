#pragma once
// Conversions shared by the bindings: located diagnostics → twtlkit.SpecError, exact numbers →
// fractions.Fraction, file reading. Every function here runs with the GIL held.

#include <pybind11/pybind11.h>

#include <string>

#include "twtlkit/logic/diagnostic.hpp"
#include "twtlkit/verify/exact_number.hpp"

namespace twtlkit::python {

namespace py = pybind11;

/// Creates the exception type twtlkit.SpecError (a ValueError) in `module`; called once.
void define_spec_error(py::module_& module);

/// Raises twtlkit.SpecError for `diagnostics` (non-empty): str(e) is the rendered text
/// (file:line:col, caret), e.file / e.line / e.column / e.message / e.expected are the first
/// error's, e.diagnostics all of them as dicts.
[[noreturn]] void raise_spec_error(const logic::Diagnostics& diagnostics);

/// Raises twtlkit.SpecError for one message without a source position (line = column = 0).
[[noreturn]] void raise_spec_error(const std::string& file, const std::string& message);

/// fractions.Fraction of an exact number's canonical text "p/q".
[[nodiscard]] py::object fraction(const verify::ExactNumber& value);
[[nodiscard]] py::object fraction(const std::string& exact_text);

/// The bytes of a file; raises OSError (FileNotFoundError, …) naming it when it cannot be read.
[[nodiscard]] std::string read_file(const std::string& path);

}  // namespace twtlkit::python
