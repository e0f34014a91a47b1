# Helpers for the CLI tests: each test is a CMake script run with `cmake -P` (cmake is the one tool
# every build machine has; its string(JSON) is a real JSON parser, so no python3 or jq is needed).
# Variables given by tests/cli/CMakeLists.txt: TWTLKIT (the executable), SRC (the source tree),
# WORK (this test's scratch directory, emptied here so every run starts clean).
#
# Caveat of CMake lists: a '[' without its ']' in one argument makes CMake join the following
# arguments to it, so every argument passed to twt() must have balanced square brackets.
cmake_minimum_required(VERSION 3.19)  # string(JSON)

foreach(var TWTLKIT SRC WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cli test: -D${var}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(SPECS "${SRC}/specs")

# twt(ID [INPUT FILE] ARGS...): runs `twtlkit ARGS...` in WORK (stdin from FILE, else empty) and sets
# ID_rc, ID_out, ID_err and ID_cmd (for messages). A 60 s timeout turns a hang into a failure.
function(twt id)
  set(input /dev/null)
  set(args ${ARGN})
  list(LENGTH args n)
  if(n GREATER 1)
    list(GET args 0 first)
    if(first STREQUAL "INPUT")
      list(GET args 1 input)
      list(REMOVE_AT args 0 1)
    endif()
  endif()
  execute_process(COMMAND "${TWTLKIT}" ${args}
    WORKING_DIRECTORY "${WORK}" INPUT_FILE "${input}" TIMEOUT 60
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  list(JOIN args " " shown)
  set(${id}_rc "${rc}" PARENT_SCOPE)
  set(${id}_out "${out}" PARENT_SCOPE)
  set(${id}_err "${err}" PARENT_SCOPE)
  set(${id}_cmd "twtlkit ${shown} < ${input}" PARENT_SCOPE)
endfunction()

function(fail id what)
  string(SUBSTRING "${${id}_out}" 0 3000 out)
  string(SUBSTRING "${${id}_err}" 0 3000 err)
  message(FATAL_ERROR "FAILED [${id}] ${what}\n  command: ${${id}_cmd}\n  exit: ${${id}_rc}\n"
    "  stdout:\n${out}\n  stderr:\n${err}")
endfunction()

# expect_rc(ID CODE): the exit status is CODE.
function(expect_rc id code)
  if(NOT "${${id}_rc}" STREQUAL "${code}")
    fail(${id} "expected exit status ${code}")
  endif()
endfunction()

# expect_match(ID out|err REGEX...): the stream matches every regex.
function(expect_match id stream)
  foreach(re ${ARGN})
    if(NOT "${${id}_${stream}}" MATCHES "${re}")
      fail(${id} "std${stream} does not match '${re}'")
    endif()
  endforeach()
endfunction()

# expect_no_match(ID out|err REGEX...): the stream matches none of the regexes.
function(expect_no_match id stream)
  foreach(re ${ARGN})
    if("${${id}_${stream}}" MATCHES "${re}")
      fail(${id} "std${stream} matches '${re}' but should not")
    endif()
  endforeach()
endfunction()

# expect_empty(ID out|err)
function(expect_empty id stream)
  if(NOT "${${id}_${stream}}" STREQUAL "")
    fail(${id} "std${stream} should be empty")
  endif()
endfunction()

# expect_usage_error(ID): exit 2, a message on stderr, nothing on stdout.
function(expect_usage_error id)
  expect_rc(${id} 2)
  expect_empty(${id} out)
  expect_match(${id} err "[A-Za-z]")
endfunction()

# expect_help(ID OPTION...): exit 0, usage text on stdout naming every OPTION.
function(expect_help id)
  expect_rc(${id} 0)
  expect_match(${id} out "Usage:" ${ARGN})
endfunction()

# json_parse(ID TEXT): TEXT must be valid JSON (fails the test with the parser's message otherwise).
function(json_parse id text)
  string(JSON type ERROR_VARIABLE error TYPE "${text}")
  if(error)
    fail(${id} "output is not valid JSON: ${error}")
  endif()
endfunction()

# json_keys(OUT TEXT PATH...): OUT = sorted member names of the object at PATH in TEXT.
function(json_keys out text)
  string(JSON type TYPE "${text}" ${ARGN})
  if(NOT type STREQUAL "OBJECT")
    message(FATAL_ERROR "json_keys: '${ARGN}' is ${type}, not an object")
  endif()
  string(JSON n LENGTH "${text}" ${ARGN})
  set(keys "")
  if(n GREATER 0)
    math(EXPR last "${n} - 1")
    foreach(i RANGE ${last})
      string(JSON k MEMBER "${text}" ${ARGN} ${i})
      list(APPEND keys "${k}")
    endforeach()
  endif()
  list(SORT keys)
  set(${out} "${keys}" PARENT_SCOPE)
endfunction()

# expect_json_keys(ID TEXT EXACT|AT_LEAST "k1;k2;..." PATH...): the object at PATH has exactly
# (or at least) these members.
function(expect_json_keys id text mode expected)
  json_keys(have "${text}" ${ARGN})
  set(want ${expected})
  list(SORT want)
  if(mode STREQUAL "EXACT")
    if(NOT have STREQUAL want)
      fail(${id} "JSON object at '${ARGN}' has members '${have}', expected exactly '${want}'")
    endif()
  else()
    foreach(k ${want})
      if(NOT k IN_LIST have)
        fail(${id} "JSON object at '${ARGN}' lacks member '${k}' (has '${have}')")
      endif()
    endforeach()
  endif()
endfunction()

# json_get(OUT ID TEXT PATH...): the value at PATH (fails the test when absent).
function(json_get out id text)
  string(JSON value ERROR_VARIABLE error GET "${text}" ${ARGN})
  if(error)
    fail(${id} "JSON: ${error}")
  endif()
  set(${out} "${value}" PARENT_SCOPE)
endfunction()

# expect_json_eq(ID TEXT VALUE PATH...): the value at PATH is VALUE (compared as text).
function(expect_json_eq id text value)
  json_get(have ${id} "${text}" ${ARGN})
  if(NOT have STREQUAL value)
    fail(${id} "JSON '${ARGN}' is '${have}', expected '${value}'")
  endif()
endfunction()

# expect_file_content(FILE CONTENT): FILE still holds exactly CONTENT (e.g. after a refused overwrite).
function(expect_file_content file content)
  file(READ "${file}" have)
  if(NOT have STREQUAL content)
    message(FATAL_ERROR "FAILED: ${file} was modified (expected '${content}')")
  endif()
endfunction()

# expect_files(DIR "a;b;...") : DIR holds exactly these files (relative paths, recursive).
function(expect_files dir expected)
  file(GLOB_RECURSE have RELATIVE "${dir}" "${dir}/*")
  list(SORT have)
  set(want ${expected})
  list(SORT want)
  if(NOT have STREQUAL want)
    message(FATAL_ERROR "FAILED: ${dir} holds '${have}', expected '${want}'")
  endif()
endfunction()
