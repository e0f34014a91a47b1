twtlkit_test(logic_tests
  SOURCES
    diagnostic_test.cpp
  DEPS twtlkit::logic)
