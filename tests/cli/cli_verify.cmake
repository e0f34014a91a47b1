# twtlkit verify on specs/tiny.idtmc.json: the README's values, checked by hand (min quantifier,
# nature puts the least mass on the goal): V1(s0) = 1/2; V1(s1) = 1/5;
# V2(s0) = 1/2 + 1/2 * 1/5 = 3/5; V2(s1) = 1/5 + 4/5 * 1/5 = 9/25; V3(s0) = 1/2 + 1/2 * 9/25 = 17/25.
# Also JSON, stdin, --cert (refusal before work, --force, audit), invalid and malformed models.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

set(tiny "${SPECS}/tiny.idtmc.json")
twt(text verify "${tiny}" --horizon 0,1,2,3 --exact)
expect_rc(text 0)
expect_match(text out "\n0 +0 +0\n" "\n1 +0\\.5 +1/2\n" "\n2 +0\\.59999+ +3/5\n" "\n3 +0\\.67999+ +17/25\n")

twt(json verify "${tiny}" -k 0,1,2,3 --exact --format json)
expect_rc(json 0)
json_parse(json "${json_out}")
expect_json_keys(json "${json_out}" EXACT "initial;quantifier;results")
expect_json_eq(json "${json_out}" s0 initial)
expect_json_eq(json "${json_out}" min quantifier)
set(exact "0;1/2;3/5;17/25")
# The sound lower bound is never above the exact value: 0.6 and 0.68 are not doubles, so the
# reported decimals start with 0.5999... and 0.6799...
set(lower "^0$;^0\\.5$;^0\\.5999;^0\\.6799")
foreach(k RANGE 3)
  expect_json_keys(json "${json_out}" EXACT "horizon;lower_bound;exact" results ${k})
  expect_json_eq(json "${json_out}" ${k} results ${k} horizon)
  list(GET exact ${k} e)
  expect_json_eq(json "${json_out}" ${e} results ${k} exact)
  list(GET lower ${k} re)
  json_get(lb json "${json_out}" results ${k} lower_bound)
  if(NOT lb MATCHES "${re}")
    fail(json "lower_bound at horizon ${k} is ${lb}, expected ${re}")
  endif()
endforeach()

# max quantifier: nature puts the most mass on the goal: V1 = 7/10, V2(s0) = 7/10 + 3/10 * 2/5.
twt(max verify "${tiny}" -k 2 -q max --exact --format json)
expect_rc(max 0)
expect_json_eq(max "${max_out}" 41/50 results 0 exact)

twt(stdin INPUT "${tiny}" verify - -k 2 --exact)
expect_rc(stdin 0)
expect_match(stdin out "model -:" "3/5")

# --cert: refused before any work when the file exists (exit 2, nothing printed, file kept).
file(WRITE "${WORK}/cert.json" "keep")
twt(noforce verify "${tiny}" -k 3 --cert cert.json)
expect_usage_error(noforce)
expect_match(noforce err "cert\\.json" "--force")
expect_file_content("${WORK}/cert.json" "keep")
twt(force verify "${tiny}" -k 3 --cert cert.json --force)
expect_rc(force 0)
twt(audit audit cert.json)
expect_rc(audit 0)
expect_match(audit out "VALID")
expect_no_match(audit out "INVALID")
twt(audit_json audit cert.json --format json)
expect_rc(audit_json 0)
json_parse(audit_json "${audit_json_out}")
expect_json_eq(audit_json "${audit_json_out}" ON valid)
expect_json_eq(audit_json "${audit_json_out}" bound-certificate kind)
expect_json_eq(audit_json "${audit_json_out}" ON model_rederived)

# A wrong interval row (lower above upper): invalid model, exit 1, located at the transition.
file(READ "${tiny}" model)
string(REPLACE "\"lower\": 0.3" "\"lower\": 0.6" bad "${model}")
file(WRITE "${WORK}/invalid.json" "${bad}")
twt(invalid verify invalid.json -k 1)
expect_rc(invalid 1)
expect_match(invalid err "invalid\\.json:8:5: error: state 's0': lower bound 3/5 exceeds upper bound 1/2")

# Malformed JSON: exit 2, located.
file(WRITE "${WORK}/malformed.json" "{\"model_type\": \"idtmc\",\n \"states\": [\n")
twt(malformed verify malformed.json -k 1)
expect_usage_error(malformed)
expect_match(malformed err "malformed\\.json:[0-9]+:[0-9]+: error: malformed JSON")
twt(missing verify no-such.json -k 1)
expect_usage_error(missing)
