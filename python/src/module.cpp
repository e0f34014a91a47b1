// twtlkit._twtlkit: the Python extension module (pybind11). What the CLI does, as values: every
// function calls the module libraries (logic → automata → mdp → verify → alloc) and converts the
// result; nothing is re-implemented here. Long calls release the GIL around the C++ work, which
// touches no Python object (inputs are converted before, results after; a progress callback
// re-acquires the GIL for its own call). The pure-Python layer twtlkit/__init__.py re-exports this
// module and adds the NumPy conversions.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "convert.hpp"

PYBIND11_MODULE(_twtlkit, m) {
  m.doc() = "twtlkit: TWTL specifications, certified lower bounds on interval models, certified "
            "multi-robot task allocation (C++ core, bound with pybind11).";
  twtlkit::python::define_spec_error(m);
  twtlkit::python::bind_logic(m);
  twtlkit::python::bind_verify(m);
  twtlkit::python::bind_alloc(m);
}
