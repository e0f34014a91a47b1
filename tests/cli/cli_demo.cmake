# twtlkit demo. The default run takes about 20 s on this machine, too long for the CLI suite's budget,
# so by default only what is checked before the work starts is tested: an existing output file in
# --out is refused at once (exit 2, nothing printed on stdout, nothing written), options are parsed.
# With TWTLKIT_CLI_DEMO_FULL=1 in the environment (TWTLKIT_CLI_DEMO_FULL=1 ctest -R cli_demo) the whole
# default demo is run and its outputs checked.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_lib.cmake)

foreach(existing rates.csv summary.txt fig5b_allocation_time.svg case2_allocation_time.csv)
  string(MAKE_C_IDENTIFIER "${existing}" id)
  file(REMOVE_RECURSE "${WORK}/pre")
  file(WRITE "${WORK}/pre/${existing}" "keep")
  twt(${id} demo --out pre)
  expect_rc(${id} 2)
  expect_no_match(${id} out "task +threshold" "wrote CSV")
  expect_match(${id} err "pre/${existing} exists; pass --force")
  expect_files("${WORK}/pre" "${existing}")
  expect_file_content("${WORK}/pre/${existing}" "keep")
endforeach()
twt(badthreads demo --threads 0)
expect_usage_error(badthreads)

if("$ENV{TWTLKIT_CLI_DEMO_FULL}" STREQUAL "1")
  twt(full demo --out demo)
  expect_rc(full 0)
  expect_match(full out "task +threshold +static rate +adaptive rate" "\nphi1 +0\\.90 " "\nphi4 +0\\.70 "
    "reward/ep" "wrote CSV, SVG figures and summary.txt to demo")
  expect_files("${WORK}/demo"
    "rates.csv;rewards.csv;shares.csv;summary.txt;case2_allocation_time.csv;fig4a_rates.svg;fig4b_adaptive_first_vs_all.svg;fig5a_rewards.svg;fig5b_allocation_time.svg")
  file(STRINGS "${WORK}/demo/case2_allocation_time.csv" case2)
  list(LENGTH case2 n)
  if(NOT n EQUAL 7)  # header + robots x1..x6
    message(FATAL_ERROR "FAILED: case2_allocation_time.csv has ${n} lines, expected 7")
  endif()
  # Without --out a second run would pick twtlkit-demo-2; with the same --out it refuses.
  twt(again demo --out demo)
  expect_rc(again 2)
endif()
