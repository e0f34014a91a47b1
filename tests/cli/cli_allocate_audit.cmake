# twtlkit allocate on specs/case2-x1.instance.json (stochastic and deterministic), JSON schema of the
# header comment, stdin, --cert (refusal before work, --force) and `audit` of the certificate:
# VALID as written, VALID after re-serialization, INVALID (exit 1) after one allocation entry changed.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

set(inst "${SPECS}/case2-x1.instance.json")
set(alloc_keys "status;mode;objective;upper_bound;gap;allocation;task_probability;task_margin_lower;solve_seconds;message")

twt(json allocate "${inst}" --format json)
expect_rc(json 0)
json_parse(json "${json_out}")
expect_json_keys(json "${json_out}" AT_LEAST "${alloc_keys}")
json_get(status json "${json_out}" status)
if(NOT status MATCHES "^(optimal|feasible)$")
  fail(json "status '${status}' is not optimal/feasible")
endif()
expect_json_eq(json "${json_out}" stochastic mode)
# 8 robots x (4 tasks + own reward), rows summing to one (checked on the first row's length only;
# the exact sums are audit's job below).
string(JSON rows LENGTH "${json_out}" allocation)
string(JSON cols LENGTH "${json_out}" allocation 0)
string(JSON ntasks LENGTH "${json_out}" task_probability)
if(NOT rows EQUAL 8 OR NOT cols EQUAL 5 OR NOT ntasks EQUAL 4)
  fail(json "allocation is ${rows} x ${cols} with ${ntasks} tasks, expected 8 x 5 with 4")
endif()

twt(det allocate "${inst}" --mode deterministic --format json)
expect_rc(det 0)
expect_json_keys(det "${det_out}" AT_LEAST "${alloc_keys}")
expect_json_eq(det "${det_out}" deterministic mode)
expect_json_eq(det "${det_out}" optimal status)

twt(stdin INPUT "${inst}" allocate -)
expect_rc(stdin 0)
expect_match(stdin out "instance case2-x1: 8 robots, 4 tasks" "verified exactly")

# A proven-infeasible instance: exit 1, the failing tasks named.
twt(infeasible allocate "${SPECS}/case2-x1-nearly-infeasible.instance.json")
expect_rc(infeasible 1)
expect_match(infeasible out "status infeasible" "task phi1")

# --cert: refusal before solving (nothing printed, file kept), then --force.
file(WRITE "${WORK}/alloc.json" "keep")
twt(noforce allocate "${inst}" --cert alloc.json)
expect_usage_error(noforce)
expect_match(noforce err "alloc\\.json" "--force")
expect_file_content("${WORK}/alloc.json" "keep")
twt(force allocate "${inst}" --cert alloc.json --force)
expect_rc(force 0)

twt(audit audit alloc.json)
expect_rc(audit 0)
expect_match(audit out "allocation certificate: 8 robots, 4 tasks" "\nVALID")
twt(audit_json audit alloc.json --format json)
expect_rc(audit_json 0)
json_parse(audit_json "${audit_json_out}")
expect_json_keys(audit_json "${audit_json_out}" AT_LEAST "kind;valid;findings;tasks")
expect_json_eq(audit_json "${audit_json_out}" allocation-certificate kind)
expect_json_eq(audit_json "${audit_json_out}" ON valid)
twt(audit_stdin INPUT "${WORK}/alloc.json" audit -)
expect_rc(audit_stdin 0)
expect_match(audit_stdin out "\nVALID")

# Tampering. The control rewrites one entry with its own value (CMake re-serializes the whole
# file), so a failure of the tampered copy is due to the changed entry only.
file(READ "${WORK}/alloc.json" cert)
json_get(entry force "${cert}" allocation 1 4)
string(JSON same SET "${cert}" allocation 1 4 "\"${entry}\"")
file(WRITE "${WORK}/control.json" "${same}")
twt(control audit control.json)
expect_rc(control 0)
expect_match(control out "\nVALID")
# Robot 2's own-reward share, lowered by 10^-12: its row no longer sums to 1 (3c).
string(JSON tampered SET "${cert}" allocation 1 4 "\"0.999999999999\"")
if(NOT entry STREQUAL "1")
  message(FATAL_ERROR "expected robot 2 (a reward-only row) to have own share 1, got ${entry}")
endif()
file(WRITE "${WORK}/tampered.json" "${tampered}")
twt(tampered audit tampered.json)
expect_rc(tampered 1)
expect_match(tampered out "\nINVALID" "violation: \\(3c\\) row of robot drone2-1 sums to 0\\.999999999999, not exactly 1")
twt(tampered_json audit tampered.json --format json)
expect_rc(tampered_json 1)
expect_json_eq(tampered_json "${tampered_json_out}" OFF valid)
string(JSON nfind LENGTH "${tampered_json_out}" findings)
if(nfind LESS 1)
  fail(tampered_json "an invalid certificate must name at least one finding")
endif()

# Malformed JSON: exit 2 for both commands, located.
file(WRITE "${WORK}/malformed.json" "{\"name\": \"x\",\n \"tasks\": [\n")
twt(malformed allocate malformed.json)
expect_usage_error(malformed)
expect_match(malformed err "malformed\\.json:[0-9]+:[0-9]+: error: malformed JSON")
twt(audit_malformed audit malformed.json)
expect_usage_error(audit_malformed)
expect_match(audit_malformed err "malformed\\.json:[0-9]+:[0-9]+: error: malformed JSON")
twt(audit_missing audit no-such.json)
expect_usage_error(audit_missing)
twt(alloc_missing allocate no-such.json)
expect_usage_error(alloc_missing)

# Global mode (README example): proven optimal within the default gap.
twt(global allocate "${SPECS}/case2-x6.instance.json" --mode global --format json)
expect_rc(global 0)
expect_json_eq(global "${global_out}" global mode)
expect_json_eq(global "${global_out}" optimal status)

# Adaptive provenances (specs/tiny-adaptive.instance.json): audit re-derives the Wilson bound from
# n and n_S. For n = 200, n_S = 180, z = 2.58 (eq. 9): (0.9 + z^2/400 - z sqrt(0.09/200 + z^2/160000))
# / (1 + z^2/200) = 0.831754..., so a certified lower bound of 0.8317 passes and 0.8318 does not.
twt(adaptive allocate "${SPECS}/tiny-adaptive.instance.json" --cert adaptive.json)
expect_rc(adaptive 0)
twt(adaptive_audit audit adaptive.json)
expect_rc(adaptive_audit 0)
expect_match(adaptive_audit out "4 adaptive and 0 static provenances" "\nVALID")
file(READ "${WORK}/adaptive.json" cert)
expect_json_eq(adaptive "${cert}" 180 provenance 0 0 n_success)
string(JSON below SET "${cert}" lower_bound 0 0 "\"0.8317\"")
file(WRITE "${WORK}/below.json" "${below}")
twt(below audit below.json)
expect_rc(below 0)
expect_match(below out "\nVALID")
string(JSON above SET "${cert}" lower_bound 0 0 "\"0.8318\"")
file(WRITE "${WORK}/above.json" "${above}")
twt(above audit above.json)
expect_rc(above 1)
expect_match(above out "violation: provenance\\[0\\]\\[0\\]: lower bound 0\\.8318 exceeds the Wilson \\(z = 2\\.58\\) lower bound for n = 200, n_S = 180"
  "\nINVALID")
