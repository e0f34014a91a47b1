# twtlkit check: every spec file of the repository (text and JSON), -e, stdin, and located errors.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

file(GLOB twtl_files "${SPECS}/*.twtl")
list(LENGTH twtl_files n_files)
if(n_files LESS 5)
  message(FATAL_ERROR "expected the 5 .twtl files of specs/, found ${n_files}")
endif()

# Text: each formula reported with its fields (README "Commands").
twt(all check ${twtl_files})
expect_rc(all 0)
expect_match(all out "phi1\\.twtl:4: \\[H\\^1 W2\\]\\^\\[0,15\\] \\* \\[H\\^1 P2\\]\\^\\[0,15\\] \\* \\[H\\^1 O\\]\\^\\[0,15\\]"
  "propositions: O P2 W2" "time_bound: 47" "dfa_states: 91" "dfa_minimal_states: 88" "relaxed_dfa_states: 7"
  "fig2\\.twtl:3: \\[H\\^1 P\\]\\^\\[1,2\\] \\* \\[H\\^0 D\\]\\^\\[0,2\\]")

# JSON: at least one entry per file, with the fields the text output shows.
twt(json check ${twtl_files} --format json)
expect_rc(json 0)
json_parse(json "${json_out}")
expect_json_keys(json "${json_out}" EXACT "errors;formulas;ok")
expect_json_eq(json "${json_out}" ON ok)
string(JSON n_errors LENGTH "${json_out}" errors)
string(JSON n_formulas LENGTH "${json_out}" formulas)
if(NOT n_errors EQUAL 0 OR n_formulas LESS n_files)
  fail(json "expected 0 errors and at least ${n_files} formulas, got ${n_errors} and ${n_formulas}")
endif()
math(EXPR last "${n_formulas} - 1")
foreach(i RANGE ${last})
  expect_json_keys(json "${json_out}" AT_LEAST
    "file;line;text;normalized;propositions;time_bound;dfa_states;dfa_minimal_states;relaxed_dfa_states;relaxed_dfa_minimal_states"
    formulas ${i})
  json_get(file json "${json_out}" formulas ${i} file)
  if(file MATCHES "phi1\\.twtl$")
    expect_json_eq(json "${json_out}" 47 formulas ${i} time_bound)
    expect_json_eq(json "${json_out}" 91 formulas ${i} dfa_states)
    expect_json_eq(json "${json_out}" 88 formulas ${i} dfa_minimal_states)
    expect_json_eq(json "${json_out}" 4 formulas ${i} line)
  endif()
endforeach()

# -e, and stdin ('-'), named <formula> and - in the output.
twt(expr check -e "[H^1 P]^[1,2] * [H^0 D]^[0,2]" -e "a | b")
expect_rc(expr 0)
expect_match(expr out "<formula>:1: \\[H\\^1 P\\]\\^\\[1,2\\]" "<formula>:1: a \\| b" "time_bound: 5")
twt(stdin INPUT "${SPECS}/fig2.twtl" check -)
expect_rc(stdin 0)
expect_match(stdin out "^-:3: \\[H\\^1 P\\]\\^\\[1,2\\] \\* \\[H\\^0 D\\]\\^\\[0,2\\]" "dfa_states: 7")
twt(nodfa check --no-dfa "${SPECS}/phi3.twtl")
expect_rc(nodfa 0)
expect_no_match(nodfa out "dfa_states")

# A syntax error: exit 1, file:line:col, the line and a caret under column 19.
file(WRITE "${WORK}/bad.twtl" "# a comment\n[H^1 a]^[0,3] * (b\n")
twt(syntax check bad.twtl)
expect_rc(syntax 1)
expect_match(syntax err "bad\\.twtl:2:19: error: unexpected end of formula"
  "\n    \\[H\\^1 a\\]\\^\\[0,3\\] \\* \\(b\n                      \\^")
twt(syntax_json check bad.twtl --format json)
expect_rc(syntax_json 1)
json_parse(syntax_json "${syntax_json_out}")
expect_json_eq(syntax_json "${syntax_json_out}" OFF ok)
expect_json_keys(syntax_json "${syntax_json_out}" AT_LEAST "file;line;column;message" errors 0)
expect_json_eq(syntax_json "${syntax_json_out}" 2 errors 0 line)
expect_json_eq(syntax_json "${syntax_json_out}" 19 errors 0 column)

# A semantic error (README example): the window can never be satisfied.
twt(window check -e "[H^1 a]^[0,0]")
expect_rc(window 1)
expect_match(window err "<formula>:1:9: error: window \\[0,0\\] is shorter than the time bound 1")

# One bad file among good ones: still exit 1, the good ones still reported.
twt(mixed check "${SPECS}/fig2.twtl" bad.twtl)
expect_rc(mixed 1)
expect_match(mixed out "fig2\\.twtl:3:")
expect_match(mixed err "bad\\.twtl:2:19:")

# Unreadable file: usage error.
twt(missing check no-such-file.twtl)
expect_usage_error(missing)
expect_match(missing err "no-such-file\\.twtl")
