# python/: the Python module `twtlkit` (pybind11), built into ${CMAKE_BINARY_DIR}/python — the
# folder a user puts on PYTHONPATH. The extension `twtlkit._twtlkit` binds the module libraries
# (nothing is re-implemented here); python/twtlkit/__init__.py adds the NumPy conversions and
# re-exports. Tests: python/tests (pytest), run by ctest with the label `python`.

# The Debian interpreter is the one python3-pybind11, python3-pytest and python3-numpy install
# into; prefer it over another python3 earlier on PATH (e.g. pyenv), unless one is named.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(twtlkit_python_dir ${CMAKE_BINARY_DIR}/python/twtlkit)
pybind11_add_module(twtlkit_python MODULE NO_EXTRAS  # no LTO: the libraries it links are not LTO objects
  src/module.cpp
  src/convert.cpp
  src/logic_bindings.cpp
  src/verify_bindings.cpp
  src/alloc_bindings.cpp
)
set(twtlkit_python_modules twtlkit_logic twtlkit_automata twtlkit_mdp twtlkit_verify twtlkit_alloc)
target_link_libraries(twtlkit_python PRIVATE ${twtlkit_python_modules} twtlkit_warnings)
# A shared object can link these static libraries only if they are position-independent code
# (the CLI, tests and fleet libraries keep their flags).
set_target_properties(${twtlkit_python_modules} PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(twtlkit_python PRIVATE cxx_std_20)
set_target_properties(twtlkit_python PROPERTIES OUTPUT_NAME _twtlkit
                                                LIBRARY_OUTPUT_DIRECTORY ${twtlkit_python_dir})

# The pure-Python layer, copied beside the extension at build time (so an edit is picked up).
set(twtlkit_python_sources twtlkit/__init__.py)
foreach(f ${twtlkit_python_sources})
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND twtlkit_python_outputs ${CMAKE_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(twtlkit_python_files ALL DEPENDS ${twtlkit_python_outputs})
add_dependencies(twtlkit_python twtlkit_python_files)

if(TWTLKIT_BUILD_TESTS)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;TWTLKIT_SPECS=${PROJECT_SOURCE_DIR}/specs;TWTLKIT_CLI=$<TARGET_FILE:twtlkit>")
endif()
