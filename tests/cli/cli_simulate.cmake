# twtlkit simulate on specs/paper-case1.yaml: --out files and --certificates every=K, audit of an
# episode certificate (every static bound checked against static-bounds.json, re-derived from the
# scenario), the exact --format json schema, the same "runs" for --threads 1 and 2, refusal to
# overwrite --out before any work, --force, stdin, and errors.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

set(case1 "${SPECS}/paper-case1.yaml")
set(D "${WORK}/run")
set(outputs "rates.csv;rewards.csv;shares.csv;summary.txt;fig4a_rates.svg;fig4b_adaptive_first_vs_all.svg;fig5a_rewards.svg")
set(certs "certificates/static-bounds.json;certificates/static-it00-ep00000.json;certificates/static-it00-ep00010.json;certificates/adaptive-it00-ep00000.json;certificates/adaptive-it00-ep00010.json")

twt(run simulate "${case1}" --episodes 20 --iterations 1 --out run --certificates every=10)
expect_rc(run 0)
expect_match(run out "Case 1: 20 episodes x 1 iterations, 8 robots, 4 tasks"
  "static lower bounds: reward per episode" "adaptive lower bounds: reward per episode" "phi4 +P_k=0\\.7 +rate [0-9][0-9.e-]* ±")
expect_files("${D}" "${outputs};${certs}")
file(STRINGS "${D}/rates.csv" rates_header LIMIT_COUNT 1)
if(NOT rates_header MATCHES "^task,threshold,bounds,rate_mean,rate_std")
  message(FATAL_ERROR "FAILED: rates.csv header is '${rates_header}'")
endif()
file(STRINGS "${D}/rewards.csv" rewards)
list(LENGTH rewards n_rewards)
if(NOT n_rewards EQUAL 21)  # header + one line per episode
  message(FATAL_ERROR "FAILED: rewards.csv has ${n_rewards} lines, expected 21")
endif()

twt(audit audit run/certificates/adaptive-it00-ep00010.json)
expect_rc(audit 0)
expect_match(audit out "allocation certificate: 8 robots, 4 tasks checked exactly"
  "static-bounds\\.json: its interval models were re-derived from the source" "[1-9][0-9]* static provenances"
  "\nVALID\n")
expect_no_match(audit out "INVALID")

# The chain of trust (issue 14): phi1's threshold edited from 0.9 to 0.5 is caught against the
# scenario at hand; with the scenario moved away the certificate is VALID-UNBOUND, and --source
# binds it again.
file(READ "${D}/certificates/adaptive-it00-ep00010.json" episode)
string(JSON edited SET "${episode}" tasks 0 threshold "\"0.5\"")
file(WRITE "${WORK}/edited-episode.json" "${edited}")
file(COPY "${D}/certificates/static-bounds.json" DESTINATION "${WORK}")
twt(episode_edited audit edited-episode.json)
expect_rc(episode_edited 1)
expect_match(episode_edited out "violation: tasks\\[0\\]\\.threshold 0\\.5 is 0\\.9[0-9]* in the scenario" "\nINVALID\n")
json_get(scenario_file episode_edited "${episode}" scenario file)
string(JSON unlinked SET "${episode}" scenario file "\"moved/paper-case1.yaml\"")
file(WRITE "${WORK}/unlinked-episode.json" "${unlinked}")
twt(episode_unbound audit unlinked-episode.json)
expect_rc(episode_unbound 0)
expect_match(episode_unbound out "unbound: thresholds of phi1, phi2, phi3, phi4" "\nVALID-UNBOUND\n")
twt(episode_source audit unlinked-episode.json --source "${case1}" --require-sources)
expect_rc(episode_source 0)
expect_match(episode_source out "\nVALID\n")

# Later in a run the adaptive bounds take over some robot x task pairs (2 of 32 at episode 250 with
# seed 1); audit re-derives each from its counts.
twt(adaptive simulate "${case1}" --episodes 251 --iterations 1 --bounds adaptive --out adaptive
  --certificates every=250)
expect_rc(adaptive 0)
expect_files("${WORK}/adaptive/certificates"
  "static-bounds.json;adaptive-it00-ep00000.json;adaptive-it00-ep00250.json")
twt(adaptive_audit audit adaptive/certificates/adaptive-it00-ep00250.json)
expect_rc(adaptive_audit 0)
expect_match(adaptive_audit out "[1-9][0-9]* adaptive and [1-9][0-9]* static provenances" "\nVALID\n")

# Beyond the paper: --confidence anytime (its entries name the method and audit at the spent
# level), and --adaptive-rule max (every entry cites the bound the max took, static or data).
twt(anytime simulate "${case1}" --episodes 251 --iterations 1 --bounds adaptive
  --confidence anytime --out anytime --certificates every=250)
