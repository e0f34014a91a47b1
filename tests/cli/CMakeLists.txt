# End-to-end tests of the twtlkit executable: every test is a CMake script (tests/cli/<name>.cmake,
# run with `cmake -P`) that runs twtlkit on the repository's specs/ and checks exit codes, the key
# lines of the output and the JSON output's schema. Scratch files go to work-<name> in the build tree.
set(twtlkit_cli_tests
  cli_usage cli_check cli_monitor cli_dfa cli_verify cli_bound cli_export cli_allocate_audit
  cli_simulate cli_demo cli_errors cli_interop cli_precision cli_progress)
foreach(name ${twtlkit_cli_tests})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND}
      -DTWTLKIT=$<TARGET_FILE:twtlkit>
      -DSRC=${PROJECT_SOURCE_DIR}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work-${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli TIMEOUT 120)
endforeach()

# cli_demo runs the whole default demo (about 20 s) only when asked: TWTLKIT_CLI_DEMO_FULL=1 ctest -R cli_demo
# cli_simulate runs several short simulations and audits five Case 1 episode certificates (each
# audits the 3.3 MB static-bounds.json exactly): about 12 s of CPU, far more wall time on a loaded
# machine.
set_tests_properties(cli_simulate PROPERTIES TIMEOUT 300)
