# libFuzzer harnesses, one per reader (fuzz/README.md).
# - TWTLKIT_BUILD_FUZZERS=ON (clang only; scripts/fuzz.sh configures build-fuzz/): NAME_fuzzer,
#   linked with libFuzzer.
# - TWTLKIT_BUILD_TESTS=ON without fuzzers (every ordinary build, GCC or clang, build-asan/ too):
#   NAME_replay, the same harness under replay_main.cpp, and the ctest test fuzz_replay_NAME that
#   runs it once over fuzz/regressions/NAME/ and fuzz/corpus/NAME/ — so every input that once
#   failed is a regression test, and the harnesses' properties are checked on the seeds in CI.
function(twtlkit_fuzzer name)
  cmake_parse_arguments(F "" "" "DEPS;INCLUDES" ${ARGN})
  if(TWTLKIT_BUILD_FUZZERS)
    set(target ${name}_fuzzer)
    add_executable(${target} ${name}_fuzzer.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  elseif(TWTLKIT_BUILD_TESTS)
    set(target ${name}_replay)
    add_executable(${target} ${name}_fuzzer.cpp replay_main.cpp)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(PREPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND ${target} ${inputs})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  else()
    return()
  endif()
  target_link_libraries(${target} PRIVATE ${F_DEPS} twtlkit_warnings)
  target_include_directories(${target} PRIVATE ${F_INCLUDES})
  target_compile_features(${target} PRIVATE cxx_std_20)
endfunction()

twtlkit_fuzzer(formula DEPS twtlkit::logic twtlkit::automata)
twtlkit_fuzzer(trace DEPS twtlkit::logic)
twtlkit_fuzzer(scenario DEPS twtlkit::mdp)
twtlkit_fuzzer(model DEPS twtlkit::verify)
twtlkit_fuzzer(instance DEPS twtlkit::alloc)
twtlkit_fuzzer(bound_certificate DEPS twtlkit::verify)
twtlkit_fuzzer(allocation_certificate DEPS twtlkit::alloc)
# The fleet's wire messages: the type support and codec are internal to fleet/dds (its src/).
twtlkit_fuzzer(fleet_message DEPS twtlkit::fleet_dds twtlkit::fleet_msgs
               INCLUDES ${PROJECT_SOURCE_DIR}/fleet/dds/src)
if(TWTLKIT_BUILD_TESTS AND NOT TWTLKIT_BUILD_FUZZERS)
  # Regenerates fuzz/corpus/fleet_message/ (see the file); not a test.
  add_executable(fleet_message_seeds fleet_message_seeds.cpp)
  target_link_libraries(fleet_message_seeds PRIVATE twtlkit::fleet_dds twtlkit::fleet_msgs twtlkit_warnings)
  target_include_directories(fleet_message_seeds PRIVATE ${PROJECT_SOURCE_DIR}/fleet/dds/src)
endif()