expect_rc(anytime 0)
twt(anytime_audit audit anytime/certificates/adaptive-it00-ep00250.json)
expect_rc(anytime_audit 0)
expect_match(anytime_audit out "[1-9][0-9]* adaptive and [1-9][0-9]* static provenances" "\nVALID\n")
file(READ "${WORK}/anytime/certificates/adaptive-it00-ep00250.json" anytime_cert)
if(NOT anytime_cert MATCHES "\"method\": *\"anytime-clopper-pearson\"" OR
   anytime_cert MATCHES "\"method\": *\"(wilson|clopper-pearson)\"")
  message(FATAL_ERROR "FAILED: an anytime run's certificate does not name its method")
endif()
twt(max simulate "${case1}" --episodes 251 --iterations 1 --bounds adaptive --adaptive-rule max
  --out max --certificates every=250)
expect_rc(max 0)
twt(max_audit audit max/certificates/adaptive-it00-ep00250.json)
expect_rc(max_audit 0)
expect_match(max_audit out "\nVALID\n")
twt(bad_rule simulate "${case1}" --adaptive-rule sometimes)
expect_rc(bad_rule 2)

# The certificates cite static-bounds.json beside them: a copied directory still audits (run from
# another working directory), and without static-bounds.json the static bounds are unchecked: INVALID.
file(MAKE_DIRECTORY "${WORK}/elsewhere/sub")
file(COPY "${D}/certificates" DESTINATION "${WORK}/elsewhere/copy")
execute_process(COMMAND "${TWTLKIT}" audit ../copy/certificates/static-it00-ep00010.json
  WORKING_DIRECTORY "${WORK}/elsewhere/sub" TIMEOUT 60
  RESULT_VARIABLE copied_rc OUTPUT_VARIABLE copied_out ERROR_VARIABLE copied_err)
set(copied_cmd "(in elsewhere/sub) twtlkit audit ../copy/certificates/static-it00-ep00010.json")
expect_rc(copied 0)
expect_match(copied out "\nVALID\n")
file(REMOVE "${WORK}/elsewhere/copy/certificates/static-bounds.json")
twt(nostatic audit elsewhere/copy/certificates/static-it00-ep00010.json)
expect_rc(nostatic 1)
expect_match(nostatic out "cannot read bound certificate .*static-bounds\\.json" "\nINVALID")

# JSON: exactly the documented schema, for both runs (static, adaptive) and all 4 tasks.
twt(json1 simulate "${case1}" --episodes 30 --iterations 3 --seed 7 --threads 1 --format json
  --out t1 --certificates every=15)
expect_rc(json1 0)
json_parse(json1 "${json1_out}")
expect_json_keys(json1 "${json1_out}" EXACT "runs;allocation_seconds_mean;wall_seconds;failures;restarts;replans;messages_ignored")
string(JSON n_runs LENGTH "${json1_out}" runs)
if(NOT n_runs EQUAL 2)
  fail(json1 "expected 2 runs (static, adaptive), got ${n_runs}")
endif()
expect_json_eq(json1 "${json1_out}" static runs 0 bounds)
expect_json_eq(json1 "${json1_out}" adaptive runs 1 bounds)
# The thresholds of the scenario; CMake's JSON reader prints the nearest doubles with 17 digits.
set(thresholds "0\\.(9|90000000000000002)" "0\\.(9|90000000000000002)" "0\\.(7|69999999999999996)"
  "0\\.(7|69999999999999996)")
foreach(r 0 1)
  expect_json_keys(json1 "${json1_out}" EXACT "bounds;tasks;reward_per_episode_mean" runs ${r})
  string(JSON n_tasks LENGTH "${json1_out}" runs ${r} tasks)
  if(NOT n_tasks EQUAL 4)
    fail(json1 "run ${r} has ${n_tasks} tasks, expected 4")
  endif()
  foreach(k RANGE 3)
    expect_json_keys(json1 "${json1_out}" EXACT "name;threshold;rate_mean;rate_std" runs ${r} tasks ${k})
    math(EXPR k1 "${k} + 1")
    expect_json_eq(json1 "${json1_out}" phi${k1} runs ${r} tasks ${k} name)
    list(GET thresholds ${k} p)
    json_get(threshold json1 "${json1_out}" runs ${r} tasks ${k} threshold)
    if(NOT threshold MATCHES "^${p}$")
      fail(json1 "threshold ${threshold} of run ${r} task ${k} is not the scenario's")
    endif()
    json_get(rate json1 "${json1_out}" runs ${r} tasks ${k} rate_mean)
    if(NOT rate MATCHES "^(0(\\.[0-9]+)?|1(\\.0+)?|[0-9]\\.[0-9]+e-[0-9]+)$")
      fail(json1 "rate_mean ${rate} of run ${r} task ${k} is not in [0,1]")
    endif()
  endforeach()
endforeach()

twt(json2 simulate "${case1}" --episodes 30 --iterations 3 --seed 7 --threads 2 --format json
  --out t2 --certificates every=15)
