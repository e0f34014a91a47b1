# twtlkit monitor: the README example (text and JSON), stdin traces, a spec file, malformed traces
# (exit 2, located in the trace) and bad specifications (exit 1).
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

set(fig2 "[H^1 P]^[1,2] * [H^0 D]^[0,2]")
file(WRITE "${WORK}/sat.trace" "P\nP\nP\nD\n")

twt(readme INPUT "${WORK}/sat.trace" monitor -e "${fig2}" --trace -)
expect_rc(readme 0)
expect_match(readme out "satisfied at step 3" "relaxation: tau = 0"
  "\\[H\\^1 P\\]\\^\\[1,2\\]: lateness 0" "\\[H\\^0 D\\]\\^\\[0,2\\]: lateness -2")

twt(json monitor -e "${fig2}" --trace sat.trace --format json)
expect_rc(json 0)
json_parse(json "${json_out}")
string(JSON type TYPE "${json_out}")
if(NOT type STREQUAL "ARRAY")
  fail(json "expected a JSON array (one entry per formula), got ${type}")
endif()
expect_json_keys(json "${json_out}" AT_LEAST "formula;verdict;decided_at;steps;relaxation;propositions" 0)
expect_json_eq(json "${json_out}" satisfied 0 verdict)
expect_json_eq(json "${json_out}" 3 0 decided_at)
expect_json_eq(json "${json_out}" 4 0 steps)
expect_json_eq(json "${json_out}" 0 0 relaxation max)
expect_json_eq(json "${json_out}" -2 0 relaxation per_window 1 lateness)

# Violated: P must hold two steps within [1,2]; here it never holds. Undecided: the trace ends early.
file(WRITE "${WORK}/viol.trace" "\n\n\n\n\n\n")
twt(viol monitor -e "${fig2}" --trace viol.trace --format json)
expect_rc(viol 0)
expect_json_eq(viol "${viol_out}" violated 0 verdict)
file(WRITE "${WORK}/short.trace" "# only one step\nP\n")
twt(undecided monitor -e "${fig2}" --trace short.trace --format json)
expect_rc(undecided 0)
expect_json_eq(undecided "${undecided_out}" undecided 0 verdict)

# Late but relaxed: D at step 6 instead of at most 2 steps after P's window -> tau = 1 (README).
file(WRITE "${WORK}/late.trace" "\nP\nP\n\n\n\nD\n")
twt(late monitor -e "${fig2}" --trace late.trace --format json)
expect_rc(late 0)
expect_json_eq(late "${late_out}" violated 0 verdict)
expect_json_eq(late "${late_out}" 1 0 relaxation max)

# A spec file (the same formula, from specs/fig2.twtl).
twt(file monitor "${SPECS}/fig2.twtl" --trace sat.trace)
expect_rc(file 0)
expect_match(file out "fig2\\.twtl:3:" "satisfied at step 3")

# Malformed trace: an unknown proposition, located in the trace file (exit 2).
file(WRITE "${WORK}/bad.trace" "P\nP x\n")
twt(badtrace monitor -e "${fig2}" --trace bad.trace)
expect_usage_error(badtrace)
expect_match(badtrace err "bad\\.trace:2:3: error: unknown proposition 'x'")
twt(notrace monitor -e "${fig2}" --trace no-such.trace)
expect_usage_error(notrace)

# Bad specification: exit 1, located.
twt(badspec monitor -e "[H^1 P]^[1,2] * " --trace sat.trace)
expect_rc(badspec 1)
expect_match(badspec err "<formula>:1:[0-9]+: error:")

# A file of several formulas over the same propositions: each is monitored, in file order.
file(WRITE "${WORK}/two.twtl" "[H^1 P]^[1,2] * [H^0 D]^[0,2]\n# second\n[H^0 D]^[0,1] * [H^1 P]^[0,3]\n")
twt(two monitor two.twtl --trace sat.trace --format json)
expect_rc(two 0)
string(JSON n LENGTH "${two_out}")
if(NOT n EQUAL 2)
  fail(two "expected 2 results, got ${n}")
endif()
expect_json_eq(two "${two_out}" 1 0 line)
expect_json_eq(two "${two_out}" satisfied 0 verdict)
expect_json_eq(two "${two_out}" 3 1 line)
# D never holds in steps 0..1 of the trace P P P D.
expect_json_eq(two "${two_out}" violated 1 verdict)

# One trace for all formulas of a file: it may name any proposition some formula uses, and each
# formula is judged on its own (H^0 D is violated at step 0 by a trace starting with P).
file(WRITE "${WORK}/mixed.twtl" "[H^1 P]^[1,2]\nH^0 D\n")
file(WRITE "${WORK}/mixed.trace" "P\nP\nP\nD\n")
twt(mixed monitor mixed.twtl --trace mixed.trace --format json)
expect_rc(mixed 0)
expect_json_eq(mixed "${mixed_out}" satisfied 0 verdict)
expect_json_eq(mixed "${mixed_out}" violated 1 verdict)
expect_json_eq(mixed "${mixed_out}" 0 1 decided_at)
# A name no formula uses is still an error, located in the trace.
file(WRITE "${WORK}/typo.trace" "P\nQ\n")
twt(typo monitor mixed.twtl --trace typo.trace)
expect_rc(typo 2)
expect_match(typo err "typo.trace:2:1")

# Standard input named twice is a usage error, not a silently empty second read.
twt(twice INPUT "${SPECS}/fig2.twtl" monitor - --trace -)
expect_rc(twice 2)
expect_match(twice err "only once")
