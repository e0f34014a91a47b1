# libFuzzer harnesses, one per reader (fuzz/README.md).
# - TWTLKIT_BUILD_FUZZERS=ON (clang only): NAME_fuzzer, linked with libFuzzer (scripts/fuzz.sh).
# - TWTLKIT_BUILD_TESTS=ON (every ordinary build, GCC or clang, and the CI's sanitizer build, which
#   has both options on): NAME_replay, the same harness under replay_main.cpp, and the ctest test
#   fuzz_replay_NAME that runs it once over fuzz/regressions/NAME/ and fuzz/corpus/NAME/ — so every
#   input that once failed is a regression test, and the harness's properties hold on the seeds.
#   (With fuzzers on, the libraries carry libFuzzer's coverage hooks; the sanitizer runtimes
#   define them as no-ops, so the replay and the tests link without libFuzzer.)
# Each harness is compiled once (an object library) and linked into both executables.
if(TWTLKIT_BUILD_TESTS)
  add_library(twtlkit_fuzz_replay_main OBJECT replay_main.cpp)
  target_link_libraries(twtlkit_fuzz_replay_main PRIVATE twtlkit_warnings)
  target_compile_features(twtlkit_fuzz_replay_main PRIVATE cxx_std_20)
endif()
function(twtlkit_fuzzer name)
  cmake_parse_arguments(F "" "" "DEPS;INCLUDES" ${ARGN})
  if(NOT TWTLKIT_BUILD_FUZZERS AND NOT TWTLKIT_BUILD_TESTS)
    return()
  endif()
  add_library(${name}_harness OBJECT ${name}_fuzzer.cpp)
  target_link_libraries(${name}_harness PUBLIC ${F_DEPS} PRIVATE twtlkit_warnings)
  target_include_directories(${name}_harness PRIVATE ${F_INCLUDES})
  target_compile_features(${name}_harness PRIVATE cxx_std_20)
  if(TWTLKIT_BUILD_FUZZERS)
    add_executable(${name}_fuzzer)
    target_link_libraries(${name}_fuzzer PRIVATE ${name}_harness)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  endif()
  if(TWTLKIT_BUILD_TESTS)
    add_executable(${name}_replay)
    target_link_libraries(${name}_replay PRIVATE ${name}_harness twtlkit_fuzz_replay_main)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(PREPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${inputs})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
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
if(TWTLKIT_BUILD_TESTS)
  # Regenerates fuzz/corpus/fleet_message/ (see the file); not a test.
  add_executable(fleet_message_seeds fleet_message_seeds.cpp)
  target_link_libraries(fleet_message_seeds PRIVATE twtlkit::fleet_dds twtlkit::fleet_msgs twtlkit_warnings)
  target_include_directories(fleet_message_seeds PRIVATE ${PROJECT_SOURCE_DIR}/fleet/dds/src)
endif()