expect_rc(json2 0)
json_get(runs1 json1 "${json1_out}" runs)
json_get(runs2 json2 "${json2_out}" runs)
if(NOT runs1 STREQUAL runs2)
  fail(json2 "--threads 2 gave other runs than --threads 1:\n${runs1}\nvs\n${runs2}")
endif()
# ... and the same files: CSVs byte for byte, certificates up to the solver's measured time.
foreach(f rates.csv rewards.csv shares.csv certificates/static-bounds.json)
  file(SHA256 "${WORK}/t1/${f}" h1)
  file(SHA256 "${WORK}/t2/${f}" h2)
  if(NOT h1 STREQUAL h2)
    message(FATAL_ERROR "FAILED: ${f} differs between --threads 1 and --threads 2")
  endif()
endforeach()
file(GLOB episode_certs RELATIVE "${WORK}/t1/certificates" "${WORK}/t1/certificates/*-it*-ep*.json")
list(LENGTH episode_certs n_certs)
if(NOT n_certs EQUAL 12)  # {static, adaptive} x 3 iterations x episodes {0, 15}
  message(FATAL_ERROR "FAILED: expected 12 episode certificates, got '${episode_certs}'")
endif()
foreach(f ${episode_certs})
  file(READ "${WORK}/t1/certificates/${f}" c1)
  file(READ "${WORK}/t2/certificates/${f}" c2)
  string(JSON c1 SET "${c1}" solver solve_seconds 0)
  string(JSON c2 SET "${c2}" solver solve_seconds 0)
  if(NOT c1 STREQUAL c2)
    message(FATAL_ERROR "FAILED: certificate ${f} differs between --threads 1 and --threads 2")
  endif()
endforeach()
# A different seed gives other episodes (else the comparison above would prove nothing).
twt(json3 simulate "${case1}" --episodes 30 --iterations 3 --seed 8 --threads 2 --format json)
expect_rc(json3 0)
json_get(runs3 json3 "${json3_out}" runs)
if(runs1 STREQUAL runs3)
  fail(json3 "seeds 7 and 8 gave the same runs")
endif()

# Existing outputs: refused before any work (exit 2, nothing on stdout, nothing else written).
foreach(existing summary.txt fig5a_rewards.svg certificates/static-bounds.json)
  string(MAKE_C_IDENTIFIER "${existing}" id)
  file(REMOVE_RECURSE "${WORK}/pre")
  file(WRITE "${WORK}/pre/${existing}" "keep")
  twt(${id} simulate "${case1}" --episodes 20 --iterations 1 --out pre --certificates every=10)
  expect_usage_error(${id})
  expect_match(${id} err "--force")
  expect_files("${WORK}/pre" "${existing}")
  expect_file_content("${WORK}/pre/${existing}" "keep")
endforeach()
twt(noforce simulate "${case1}" --episodes 20 --iterations 1 --out run --certificates every=10)
expect_usage_error(noforce)
twt(force simulate "${case1}" --episodes 20 --iterations 1 --out run --certificates every=10 --force --seed 3)
expect_rc(force 0)
expect_files("${D}" "${outputs};${certs}")
file(READ "${D}/summary.txt" summary)
if(NOT summary MATCHES "Case 1: 20 episodes x 1 iterations")
  message(FATAL_ERROR "FAILED: summary.txt after --force:\n${summary}")
endif()
# An existing empty directory is fine.
file(MAKE_DIRECTORY "${WORK}/empty")
twt(emptydir simulate "${case1}" --episodes 2 --iterations 1 --out empty)
expect_rc(emptydir 0)
expect_files("${WORK}/empty" "${outputs}")

twt(stdin INPUT "${case1}" simulate - --episodes 2 --iterations 1)
expect_rc(stdin 0)
expect_match(stdin out "Case 1: 2 episodes x 1 iterations")

# Errors.
twt(certs_no_out simulate "${case1}" --episodes 2 --iterations 1 --certificates every=2)
expect_usage_error(certs_no_out)
expect_match(certs_no_out err "--out")
twt(certs_bad simulate "${case1}" --episodes 2 --iterations 1 --out bad --certificates every=0)
expect_usage_error(certs_bad)
if(EXISTS "${WORK}/bad")
  message(FATAL_ERROR "FAILED: a rejected --certificates value still created the --out directory")
endif()
file(READ "${case1}" scenario)
string(REPLACE "    epsilon_estimate: 0.2\n" "    epsilon_estimate: abc\n" bad "${scenario}")
file(WRITE "${WORK}/bad.yaml" "${bad}")
twt(badscenario simulate bad.yaml --episodes 2 --iterations 1)
expect_rc(badscenario 1)
expect_match(badscenario err "bad\\.yaml:37:23: error: robot_types\\.drone_high\\.epsilon_estimate")
twt(missing simulate no-such.yaml)
expect_usage_error(missing)
