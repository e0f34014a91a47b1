# Full-precision output (issue 13 §5) of the commands that printed fixed decimals before: the
# `bound --from all` grid map, `allocate` (table and JSON) and `audit` (table and JSON), on inputs
# whose answers are below 1e-12. Every probability keeps 15 (table) or 17 (JSON) significant digits,
# in scientific notation where needed, rounded down (verify/probability_text.hpp); `verify`'s own
# outputs are checked on a 1e-15 model in cli_interop.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

# A 1 × 6 corridor, an aerial robot with ε_i = 0.999 (so each intended move has probability only
# ≥ 1/1000) and the task "be in B within 5 steps": from the far end the bound is about (1/1000)^5.
file(WRITE "${WORK}/corridor.yaml" "name: corridor
grid:
  - \"A  .  .  .  .  B\"
regions:
  A: {code: A}
  B: {code: B}
robot_types:
  slippery: {mobility: aerial, epsilon: 0.5, epsilon_estimate: 0.999}
robots:
  - {id: r1, type: slippery, start: A}
tasks:
  - {name: reach, formula: \"[H^0 B]^[0,5]\", threshold: 0}
")
twt(grid bound corridor.yaml --from all --policy pi-eps)
expect_rc(grid 0)
# The start cell's value is tiny: scientific notation, never a run of zeros.
if(grid_out MATCHES "0\\.000")
  fail(grid "a value printed with fixed decimals:\n${grid_out}")
endif()
string(REGEX MATCHALL "[0-9](\\.[0-9]+)?e-[0-9]+" tiny "${grid_out}")
if(NOT tiny)
  fail(grid "no value in scientific notation:\n${grid_out}")
endif()
foreach(v ${tiny})
  string(REGEX MATCH "e-([0-9]+)" _ "${v}")
  string(REGEX REPLACE "e.*" "" mantissa "${v}")
  string(REPLACE "." "" digits "${mantissa}")
  string(LENGTH "${digits}" n)
  # A short mantissa is an exact decimal (trailing zeros dropped); otherwise 15 digits.
  if(NOT n EQUAL 15 AND n GREATER 3)
    fail(grid "${v} has ${n} significant digits, expected 15")
  endif()
endforeach()
# The table's value of the start cell (0,0) is the grid map's first entry.
twt(table bound corridor.yaml --policy pi-eps)
expect_rc(table 0)
list(GET tiny 0 first)
string(REPLACE "." "\\." first_re "${first}")
expect_match(table out "\\(0,0\\) +${first_re} ")
string(REGEX MATCH "e-([0-9]+)" _ "${first}")
if(CMAKE_MATCH_1 LESS 12)
  fail(grid "the start cell's bound ${first} is not below 1e-12")
endif()

# Allocation: one robot whose lower bound for the task is 1e-13 (threshold 0), so the task's
# probability and exact margin are 1e-13.
file(WRITE "${WORK}/tiny.instance.json" "{\"name\": \"tiny\", \"tasks\": [{\"name\": \"t\", \"threshold\": 0}],
 \"robots\": [\"r1\"], \"value\": [[1, 0]], \"lower_bound\": [[\"1e-13\"]]}")
twt(ajson allocate tiny.instance.json --format json --cert tiny.cert.json)
expect_rc(ajson 0)
# check_tiny(ID TEXT): TEXT's task_probability and task_margin_lower (read from the raw text:
# CMake's JSON reader would re-format the numbers) are in scientific notation, with 17 significant
# digits or an exact short decimal, and never above the exact 1e-13 (rounded down).
function(check_tiny id text)
  foreach(key task_probability task_margin_lower)
    string(REGEX MATCH "\"${key}\": \\[[ \n]*([^] \n,]+)" _ "${text}")
    set(v "${CMAKE_MATCH_1}")
    if(NOT v MATCHES "^([0-9])(\\.([0-9]+))?e-1[34]$")
      fail(${id} "${key} = ${v} is not in scientific notation below 1e-12")
    endif()
    string(LENGTH "${CMAKE_MATCH_3}" n)
    if(NOT v STREQUAL "1e-13" AND NOT n EQUAL 16)
      fail(${id} "${key} = ${v} does not have 17 significant digits")
    endif()
    if(v MATCHES "e-13$" AND NOT v STREQUAL "1e-13")
      fail(${id} "${key} = ${v} is above the exact 1e-13")
    endif()
  endforeach()
endfunction()
check_tiny(ajson "${ajson_out}")
# The allocation certificate's display values follow the same rule.
file(READ "${WORK}/tiny.cert.json" cert_text)
check_tiny(acert "${cert_text}")
twt(atable allocate tiny.instance.json)
expect_rc(atable 0)
expect_match(atable out "task t: probability [0-9](\\.[0-9]+)?e-1[34] >= threshold 0 \\(exact margin >= [0-9](\\.[0-9]+)?e-1[34]\\)")

# The audit of the certificate: the margin is exactly 10⁻¹³.
twt(audit audit tiny.cert.json)
expect_rc(audit 0)
expect_match(audit out "ok +task t +threshold 0 +exact margin >= 1e-13\n" "\nVALID\n")
twt(ajs audit tiny.cert.json --format json)
expect_rc(ajs 0)
expect_match(ajs out "\"margin\": 1e-13," "\"margin_exact\": \"0.0000000000001\"")
# A bound certificate of the corridor: claims below 1e-12 are displayed with their digits.
twt(bcert bound corridor.yaml --policy pi-eps --cert corridor.cert.json)
expect_rc(bcert 0)
twt(baudit audit corridor.cert.json)
expect_rc(baudit 0)
expect_match(baudit out "claimed [0-9](\\.[0-9]+)?e-[0-9]+ <= exact min [0-9](\\.[0-9]+)?e-[0-9]+")

# `bound`'s gain column (robust-optimal minus π^ε, exact difference of the two printed doubles)
# keeps 15 digits too: on a 3 × 4 box with ε_i = 0.9999 both bounds and their gain are tiny
# (the gain about 1e-12 here), never a run of zeros.
file(WRITE "${WORK}/box.yaml" "name: box
grid:
  - \"A  .  .  .\"
  - \".  #  .  .\"
  - \".  .  .  B\"
regions:
  A: {code: A}
  B: {code: B}
robot_types:
  slippery: {mobility: ground, epsilon: 0.5, epsilon_estimate: 0.9999}
robots:
  - {id: r1, type: slippery, start: A}
tasks:
  - {name: reach, formula: \"[H^0 B]^[0,6]\", threshold: 0}
")
twt(gain bound box.yaml)
expect_rc(gain 0)
if(NOT gain_out MATCHES "\\(0,0\\) +[0-9.e-]+ +[0-9.e-]+ +\\+([0-9])\\.([0-9]+)e-([0-9]+) ")
  fail(gain "no gain in scientific notation:\n${gain_out}")
endif()
string(LENGTH "${CMAKE_MATCH_2}" n)
if(NOT n EQUAL 14 OR CMAKE_MATCH_3 LESS 10)
  fail(gain "the gain has ${n}+1 significant digits or is not below 1e-10:\n${gain_out}")
endif()
