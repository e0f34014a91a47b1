# Progress on long work (issue 13 §6): `verify`, `bound`, `allocate --mode global` and `audit` (of a
# bound and of an allocation certificate) draw a progress line on stderr when it is a terminal, and
# print nothing there otherwise (cli/progress.hpp). The terminal is a pseudo-terminal made by
# `script` (util-linux, in every Debian installation); its transcript holds what the terminal showed.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

find_program(SCRIPT script)
if(NOT SCRIPT)
  message(FATAL_ERROR "FAILED: the 'script' program (util-linux) is needed for a pseudo-terminal")
endif()

# on_tty(ID COMMAND...): runs `twtlkit COMMAND` with stdout to a file and stderr on a pseudo-terminal;
# ID_tty is what the terminal showed.
function(on_tty id)
  list(JOIN ARGN " " shown)
  execute_process(COMMAND "${SCRIPT}" -qec "\"${TWTLKIT}\" ${shown} > ${id}.stdout" /dev/null
    WORKING_DIRECTORY "${WORK}" TIMEOUT 60 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "FAILED: [${id}] twtlkit ${shown} on a terminal exited with ${rc}:\n${out}${err}")
  endif()
  set(${id}_tty "${out}" PARENT_SCOPE)
endfunction()

# (two entries: the π^ε and the robust-optimal bound of the one robot × task pair)
twt(cert bound "${SPECS}/paper-case1.yaml" --robot r1 --task phi1 --cert bound.cert.json)
expect_rc(cert 0)
twt(acert allocate "${SPECS}/case2-x1.instance.json" --cert alloc.cert.json)
expect_rc(acert 0)

foreach(case
    "verify|verify ${SPECS}/tiny.idtmc.json --horizon 50|verify: 50/50 steps \\(100%\\)"
    "bound|bound ${SPECS}/paper-case1.yaml --robot r1 r2|bound: 8/8 robot x task pairs \\(100%\\)"
    "global|allocate ${SPECS}/case2-x1.instance.json --mode global|allocate \\(global\\): [0-9]+ nodes, incumbent"
    "audit_bound|audit bound.cert.json|audit: 2/2 bound entries \\(100%\\)"
    "audit_alloc|audit alloc.cert.json|audit: [0-9]+/[0-9]+ steps \\(100%\\)")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 id)
  list(GET parts 1 command)
  list(GET parts 2 expected)
  separate_arguments(args UNIX_COMMAND "${command}")
  on_tty(${id} ${args})
  if(NOT ${id}_tty MATCHES "${expected}")
    message(FATAL_ERROR "FAILED: [${id}] twtlkit ${command}: no progress line '${expected}' on the terminal:\n${${id}_tty}")
  endif()
  # Not a terminal: stderr stays empty, stdout is the same report.
  twt(${id}_pipe ${args})
  expect_rc(${id}_pipe 0)
  expect_empty(${id}_pipe err)
endforeach()
