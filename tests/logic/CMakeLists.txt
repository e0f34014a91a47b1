twtlkit_test(logic_tests
  SOURCES
    diagnostic_test.cpp
    monitor_test.cpp
    parse_test.cpp
    spec_files_test.cpp
    trace_test.cpp
  DEPS twtlkit::logic)
# The spec files under specs/ are checked by spec_files_test.cpp.
target_compile_definitions(logic_tests PRIVATE TWTLKIT_SPECS_DIR="${PROJECT_SOURCE_DIR}/specs")
