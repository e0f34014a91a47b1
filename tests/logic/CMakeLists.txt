twtlkit_test(logic_tests
  SOURCES
    diagnostic_test.cpp
    monitor_test.cpp
    parse_test.cpp
    trace_test.cpp
  DEPS twtlkit::logic)
