#pragma once
// The three groups of bindings of twtlkit._twtlkit (one translation unit each, to keep pybind11's
// compile cost apart): formulas, DFAs and the monitor; scenarios, interval models, robust
// reachability and static bounds; allocation and certificate audits.

#include <pybind11/pybind11.h>

namespace twtlkit::python {

void bind_logic(pybind11::module_& m);
void bind_verify(pybind11::module_& m);
void bind_alloc(pybind11::module_& m);

}  // namespace twtlkit::python
