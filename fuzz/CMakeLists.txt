# libFuzzer harnesses, one per reader (fuzz/README.md).
# - TWTLKIT_BUILD_FUZZERS=ON (clang only): NAME_fuzzer, linked with libFuzzer (scripts/fuzz.sh).
# - TWTLKIT_BUILD_TESTS=ON (every ordinary build, GCC or clang, and the CI's sanitizer build, which
#   has both options on): NAME_replay, the same harness under replay_main.cpp, and the ctest test
#   fuzz_replay_NAME that runs it once over fuzz/regressions/NAME/ and fuzz/corpus/NAME/ — so every
#   input that once failed is a regression test, and the harness's properties hold on the seeds.
#   (With fuzzers on, the libraries carry libFuzzer's coverage hooks; the sanitizer runtimes
#   define them as no-ops, so the replay and the tests link without libFuzzer.)
function(twtlkit_fuzzer name)
  cmake_parse_arguments(F "" "" "DEPS;INCLUDES" ${ARGN})
  set(targets)
  if(TWTLKIT_BUILD_FUZZERS)
    add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    list(APPEND targets ${name}_fuzzer)
  endif()
  if(TWTLKIT_BUILD_TESTS)
    add_executable(${name}_replay ${name}_fuzzer.cpp replay_main.cpp)
    list(APPEND targets ${name}_replay)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(PREPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND ${name}_replay ${inputs})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
  foreach(target ${targets})
    target_link_libraries(${target} PRIVATE ${F_DEPS} twtlkit_warnings)
    target_include_directories(${target} PRIVATE ${F_INCLUDES})
    target_compile_features(${target} PRIVATE cxx_std_20)
  endforeach()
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
